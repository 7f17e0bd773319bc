Shader "Broken/UnknownState" {
    SubShader {
        Pass {
            Blendd One One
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
