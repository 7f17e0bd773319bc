#pragma once
// What the renderer's shadow debug render writes (Renderer::renderShadowDebug) and the Embree
// reference reads (engine/shadow_reference.h): plain data, so that neither knows the other.
#include <glm/vec4.hpp>

#include <vector>

namespace loom {

// What the GPU's shadow debug render wrote, one entry per pixel, rows top to bottom.
struct SurfaceBuffer {
    int width = 0, height = 0;
    // xyz: the world-space point the GPU shaded; w: the GPU's shadow visibility for the light
    // (1 lit, 0 shadowed; PCF gives values between). w < 0: no surface at this pixel.
    std::vector<glm::vec4> positionVisibility;
    // xyz: unit geometric normal of the visible side; w: 1 when the light reaches the point
    // (inside its range and, for a spot light, its outer cone), else 0.
    std::vector<glm::vec4> normalReached;
};

}  // namespace loom
