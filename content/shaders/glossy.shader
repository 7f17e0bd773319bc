// Textured Blinn-Phong with the gloss in the texture's alpha: the thesis's appendix B.1
// ("Glossy"), written for Loom. The Base pass adds ambient; the Light pass is drawn once per
// light with the light's attenuation from the shared library.
Shader "Loom/Glossy" {
    Properties {
        _Color ("Main Color", Color) = (1, 1, 1, 1)
        _SpecColor ("Specular Color", Color) = (0.5, 0.5, 0.5, 1)
        _Shininess ("Shininess", Range(0.01, 1)) = 0.078125
        _MainTex ("Base (RGB) Gloss (A)", 2D) = "white" {}
    }
    SubShader {
        Tags { "Queue" = "Geometry" }
        Pass {
            Name "BASE"
            Tags { "LightMode" = "Base" }
            GLSLPROGRAM
            #include "Loom.glsl"
            uniform vec4 _Color;
            uniform sampler2D _MainTex;
            #ifdef VERTEX
            out vec2 uv;
            void main() {
                uv = loom_UV0;
                gl_Position = loom_worldToClip(loom_objectToWorld(loom_Position));
            }
            #endif
            #ifdef FRAGMENT
            in vec2 uv;
            out vec4 fragColor;
            void main() {
                vec4 texel = texture(_MainTex, uv);
                fragColor = vec4(texel.rgb * _Color.rgb * loom_Ambient, texel.a * _Color.a);
            }
            #endif
            ENDGLSL
        }
        Pass {
            Name "PPL"
            Tags { "LightMode" = "Light" }
            Blend One One
            ZWrite Off
            GLSLPROGRAM
            #pragma multi_compile POINT SPOT DIRECTIONAL
            #pragma multi_compile SHADOW NOSHADOW
            #include "Loom.glsl"
            uniform vec4 _Color;
            uniform vec4 _SpecColor;
            uniform float _Shininess;
            uniform sampler2D _MainTex;
            #ifdef VERTEX
            out vec3 worldPos;
            out vec3 normal;
            out vec2 uv;
            void main() {
                worldPos = loom_objectToWorld(loom_Position);
                normal = loom_normalToWorld(loom_Normal);
                uv = loom_UV0;
                gl_Position = loom_worldToClip(worldPos);
            }
            #endif
            #ifdef FRAGMENT
            in vec3 worldPos;
            in vec3 normal;
            in vec2 uv;
            out vec4 fragColor;
            void main() {
                vec3 n = normalize(normal);
                vec3 l = loom_lightDirection(worldPos);
                vec3 v = normalize(loom_CameraPos - worldPos);
                vec3 h = normalize(l + v);
                vec4 texel = texture(_MainTex, uv);
                float diffuse = max(dot(n, l), 0.0);
                float spec = pow(max(dot(h, n), 0.0), _Shininess * 128.0) * texel.a * diffuse;
                // The thesis's formula, over pi: Loom's light intensities are glTF's
                // physical units, and a Lambert surface reflects irradiance / pi.
                vec3 color = diffuse * texel.rgb * _Color.rgb + _SpecColor.rgb * spec;
                vec3 light = loom_LightColor * loom_attenuation(worldPos) *
                             loom_shadow(worldPos, n) / 3.14159265;
                fragColor = vec4(color * light, 0.0);
            }
            #endif
            ENDGLSL
        }
    }
    Fallback "Loom/Default"
}
