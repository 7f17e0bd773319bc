Shader "Broken/MissingFragment" {
    SubShader {
        Pass {
            GLSLPROGRAM
            #if defined(VERTEX)
            void main() {}
            #endif
            ENDGLSL
        }
    }
}
