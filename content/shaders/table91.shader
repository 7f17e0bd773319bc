// The anisotropic Ward shader of the thesis's §9.2, with the five keyword lines of its
// table 9.1: 3 x 4 x 4 x 4 x 4 = 768 variants of the Light pass. As in the thesis, most
// keywords stand for engine features a game might add; this shader's code changes with the
// light type and with HDR (no clamping of the result), so Loom compiles each stage only once
// per combination that changes its code (see `loom variants`).
Shader "Loom/Table91Ward" {
    Properties {
        _Color ("Diffuse Color", Color) = (0.6, 0.6, 0.65, 1)
        _SpecColor ("Specular Color", Color) = (0.9, 0.9, 0.9, 1)
        _AlphaX ("Roughness X", Range(0.01, 1)) = 0.15
        _AlphaY ("Roughness Y", Range(0.01, 1)) = 0.5
        _MainTex ("Base (RGB)", 2D) = "white" {}
    }
    SubShader {
        Tags { "Queue" = "Geometry" }
        Pass {
            Tags { "LightMode" = "Light" }
            Blend One One
            ZWrite On
            GLSLPROGRAM
            #pragma multi_compile POINT SPOT DIRECTIONAL
            #pragma multi_compile SHADOW NOSHADOW HDR NOHDR
            #pragma multi_compile IMGEFFECT NOIMGEFFECT MOTIONBLUR NOMOTIONBLUR
            #pragma multi_compile LIGHTMAP NOLIGHTMAP DOF NODOF
            #pragma multi_compile NVIDIA ATI INTEL MATROX
            #include "Loom.glsl"
            uniform vec4 _Color;
            uniform vec4 _SpecColor;
            uniform float _AlphaX;
            uniform float _AlphaY;
            uniform sampler2D _MainTex;
            #ifdef VERTEX
            out vec3 worldPos;
            out vec3 normal;
            out vec3 tangent;
            out vec2 uv;
            void main() {
                worldPos = loom_objectToWorld(loom_Position);
                normal = loom_normalToWorld(loom_Normal);
                tangent = loom_directionToWorld(loom_Tangent.xyz);
                uv = loom_UV0;
                gl_Position = loom_worldToClip(worldPos);
            }
            #endif
            #ifdef FRAGMENT
            in vec3 worldPos;
            in vec3 normal;
            in vec3 tangent;
            in vec2 uv;
            out vec4 fragColor;
            void main() {
                vec3 n = normalize(normal);
                vec3 t = normalize(tangent - n * dot(n, tangent));
                vec3 b = cross(n, t);
                vec3 l = loom_lightDirection(worldPos);
                vec3 v = normalize(loom_CameraPos - worldPos);
                vec3 h = normalize(l + v);
                float nl = max(dot(n, l), 0.0);
                float nv = max(dot(n, v), 1e-4);
                float ht = dot(h, t) / _AlphaX, hb = dot(h, b) / _AlphaY;
                float nh = max(dot(n, h), 1e-4);
                float ward = exp(-2.0 * (ht * ht + hb * hb) / (1.0 + nh)) /
                             (4.0 * 3.14159265 * _AlphaX * _AlphaY * sqrt(max(nl * nv, 1e-8)));
                vec3 albedo = _Color.rgb * texture(_MainTex, uv).rgb;
                vec3 color = (albedo / 3.14159265 + _SpecColor.rgb * ward) * nl *
                             loom_LightColor * loom_attenuation(worldPos) * loom_shadow(worldPos, n);
            #ifndef HDR
                color = min(color, vec3(1.0));
            #endif
                fragColor = vec4(color, 1.0);
            }
            #endif
            ENDGLSL
        }
    }
    Fallback "Loom/Default"
}
