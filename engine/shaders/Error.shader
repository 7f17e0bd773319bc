// Drawn in place of a shader that failed to compile: flat magenta, unlit.
Shader "Loom/Error" {
    SubShader {
        Pass {
            Tags { "LightMode" = "Base" }
            GLSLPROGRAM
            #include "Loom.glsl"
            #ifdef VERTEX
            void main() { gl_Position = loom_worldToClip(loom_objectToWorld(loom_Position)); }
            #endif
            #ifdef FRAGMENT
            out vec4 fragColor;
            void main() { fragColor = vec4(1.0, 0.0, 1.0, 1.0); }
            #endif
            ENDGLSL
        }
    }
}
