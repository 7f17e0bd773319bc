Shader "Broken/MissingVertex" {
    SubShader {
        Pass {
            GLSLPROGRAM
            #ifdef FRAGMENT
            void main() {}
            #endif
            ENDGLSL
        }
    }
}
