Shader "Broken/DuplicateKeyword" {
    SubShader {
        Pass {
            GLSLPROGRAM
            #pragma multi_compile POINT SPOT
            #pragma multi_compile_fragment SHADOW SPOT
            #ifdef VERTEX
            void main() {}
            #endif
            #ifdef FRAGMENT
            void main() {}
            #endif
            ENDGLSL
        }
    }
}
