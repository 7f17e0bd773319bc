Shader "Broken/BadOffset" {
    SubShader {
        Pass {
            Offset 1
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
