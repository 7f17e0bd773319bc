Shader "Broken/EmptyMultiCompile" {
    SubShader {
        Pass {
            GLSLPROGRAM
            #pragma multi_compile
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
