Shader "Broken/BadRange" {
    Properties {
        _Amount ("Amount", Range(1)) = 0.5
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
