#pragma once
// The Embree reference for shadows (docs/shadows.md): an Embree 3 scene built from the engine
// scene, shadow rays cast from the exact surface points the GPU shaded, the comparison of the
// two shadow masks that `loom shadowcheck` prints, and the truth view's overlay of it.
//
//     loom::ShadowReference reference(scene);            // world-space triangles, BVH
//     loom::ShadowComparison c = loom::compareShadows(surfaces, light, reference, 1);
//     std::cout << c.mismatchPercent << "% wrong, IoU " << c.iou << '\n';
//     loom::blendOver(picture, loom::truthOverlay({&c}));  // the truth view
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
    // The same for every pixel of a shadow debug render, straight from its buffers: -1 where
    // it has no surface the light reaches, else 1 lit, 0 shadowed. Into `state`, whose memory
    // is reused when it has the size (the truth view traces every update).
    void visibility(const SurfaceBuffer& surfaces, const ShadowLight& light,
                    std::vector<int8_t>& state) const;

    size_t triangleCount() const;

    struct Impl;  // defined in shadow_reference.cpp

private:
    std::unique_ptr<Impl> mImpl;
};

// What the comparison found at one pixel (ShadowComparison::verdicts).
enum class ShadowVerdict : uint8_t {
    NotCompared,     // no surface, or the light does not reach it
    Lit,             // both lit
    Shadowed,        // both shadowed
    FalseShadow,     // GPU shadowed, reference lit (acne, over-darkening), within the edge band
    FalseLit,        // GPU lit, reference shadowed (peter-panning, leaks), within the edge band
    FalseShadowOut,  // ... farther than the band from a reference edge
    FalseLitOut,
};

struct ShadowComparison {
    long coveredPixels = 0;  // surface pixels the light reaches: the ones compared
    long wrongPixels = 0;
    long falseShadow = 0;        // GPU shadowed, reference lit
    long falseLit = 0;           // GPU lit, reference shadowed
    long outsideBandPixels = 0;  // wrong pixels farther than `bandPixels` from a reference edge
    int bandPixels = 1;
    double mismatchPercent = 0.0;         // wrong / covered * 100
    double iou = 1.0;                     // of the shadowed sets (1 when both are empty)
    double referenceMs = 0.0;             // time to compute the reference mask
    std::vector<ShadowVerdict> verdicts;  // per pixel, rows top to bottom
    // Black: no surface or not reached; gray levels: agreement (lit lighter); red: false
    // shadow; cyan: false lit; both brighter outside the edge band.
    Image difference;
};

// The light of a node: where its world transform puts it and where its -Z axis points.
ShadowLight shadowLightOf(const Scene& scene, NodeId light);

// Embree's answer for the pixels a shadow debug render covers (a surface the light reaches),
// and each pixel's distance to the nearest of its shadow edges: what a comparison needs of the
// reference. It depends on the surfaces' points and normals only, not on the GPU's
// visibility, so one serves every render of the same view (Fix bias tries many biases).
struct ReferenceShadows {
    int width = 0, height = 0;
    std::vector<int8_t> state;      // per pixel: -1 not compared, 0 shadowed, 1 lit
    std::vector<int> edgeDistance;  // Chebyshev pixels to the nearest reference edge pixel
    double ms = 0.0;                // time to trace the rays
};
ReferenceShadows traceReference(const SurfaceBuffer& gpu, const ShadowLight& light,
                                const ShadowReference& reference);
// The same into `out`, its memory reused.
void traceReference(const SurfaceBuffer& gpu, const ShadowLight& light,
                    const ShadowReference& reference, ReferenceShadows& out);

// GPU visibility is thresholded at 0.5. A reference edge pixel is a covered pixel with a
// 4-neighbour of the other reference state. The pixels compared are the reference's (those
// `truth` was traced for: the same view as `gpu`'s).
ShadowComparison compareShadows(const SurfaceBuffer& gpu, const ReferenceShadows& truth,
                                int bandPixels);
// The same into `out`, its images' memory reused.
void compareShadows(const SurfaceBuffer& gpu, const ReferenceShadows& truth, int bandPixels,
                    ShadowComparison& out);
// traceReference, then the comparison.
ShadowComparison compareShadows(const SurfaceBuffer& gpu, const ShadowLight& light,
                                const ShadowReference& reference, int bandPixels);

// [SECTION] The truth view (docs/shadows.md)
// Colours of the truth view's overlay, RGBA: wrong pixels outside the edge band opaque, those
// inside it translucent; every other pixel fully transparent (the scene untouched). Magenta
// shows on the lit surfaces where false shadow falls, green on the shadowed ones where light
// leaks, and the two stay apart for colour-blind eyes (the pair microscopy uses).
inline constexpr uint8_t kTruthFalseShadow[3] = {255, 0, 255};  // magenta
inline constexpr uint8_t kTruthFalseLit[3] = {0, 255, 64};      // green
inline constexpr uint8_t kTruthInBandAlpha = 110;

// The overlay of several lights' comparisons of one view (all of one size): a pixel wrong for
// any light takes its colour, outside the band before inside it, false shadow before false lit.
Image truthOverlay(const std::vector<const ShadowComparison*>& lights);
void truthOverlay(const std::vector<const ShadowComparison*>& lights, Image& out);
// `overlay` blended over `picture` (the same size; byte values, as a UI blends it over an
// image on screen).
void blendOver(Image& picture, const Image& overlay);

}  // namespace loom
