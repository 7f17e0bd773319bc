Shader "Broken/BadZWrite" {
    SubShader {
        Pass {
            ZWrite Yes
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
