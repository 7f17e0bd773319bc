Shader "Broken/UnknownBlock" {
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
        Pas {
            Cull Off
        }
    }
}
