// Loom.glsl: the engine's GLSL library. Every effect starts its program with
//     #include "Loom.glsl"
// It declares the built-in uniforms the renderer sets for every draw, the vertex inputs,
// and the light functions shared by hand-written and generated effects. All positions and
// directions are world space unless a name says otherwise; colors are linear.
#ifndef LOOM_GLSL
#define LOOM_GLSL

// [SECTION] Built-in uniforms (every pass)
uniform mat4 loom_ObjectToWorld;
uniform mat4 loom_WorldToObject;
uniform mat3 loom_NormalToWorld;  // inverse transpose of loom_ObjectToWorld's 3x3
uniform mat4 loom_MatrixV;        // world -> view
uniform mat4 loom_MatrixP;        // view -> clip
uniform mat4 loom_MatrixVP;       // world -> clip
uniform vec3 loom_CameraPos;
uniform vec4 loom_Time;           // (seconds, sin, cos, 0)
uniform vec3 loom_Ambient;        // the scene's ambient light, for Base passes

// [SECTION] Built-in uniforms (Light passes: the light being drawn)
uniform vec4 loom_LightPos;        // (position, 1) for point and spot; (direction to light, 0)
uniform vec3 loom_LightDir;        // the direction the light shines (spot axis, sun direction)
uniform vec3 loom_LightColor;      // color * intensity
uniform float loom_LightRange;     // 0: infinite
uniform vec2 loom_SpotScaleOffset; // 1 / (cos inner - cos outer), -cos outer * scale

// [SECTION] Vertex inputs and transforms
#ifdef VERTEX
layout(location = 0) in vec3 loom_Position;
layout(location = 1) in vec3 loom_Normal;
layout(location = 2) in vec4 loom_Tangent;  // xyz, w = bitangent sign
layout(location = 3) in vec2 loom_UV0;
layout(location = 4) in vec2 loom_UV1;
#endif

vec3 loom_objectToWorld(vec3 p) { return (loom_ObjectToWorld * vec4(p, 1.0)).xyz; }
vec3 loom_directionToWorld(vec3 d) { return mat3(loom_ObjectToWorld) * d; }
vec3 loom_normalToWorld(vec3 n) { return normalize(loom_NormalToWorld * n); }
vec4 loom_worldToClip(vec3 p) { return loom_MatrixVP * vec4(p, 1.0); }

// Unit vector from a surface point towards the light.
vec3 loom_lightDirection(vec3 worldPos) {
    return loom_LightPos.w == 0.0 ? normalize(loom_LightPos.xyz)
                                  : normalize(loom_LightPos.xyz - worldPos);
}

// Unnormalized vector from a surface point towards the light: the light's position minus the
// point for point and spot lights, the direction to the light for directional ones. Linear in
// the point, so it interpolates exactly: a vertex stage can compute it (or turn it into
// tangent space) and leave the normalization to the fragment stage.
vec3 loom_lightVector(vec3 worldPos) { return loom_LightPos.xyz - worldPos * loom_LightPos.w; }

// 8-bit normal maps store 0 as 128: decode so that a flat texel is exactly (0, 0, 1).
vec3 loom_unpackNormal(vec4 texel) {
    vec2 xy = clamp((texel.xy * 255.0 - 128.0) / 127.0, -1.0, 1.0);
    return vec3(xy, sqrt(max(0.0, 1.0 - dot(xy, xy))));
}

// [SECTION] Light attenuation (glTF KHR_lights_punctual), one path per light keyword
#ifdef FRAGMENT
// Inverse square, windowed to reach exactly zero at `range` (the glTF recommendation).
float loom_rangeAttenuation(float distance) {
    float inverseSquare = 1.0 / max(distance * distance, 1e-8);
    if (loom_LightRange <= 0.0) return inverseSquare;
    float r = distance / loom_LightRange;
    float window = clamp(1.0 - r * r * r * r, 0.0, 1.0);
    return window * window * inverseSquare;
}

// Smooth falloff between the inner and outer cone: (saturate(cd * scale + offset))^2.
float loom_spotAttenuation(vec3 worldPos) {
    float cd = dot(normalize(loom_LightDir), normalize(worldPos - loom_LightPos.xyz));
    float t = clamp(cd * loom_SpotScaleOffset.x + loom_SpotScaleOffset.y, 0.0, 1.0);
    return t * t;
}

// How much of the light's color*intensity arrives at a point (irradiance on a surface
// facing the light is loom_LightColor * loom_attenuation).
float loom_attenuation(vec3 worldPos) {
#if defined(DIRECTIONAL)
    return 1.0;
#elif defined(SPOT)
    return loom_rangeAttenuation(length(loom_LightPos.xyz - worldPos)) *
           loom_spotAttenuation(worldPos);
#else  // POINT
    return loom_rangeAttenuation(length(loom_LightPos.xyz - worldPos));
#endif
}

// [SECTION] Shadows: one lookup with a path per light type
// Bound by the renderer for Light passes: the light's shadow map (a 1x1 "lit" map when the
// light has none), hardware depth comparison with bilinear filtering (2x2 PCF).
uniform sampler2DShadow loom_ShadowMap;    // directional, spot
uniform samplerCubeShadow loom_ShadowCube; // point
uniform mat4 loom_ShadowMatrix;            // world -> shadow clip (directional, spot)
// x: world size of a shadow texel (directional) or of a texel per unit of distance (spot,
// point); y: 1 / resolution; z, w: near and far planes of the point light's cube faces.
uniform vec4 loom_ShadowParams;
uniform vec2 loom_ShadowBias;  // x: normal offset in texels; y: depth bias in texels

// World size of one shadow texel at `worldPos`.
float loom_shadowTexel(vec3 worldPos) {
#if defined(DIRECTIONAL)
    return loom_ShadowParams.x;
#else
    return loom_ShadowParams.x * distance(loom_LightPos.xyz, worldPos);
#endif
}

// One hardware-compared (bilinear) tap of the light's map at world point p.
float loom_shadowTap(vec3 p) {
#if defined(POINT)
    vec3 v = p - loom_LightPos.xyz;
    vec3 a = abs(v);
    float z = max(a.x, max(a.y, a.z));
    float n = loom_ShadowParams.z, f = loom_ShadowParams.w;
    float depth = ((f + n) / (f - n) - 2.0 * f * n / ((f - n) * z)) * 0.5 + 0.5;
    return texture(loom_ShadowCube, vec4(v, depth));
#else
    vec4 clip = loom_ShadowMatrix * vec4(p, 1.0);
    vec3 uvz = clip.xyz / clip.w * 0.5 + 0.5;
    if (any(lessThan(uvz, vec3(0.0))) || any(greaterThan(uvz, vec3(1.0)))) return 1.0;
    return texture(loom_ShadowMap, uvz);
#endif
}

// How much of the light reaches `worldPos` past the casters (1 lit, 0 shadowed), for a
// surface with normal `worldNormal`. 1 without the SHADOW keyword. Multiply it with
// loom_attenuation: `#pragma multi_compile SHADOW NOSHADOW` in the pass makes it switchable.
float loom_shadow(vec3 worldPos, vec3 worldNormal) {
#if defined(SHADOW)
    vec3 n = normalize(worldNormal);
    vec3 l = loom_lightDirection(worldPos);
    float texel = loom_shadowTexel(worldPos);
    // Normal offset, growing at grazing angles where acne would be, and a bias towards the
    // light.
    float grazing = clamp(1.0 - dot(n, l), 0.0, 1.0);
    vec3 p = worldPos + n * texel * loom_ShadowBias.x * (0.5 + grazing) +
             l * texel * loom_ShadowBias.y;
    // One hardware-compared bilinear tap: 2x2 PCF. (Four of them spread over the receiver's
    // plane, a 3x3-texel tent, looked softer but cost 27 ms of a 160 ms frame on llvmpipe;
    // a uniform-controlled loop or branch between the two costs more than either.)
    return loom_shadowTap(p);
#else
    return 1.0;
#endif
}
#endif  // FRAGMENT

#endif  // LOOM_GLSL
