Shader "Broken/BadFloatDefault" {
    Properties {
        _Gloss ("Gloss", Float) = high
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
