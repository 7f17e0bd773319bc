// What `loom shadowcheck` reads back: per pixel the shaded world position and the GPU's
// shadow visibility for one light (through the same loom_shadow every effect calls, with the
// interpolated normal the effects use), and the visible side's geometric normal with
// whether the light reaches the point at all.
Shader "Loom/ShadowDebug" {
    SubShader {
        Pass {
            Tags { "LightMode" = "Light" }
            Blend Off
            ZWrite On
            ZTest Less
            GLSLPROGRAM
            #pragma multi_compile POINT SPOT DIRECTIONAL
            #pragma multi_compile SHADOW NOSHADOW
            #include "Loom.glsl"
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
            layout(location = 0) out vec4 positionVisibility;
            layout(location = 1) out vec4 normalReached;
            void main() {
                vec3 geometric = normalize(cross(dFdx(worldPos), dFdy(worldPos)));
                if (dot(geometric, loom_CameraPos - worldPos) < 0.0) geometric = -geometric;
                vec3 n = normalize(worldNormal);
                if (dot(n, geometric) < 0.0) n = -n;  // two-sided surfaces: the visible side
                float lit = dot(geometric, loom_lightDirection(worldPos)) > 0.0
                                ? loom_shadow(worldPos, n) : 0.0;
                positionVisibility = vec4(worldPos, lit);
                normalReached = vec4(geometric, loom_attenuation(worldPos) > 0.0 ? 1.0 : 0.0);
            }
            #endif
            ENDGLSL
        }
    }
}
