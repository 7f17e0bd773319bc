// Parallax-mapped, normal-mapped silver with environment reflections: the hand-written
// counterpart of the thesis's fig. 8.4 graph (appendix B.4, "ParallaxHandCoded"), written for
// Loom. It is the baseline the graph compiler's silver.mat is measured against (table 9.2).
// As in the thesis's hand-coded version, the Base pass takes the tangent-to-world matrix from
// the vertex stage and reflects the world-space view about the world-space normal; the Light
// pass rotates the light and view vectors into tangent space per vertex and shades there.
// Unlike the thesis's, both passes offset the UV with the tangent-space view vector.
Shader "Loom/SilverHandwritten" {
    Properties {
        _EnvScale ("Env Scale", Color) = (0.5, 0.5, 0.5, 1)
        _Parallax ("Parallax", Range(0, 0.06)) = 0.02
        _NormalMap ("Normal Map (RGB) Height (A)", 2D) = "bump" {}
        _MainTex ("Base (RGB) Gloss (A)", 2D) = "white" {}
        _Color ("Main Color", Color) = (0.5, 0.5, 0.5, 1)
        _SpecColor ("Specular Color", Color) = (0.5, 0.5, 0.5, 1)
        _Shininess ("Shininess", Range(0.01, 1)) = 0.4
        _Env ("Environment", Cube) = "black" {}
    }
    SubShader {
        Tags { "Queue" = "Geometry" }
        Pass {
            Name "BASE"
            Tags { "LightMode" = "Base" }
            GLSLPROGRAM
            #include "Loom.glsl"
            uniform vec4 _EnvScale;
            uniform float _Parallax;
            uniform sampler2D _NormalMap;
            uniform sampler2D _MainTex;
            uniform vec4 _Color;
            uniform samplerCube _Env;
            #ifdef VERTEX
            out vec2 uv;
            out vec3 viewT;          // surface to camera, tangent space, unnormalized
            out vec3 incident;       // camera to surface, world space, unnormalized
            out mat3 tangentToWorld;
            void main() {
                vec3 worldPos = loom_objectToWorld(loom_Position);
                vec3 n = loom_normalToWorld(loom_Normal);
                vec3 t = normalize(loom_directionToWorld(loom_Tangent.xyz));
                mat3 tbn = mat3(t, cross(n, t) * loom_Tangent.w, n);
                vec3 toCamera = loom_CameraPos - worldPos;
                viewT = toCamera * tbn;  // = transpose(tbn) * toCamera
                tangentToWorld = tbn;
                incident = -toCamera;
                uv = loom_UV0;
                gl_Position = loom_worldToClip(worldPos);
            }
            #endif
            #ifdef FRAGMENT
            in vec2 uv;
            in vec3 viewT;
            in vec3 incident;
            in mat3 tangentToWorld;
            out vec4 fragColor;
            void main() {
                vec3 v = normalize(viewT);
                float h = texture(_NormalMap, uv).a * _Parallax - _Parallax * 0.5;
                vec2 puv = uv + h * v.xy / (v.z + 0.42);
                vec3 n = normalize(tangentToWorld * loom_unpackNormal(texture(_NormalMap, puv)));
                vec3 env = texture(_Env, reflect(incident, n)).rgb;
                vec3 albedo = texture(_MainTex, puv).rgb * _Color.rgb;
                fragColor = vec4(_EnvScale.rgb * env + albedo * loom_Ambient, 1.0);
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
            uniform float _Parallax;
            uniform sampler2D _NormalMap;
            uniform sampler2D _MainTex;
            uniform vec4 _Color;
            uniform vec4 _SpecColor;
            uniform float _Shininess;
            #ifdef VERTEX
            out vec3 worldPos;
            out vec2 uv;
            out vec3 lightT;  // surface to light, tangent space, unnormalized
            out vec3 viewT;   // surface to camera, tangent space, unnormalized
            #ifdef SHADOW
            out vec3 worldNormal;  // the geometric normal, for the shadow lookup's offsets
            #endif
            void main() {
                // A local, not worldPos: reading an output back would cost loads.
                vec3 p = loom_objectToWorld(loom_Position);
                vec3 n = loom_normalToWorld(loom_Normal);
                vec3 t = normalize(loom_directionToWorld(loom_Tangent.xyz));
                mat3 tangentToWorld = mat3(t, cross(n, t) * loom_Tangent.w, n);
                lightT = loom_lightVector(p) * tangentToWorld;  // = transpose(tangentToWorld) * ...
                viewT = (loom_CameraPos - p) * tangentToWorld;
            #ifdef SHADOW
                worldNormal = n;
            #endif
                worldPos = p;
                uv = loom_UV0;
                gl_Position = loom_worldToClip(p);
            }
            #endif
            #ifdef FRAGMENT
            in vec3 worldPos;
            in vec2 uv;
            in vec3 lightT;
            in vec3 viewT;
            #ifdef SHADOW
            in vec3 worldNormal;
            #else
            const vec3 worldNormal = vec3(0.0);  // loom_shadow ignores it without SHADOW
            #endif
            out vec4 fragColor;
            void main() {
                vec3 v = normalize(viewT);
                vec3 l = normalize(lightT);
                float h = texture(_NormalMap, uv).a * _Parallax - _Parallax * 0.5;
                vec2 puv = uv + h * v.xy / (v.z + 0.42);
                vec3 n = loom_unpackNormal(texture(_NormalMap, puv));
                vec4 texel = texture(_MainTex, puv);
                float nl = max(dot(n, l), 0.0);
                float spec = pow(max(dot(n, normalize(l + v)), 0.0), _Shininess * 128.0) *
                             texel.a * nl;
                vec3 color = texel.rgb * _Color.rgb * nl + _SpecColor.rgb * spec;
                // Over pi, as glossy.shader: Loom's light intensities are glTF's physical units.
                // The scalar factors first, so the vector is scaled once.
                vec3 light = loom_LightColor * (loom_attenuation(worldPos) *
                                                loom_shadow(worldPos, worldNormal) / 3.14159265);
                fragColor = vec4(color * light, 0.0);
            }
            #endif
            ENDGLSL
        }
    }
    Fallback "Loom/Default"
}
