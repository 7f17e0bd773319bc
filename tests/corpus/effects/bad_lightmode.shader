Shader "Broken/BadLightMode" {
    SubShader {
        Pass {
            Tags { "LightMode" = "ForwardBase" }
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
