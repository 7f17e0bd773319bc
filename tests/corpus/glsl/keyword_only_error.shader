Shader "Corpus/keyword_only_error" {
    SubShader {
        Pass {
            Tags { "LightMode" = "Light" }
            GLSLPROGRAM
            #pragma multi_compile POINT SPOT DIRECTIONAL
            #include "Loom.glsl"
            #ifdef VERTEX
            void main() { gl_Position = loom_worldToClip(loom_objectToWorld(loom_Position)); }
            #endif
            #ifdef FRAGMENT
            out vec4 fragColor;
            void main() {
            #ifdef SPOT
                fragColor = vec4(spotOnlyMistake);
            #else
                fragColor = vec4(loom_attenuation(vec3(0.0)));
            #endif
            }
            #endif
            ENDGLSL
        }
    }
}
