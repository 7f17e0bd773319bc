Shader "Broken/BadColorMask" {
    SubShader {
        Pass {
            ColorMask RGBX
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
