// The depth pass the renderer draws into shadow maps for materials whose effect has no
// ShadowCaster pass of its own.
Shader "Loom/ShadowDepth" {
    SubShader {
        Pass {
            Tags { "LightMode" = "ShadowCaster" }
            GLSLPROGRAM
            #include "Loom.glsl"
            #ifdef VERTEX
            void main() { gl_Position = loom_worldToClip(loom_objectToWorld(loom_Position)); }
            #endif
            #ifdef FRAGMENT
            void main() {}
            #endif
            ENDGLSL
        }
    }
}
