Shader "Broken/ReservedKeyword" {
    SubShader {
        Pass {
            GLSLPROGRAM
            #pragma multi_compile _ VERTEX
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
