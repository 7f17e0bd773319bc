Shader "Broken/BadVectorCount" {
    Properties {
        _Dir ("Direction", Vector) = (1, 2, 3, 4, 5)
    }
    SubShader {
        Pass {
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
