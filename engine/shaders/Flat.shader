// The cheapest lit material: one flat color, lit by every light with its attenuation,
// shadow and the surface's facing, nothing else (no textures, no specular).
// `loom bench frame --flat` draws every object with it to show what the renderer's passes
// and shadow lookups cost on their own, apart from the scene's materials.
Shader "Loom/Flat" {
    Properties {
        _Color ("Color", Color) = (0.6, 0.6, 0.6, 1)
    }
    SubShader {
        Tags { "Queue" = "Geometry" }
        Pass {
            Name "BASE"
            Tags { "LightMode" = "Base" }

            GLSLPROGRAM
            #include "Loom.glsl"
            uniform vec4 _Color;
            #ifdef VERTEX
            void main() { gl_Position = loom_worldToClip(loom_objectToWorld(loom_Position)); }
            #endif
            #ifdef FRAGMENT
            out vec4 fragColor;
            void main() { fragColor = vec4(_Color.rgb * loom_Ambient, 1.0); }
            #endif
            ENDGLSL
        }
        Pass {
            Name "LIGHT"
            Tags { "LightMode" = "Light" }
            Blend One One
            ZWrite Off

            GLSLPROGRAM
            #include "Loom.glsl"
            #pragma multi_compile POINT SPOT DIRECTIONAL
            #pragma multi_compile SHADOW NOSHADOW
            uniform vec4 _Color;
            #ifdef VERTEX
            out vec3 worldPos;
            out vec3 worldNormal;
            void main() {
                worldPos = loom_objectToWorld(loom_Position);
                worldNormal = loom_normalToWorld(loom_Normal);
                gl_Position = loom_worldToClip(worldPos);
            }
            #endif
            #ifdef FRAGMENT
            in vec3 worldPos;
            in vec3 worldNormal;
            out vec4 fragColor;
            void main() {
                float nl = max(dot(normalize(worldNormal), loom_lightDirection(worldPos)), 0.0);
                vec3 irradiance = loom_LightColor * loom_attenuation(worldPos) *
                                  loom_shadow(worldPos, worldNormal) * nl;
                fragColor = vec4(irradiance * _Color.rgb / 3.14159265, 0.0);
            }
            #endif
            ENDGLSL
        }
    }
}
