Shader "Broken/BadPropertyType" {
    Properties {
        _Volume ("Volume", 3D) = "white"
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
