Shader "Corpus/undefined_function.shader" {
    SubShader {
        Pass {
            GLSLPROGRAM
            #include "Loom.glsl"
            #ifdef VERTEX
            void main() { gl_Position = loom_worldToClip(loom_objectToWorld(loom_Position)); }
            #endif
            #ifdef FRAGMENT
            out vec4 fragColor;
            void main() { fragColor = vec4(brighten(1.0)); }
            #endif
            ENDGLSL
        }
    }
}
