Shader "Broken/BadColorCount" {
    Properties {
        _Color ("Color", Color) = (1, 1)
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
