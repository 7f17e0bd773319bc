Shader "Broken/SeveralErrors" {
    Properties {
        _Gloss ("Gloss", Float) = high
        _Color ("Color", Colour) = (1, 1, 1)
    }
    SubShader {
        Pass {
            Cull Sideways
            ZTest Maybe
            Tags { "LightMode" = "Forward" }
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
