Shader "Corpus/vertex_error.shader" {
    SubShader {
        Pass {
            GLSLPROGRAM
            #include "Loom.glsl"
            #ifdef VERTEX
            void main() { gl_Position = loom_Position; }
            #endif
            #ifdef FRAGMENT
            out vec4 fragColor;
            void main() { fragColor = vec4(1.0); }
            #endif
            ENDGLSL
        }
    }
}
