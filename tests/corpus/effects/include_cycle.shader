Shader "Broken/IncludeCycle" {
    SubShader {
        Pass {
            GLSLPROGRAM
            #include "cycle_a.glsl"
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
