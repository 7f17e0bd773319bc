Shader "Broken/BadKeyword" {
    SubShader {
        Pass {
            GLSLPROGRAM
            #pragma multi_compile 3D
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
