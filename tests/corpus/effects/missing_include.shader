Shader "Broken/MissingInclude" {
    SubShader {
        Pass {
            GLSLPROGRAM
            #include "Nope.glsl"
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
