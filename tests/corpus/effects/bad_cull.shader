Shader "Broken/BadCull" {
    SubShader {
        Pass {
            Cull Sideways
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
