#pragma once
// Shadow maps: light-space matrices fitted per light type, and their GL depth textures.
// Private to the engine; the renderer draws the casters into them.
#include <epoxy/gl.h>

#include <array>
#include <vector>

#include "engine/renderer.h"

namespace loom {

// The light-space transforms of one light's shadow map and what the lookup needs.
struct ShadowProjection {
    std::array<glm::mat4, 6> viewProj{};  // one for 2D maps, six (GL cube face order) for cubes
    int faces = 1;
    float texelWorld = 0.0f;  // world size of a texel (directional) or per unit distance
    float nearPlane = 0.0f, farPlane = 0.0f;  // cube maps
};

// Directional: orthographic, covering what the camera sees of the scene (the camera frustum
// clipped by the scene's bounds), with every caster between it and the light; the extent is
// quantised and the origin snapped to whole texels so the map does not swim as the camera
// moves.
ShadowProjection fitDirectional(glm::vec3 direction, const View& camera, const Bounds& scene,
                                int resolution);
// Spot: perspective from the light over its outer cone.
ShadowProjection fitSpot(glm::vec3 position, glm::vec3 direction, float outerCone, float range,
                         const Bounds& scene, int resolution);
// Point: six 90-degree faces.
ShadowProjection fitPoint(glm::vec3 position, float range, const Bounds& scene, int resolution);

// A depth texture (2D or cube, 32-bit float, hardware comparison) and its framebuffer.
struct ShadowMap {
    GLuint texture = 0, framebuffer = 0;
    bool cube = false;
    int resolution = 0;
    ShadowProjection projection;
    uint64_t signature = 0;  // of what was drawn into it (renderShadowMaps), 0: nothing yet
    ~ShadowMap();
    void allocate(bool cube, int resolution);  // no-op when already so
    void bindFace(int face) const;             // as the draw framebuffer, viewport set
};

// 1x1 depth textures that compare as fully lit, bound when a light has no map.
struct ShadowFallback {
    GLuint texture2D = 0, cube = 0;
    ~ShadowFallback();
    void create();
};

// The shadow debug render's float targets (Renderer::renderShadowDebug): the shaded point and
// its visibility, the geometric normal and whether the light reaches it, and a depth buffer.
struct ShadowDebugTargets {
    int width = 0, height = 0;
    GLuint framebuffer = 0, colors[2] = {0, 0}, depth = 0;
    ShadowDebugTargets(int width, int height);
    ~ShadowDebugTargets();
    ShadowDebugTargets(const ShadowDebugTargets&) = delete;
    ShadowDebugTargets& operator=(const ShadowDebugTargets&) = delete;
    // One attachment's pixels as GL stores them, bottom row first (the debug render draws
    // upside down, so that this is the image's top row), into `out` (kept when of the size).
    void read(int attachment, std::vector<glm::vec4>& out) const;
};

}  // namespace loom
