Shader "Broken/MisplacedPass" {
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
