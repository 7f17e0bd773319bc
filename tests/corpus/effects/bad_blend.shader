Shader "Broken/BadBlend" {
    SubShader {
        Pass {
            Blend One Banana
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
