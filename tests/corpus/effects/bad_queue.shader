Shader "Broken/BadQueue" {
    SubShader {
        Tags { "Queue" = "Opaque+1" }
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
