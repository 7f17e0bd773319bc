Shader "Corpus/bad_swizzle.shader" {
    SubShader {
        Pass {
            GLSLPROGRAM
            #include "Loom.glsl"
            #ifdef VERTEX
            void main() { gl_Position = loom_worldToClip(loom_objectToWorld(loom_Position)); }
            #endif
            #ifdef FRAGMENT
            out vec4 fragColor;
            void main() { vec2 v = vec2(1.0); fragColor = vec4(v.xyz, 1.0); }
            #endif
            ENDGLSL
        }
    }
}
