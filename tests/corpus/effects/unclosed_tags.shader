Shader "Broken/UnclosedTags" {
    SubShader {
        Tags { "Queue" = "Geometry"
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
