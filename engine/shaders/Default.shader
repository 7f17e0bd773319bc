// The material of glTF objects without a Loom material: base color (factor x texture),
// normal map, emission and roughness from the glTF PBR material.
Shader "Loom/Default" {
    Properties {
        _Color ("Base Color", Color) = (1, 1, 1, 1)
        _MainTex ("Base Color Texture", 2D) = "white" {}
        _BumpMap ("Normal Map", 2D) = "bump" {}
        _Emission ("Emission", Color) = (0, 0, 0, 1)
        _Roughness ("Roughness", Range(0, 1)) = 1
        _MainTexUV ("Base Color UV Transform", Vector) = (1, 0, 0, 1)
        _MainTexUVOffset ("Base Color UV Offset, Set", Vector) = (0, 0, 0, 0)
        _BumpMapUV ("Normal Map UV Transform", Vector) = (1, 0, 0, 1)
        _BumpMapUVOffset ("Normal Map UV Offset, Set", Vector) = (0, 0, 0, 0)
    }
    SubShader {
        Tags { "Queue" = "Geometry" }
        Pass {
            Name "BASE"
            Tags { "LightMode" = "Base" }

            GLSLPROGRAM
            #include "Loom.glsl"

            uniform vec4 _Color;
            uniform vec4 _Emission;
            uniform float _Roughness;
            uniform sampler2D _MainTex;
            uniform sampler2D _BumpMap;
            // KHR_texture_transform: each texture's UV set (offset.z: 0 or 1), then
            // (m.x m.y; m.z m.w) * uv + offset.xy. The identity leaves the UVs exactly as they are.
            uniform vec4 _MainTexUV;
            uniform vec4 _MainTexUVOffset;
            uniform vec4 _BumpMapUV;
            uniform vec4 _BumpMapUVOffset;
            vec2 textureUv(vec4 uvs, vec4 m, vec4 offset) {
                vec2 uv = offset.z == 0.0 ? uvs.xy : uvs.zw;
                return vec2(m.x * uv.x + m.y * uv.y, m.z * uv.x + m.w * uv.y) + offset.xy;
            }
            #ifdef VERTEX
            out vec3 worldPos;
            out vec3 worldNormal;
            out vec4 worldTangent;
            out vec4 uvs;
            void main() {
                worldPos = loom_objectToWorld(loom_Position);
                worldNormal = loom_normalToWorld(loom_Normal);
                worldTangent = vec4(loom_directionToWorld(loom_Tangent.xyz), loom_Tangent.w);
                uvs = vec4(loom_UV0, loom_UV1);
                gl_Position = loom_worldToClip(worldPos);
            }
            #endif
            #ifdef FRAGMENT
            in vec3 worldPos;
            in vec3 worldNormal;
            in vec4 worldTangent;
            in vec4 uvs;
            out vec4 fragColor;
            void main() {
                vec4 albedo = _Color * texture(_MainTex, textureUv(uvs, _MainTexUV, _MainTexUVOffset));
                fragColor = vec4(albedo.rgb * loom_Ambient + _Emission.rgb, albedo.a);
            }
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
            uniform vec4 _Emission;
            uniform float _Roughness;
            uniform sampler2D _MainTex;
            uniform sampler2D _BumpMap;
            // KHR_texture_transform: each texture's UV set (offset.z: 0 or 1), then
            // (m.x m.y; m.z m.w) * uv + offset.xy. The identity leaves the UVs exactly as they are.
            uniform vec4 _MainTexUV;
            uniform vec4 _MainTexUVOffset;
            uniform vec4 _BumpMapUV;
            uniform vec4 _BumpMapUVOffset;
            vec2 textureUv(vec4 uvs, vec4 m, vec4 offset) {
                vec2 uv = offset.z == 0.0 ? uvs.xy : uvs.zw;
                return vec2(m.x * uv.x + m.y * uv.y, m.z * uv.x + m.w * uv.y) + offset.xy;
            }
            #ifdef VERTEX
            out vec3 worldPos;
            out vec3 worldNormal;
            out vec4 worldTangent;
            out vec4 uvs;
            void main() {
                worldPos = loom_objectToWorld(loom_Position);
                worldNormal = loom_normalToWorld(loom_Normal);
                worldTangent = vec4(loom_directionToWorld(loom_Tangent.xyz), loom_Tangent.w);
                uvs = vec4(loom_UV0, loom_UV1);
                gl_Position = loom_worldToClip(worldPos);
            }
            #endif
            #ifdef FRAGMENT
            in vec3 worldPos;
            in vec3 worldNormal;
            in vec4 worldTangent;
            in vec4 uvs;
            out vec4 fragColor;
            // Lambert (albedo / pi) plus a normalised Blinn-Phong lobe that fades out as
            // roughness goes to 1 (glTF's default roughness gives pure Lambert).
            void main() {
                vec4 albedo = _Color * texture(_MainTex, textureUv(uvs, _MainTexUV, _MainTexUVOffset));
                vec3 n = normalize(worldNormal);
                vec3 t = normalize(worldTangent.xyz - n * dot(n, worldTangent.xyz));
                vec3 b = cross(n, t) * (worldTangent.w < 0.0 ? -1.0 : 1.0);
                n = normalize(mat3(t, b, n) * loom_unpackNormal(
                    texture(_BumpMap, textureUv(uvs, _BumpMapUV, _BumpMapUVOffset))));
                vec3 l = loom_lightDirection(worldPos);
                vec3 v = normalize(loom_CameraPos - worldPos);
                float nl = max(dot(n, l), 0.0);
                float gloss = 1.0 - clamp(_Roughness, 0.0, 1.0);
                float power = exp2(10.0 * gloss + 1.0);
                float nh = max(dot(n, normalize(l + v)), 0.0);
                float specular = gloss * 0.04 * (power + 8.0) / 8.0 * pow(nh, power);
                vec3 irradiance =
                    loom_LightColor * loom_attenuation(worldPos) * loom_shadow(worldPos, n) * nl;
                fragColor = vec4(irradiance * (albedo.rgb + specular) / 3.14159265, albedo.a);
            }
            #endif
            ENDGLSL
        }
    }
}
