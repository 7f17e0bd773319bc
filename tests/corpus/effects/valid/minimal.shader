Shader "Test/Minimal"
{
    SubShader
    {
        Pass
        {
            GLSLPROGRAM
            // One program with both stages in one #if chain and no keywords.
            #if defined(VERTEX)
            void main() { gl_Position = vec4(0.0); }
            #elif defined (FRAGMENT)
            out vec4 fragColor;
            void main() { fragColor = vec4(1.0); }
            #endif
            ENDGLSL
        }
    }
    Fallback "Loom/Error", 0
}
