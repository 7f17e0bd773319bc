Shader "Broken/BadZTest" {
    SubShader {
        Pass {
            ZTest Maybe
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
