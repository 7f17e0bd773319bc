Shader "Broken/DuplicateProperty" {
    Properties {
        _Gloss ("Gloss", Float) = 0.5
        _Gloss ("Gloss again", Float) = 1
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
