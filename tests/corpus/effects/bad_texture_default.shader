Shader "Broken/BadTextureDefault" {
    Properties {
        _MainTex ("Base", 2D) = "purple" {}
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
