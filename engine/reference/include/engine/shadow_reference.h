#pragma once
// The Embree reference for shadows (docs/shadows.md): an Embree 3 scene built from the engine
// scene, shadow rays cast from the exact surface points the GPU shaded, and the comparison of
// the two shadow masks that `loom shadowcheck` prints.
//
//     loom::ShadowReference reference(scene);            // world-space triangles, BVH
//     loom::ShadowComparison c = loom::compareShadows(surfaces, light, reference, 1);
//     std::cout << c.mismatchPercent << "% wrong, IoU " << c.iou << '\n';
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <cstdint>
#include <memory>
#include <vector>

#include "engine/image.h"
#include "engine/scene.h"
#include "engine/surface_buffer.h"

namespace loom {

// The light as the comparison needs it.
struct ShadowLight {
    LightType type = LightType::Point;
    glm::vec3 position{0.0f};                // point, spot
    glm::vec3 direction{0.0f, 0.0f, -1.0f};  // where it shines (spot, directional); unit
};

// World-space triangles of every renderer that casts shadows, in an Embree scene.
class ShadowReference {
public:
    explicit ShadowReference(const Scene& scene);
    ~ShadowReference();
    ShadowReference(const ShadowReference&) = delete;
    ShadowReference& operator=(const ShadowReference&) = delete;

    // Moves the triangles to the scene's current transforms: refits when only transforms
    // changed, rebuilds when meshes or casters were added or removed.
    void update(const Scene& scene);

    // For each point (with its geometric normal), 1 if the light reaches it unoccluded,
    // 0 if a caster is in the way or the surface faces away from the light. Packets of rays
    // on all cores.
    std::vector<uint8_t> visibility(const std::vector<glm::vec3>& points,
                                    const std::vector<glm::vec3>& normals,
                                    const ShadowLight& light) const;

    size_t triangleCount() const;

    struct Impl;  // defined in shadow_reference.cpp

private:
    std::unique_ptr<Impl> mImpl;
};

struct ShadowComparison {
    long coveredPixels = 0;  // surface pixels the light reaches: the ones compared
    long wrongPixels = 0;
    long falseShadow = 0;        // GPU shadowed, reference lit
    long falseLit = 0;           // GPU lit, reference shadowed
    long outsideBandPixels = 0;  // wrong pixels farther than `bandPixels` from a reference edge
    int bandPixels = 1;
    double mismatchPercent = 0.0;  // wrong / covered * 100
    double iou = 1.0;              // of the shadowed sets (1 when both are empty)
    double referenceMs = 0.0;      // time to compute the reference mask
    // Black: no surface or not reached; gray levels: agreement (lit lighter); red: false
    // shadow; cyan: false lit; both brighter outside the edge band.
    Image difference;
};

// GPU visibility is thresholded at 0.5. A reference edge pixel is a covered pixel with a
// 4-neighbour of the other reference state.
ShadowComparison compareShadows(const SurfaceBuffer& gpu, const ShadowLight& light,
                                const ShadowReference& reference, int bandPixels);

}  // namespace loom
