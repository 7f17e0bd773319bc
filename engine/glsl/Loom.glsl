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
#endif  // FRAGMENT

#endif  // LOOM_GLSL
