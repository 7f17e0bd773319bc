// The renderer's light volumes: a point light's range sphere or a spot light's cone, drawn
// into the stencil buffer only (no color, no depth) to mark the pixels the light can reach.
Shader "Loom/LightVolume" {
    SubShader {
        Pass {
            Tags { "LightMode" = "Always" }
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
