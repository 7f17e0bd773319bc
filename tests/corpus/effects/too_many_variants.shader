Shader "Broken/TooManyVariants" {
    SubShader {
        Pass {
            GLSLPROGRAM
            #pragma multi_compile _ K0
            #pragma multi_compile _ K1
            #pragma multi_compile _ K2
            #pragma multi_compile _ K3
            #pragma multi_compile _ K4
            #pragma multi_compile _ K5
            #pragma multi_compile _ K6
            #pragma multi_compile _ K7
            #pragma multi_compile _ K8
            #pragma multi_compile _ K9
            #pragma multi_compile _ K10
            #pragma multi_compile _ K11
            #pragma multi_compile _ K12
            #pragma multi_compile _ K13
            #pragma multi_compile _ K14
            #pragma multi_compile _ K15
            #pragma multi_compile _ K16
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
