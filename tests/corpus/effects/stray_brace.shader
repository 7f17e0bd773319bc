Shader "Broken/StrayBrace" {
    Properties {
        _Gloss ("Gloss", Float) = 0.5
    }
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
