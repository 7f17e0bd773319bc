Shader "Broken/UnknownMultiCompile" {
    SubShader {
        Pass {
            GLSLPROGRAM
            #pragma multi_compile_geometry POINT SPOT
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
