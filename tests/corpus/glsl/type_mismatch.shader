Shader "Corpus/type_mismatch.shader" {
    SubShader {
        Pass {
            GLSLPROGRAM
            #include "Loom.glsl"
            #ifdef VERTEX
            void main() { gl_Position = loom_worldToClip(loom_objectToWorld(loom_Position)); }
            #endif
            #ifdef FRAGMENT
            out vec4 fragColor;
            void main() { vec3 c = vec4(1.0); fragColor = vec4(c, 1.0); }
            #endif
            ENDGLSL
        }
    }
}
