Shader "Broken/UnclosedString" {
    SubShader {
        Pass {
            Name "BASE
            GLSLPROGRAM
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
