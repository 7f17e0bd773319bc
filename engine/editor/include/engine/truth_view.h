#pragma once
// The truth view (docs/shadows.md): for a view of the scene, each shadow-casting light's GPU
// shadows against Embree's, from the exact points the GPU shaded (Renderer::renderShadowDebug,
// then compareShadows), with the overlay the editor's scene view and `loom render --truth-view`
// draw over the picture. `loom shadowcheck` counts with the same class, so the three give the
// same numbers for the same view. Fix bias searches a light's `shadowBias` for the fewest wrong
// pixels of a view.
//
//     loom::TruthView truth;
//     truth.compute(scene, view, renderer, 1280, 720, loom::shadowCastingLights(scene));
//     for (const loom::LightTruth& l : truth.lights())
//         std::cout << l.name << ": " << l.comparison.falseShadow << " false shadow px\n";
//     loom::blendOver(picture, truth.overlay());
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/renderer.h"
#include "engine/scene.h"
#include "engine/shadow_reference.h"

namespace loom {

// Every light that casts shadows, in node order; only those named `name` when it is not empty.
std::vector<NodeId> shadowCastingLights(const Scene& scene, const std::string& name = "");
// What the editor's truth view shows for a selection: the selected light when it casts
// shadows, else every shadow-casting light.
std::vector<NodeId> truthLights(const Scene& scene, NodeId selection);

struct LightTruth {
    NodeId light = kNoNode;
    std::string name;
    LightType type = LightType::Point;
    ShadowComparison comparison;
};

// Where an update's time went (milliseconds).
struct TruthTimes {
    double gpu = 0.0;        // shadow debug renders, read back
    double reference = 0.0;  // Embree's rays
    double compare = 0.0;    // edge bands, counts, the overlay
    double total = 0.0;
};

// One light's Fix bias: the bias it had and the one chosen, with their wrong pixels.
struct BiasFix {
    NodeId light = kNoNode;
    std::string name;
    float before = 1.0f, after = 1.0f;
    long wrongBefore = 0, wrongAfter = 0;
    long outsideBefore = 0, outsideAfter = 0;  // outside the edge band
    long covered = 0;
    int tried = 0;  // biases rendered
};

class TruthView {
public:
    TruthView();
    ~TruthView();
    TruthView(const TruthView&) = delete;
    TruthView& operator=(const TruthView&) = delete;

    // Renders each of `lights`' shadow debug buffers for `view` at width x height with
    // `renderer` (its shadow tuning included) and compares them with Embree's rays (the
    // reference follows the scene: refitted when only transforms changed, rebuilt otherwise).
    void compute(const Scene& scene, const View& view, Renderer& renderer, int width, int height,
                 const std::vector<NodeId>& lights, int bandPixels = 1);
    // compute() only where something it shows changed since the last one, light by light: a
    // light's comparison is made again when the light moved or its shadow settings changed, and
    // every light's when a transform, a mesh, a renderer's material or shadow switches, the
    // view, the size, the renderer's shadow tuning or the global keywords did. True when it
    // computed (recomputedLights() says how many).
    bool update(const Scene& scene, const View& view, Renderer& renderer, int width, int height,
                const std::vector<NodeId>& lights, int bandPixels = 1);
    // Forgets what was computed (the next update() computes every light).
    void invalidate() { mValid = false; }

    const std::vector<LightTruth>& lights() const { return mLights; }
    // truthOverlay() of every light computed (empty before the first compute()).
    const Image& overlay() const { return mOverlay; }
    int width() const { return mWidth; }
    int height() const { return mHeight; }
    int computed() const { return mComputed; }  // how many times compute() ran
    // The lights the last compute() or update() that computed rendered and compared again: the
    // others' comparisons were still what they show (one light moved with every light shown).
    int recomputedLights() const { return mRecomputed; }
    const TruthTimes& times() const { return mTimes; }

    // Fix bias: for each of `lights`, tries shadow biases from 0 to 8 and keeps the one whose
    // comparison from `view` has the fewest wrong pixels outside the edge band, then the fewest
    // wrong pixels (ties: the smaller bias), to 0.01. Sets it in the scene and computes the
    // view again. The reference's rays are traced once per light: they do not depend on the
    // bias.
    std::vector<BiasFix> fixBias(Scene& scene, const View& view, Renderer& renderer, int width,
                                 int height, const std::vector<NodeId>& lights, int bandPixels = 1);

private:
    std::unique_ptr<ShadowReference> mReference;
    std::vector<LightTruth> mLights;
    Image mOverlay;
    int mWidth = 0, mHeight = 0, mComputed = 0, mRecomputed = 0;
    std::vector<uint64_t> mLightSignatures;  // of mLights, as they were computed
    bool mValid = false;                     // mLights are what mLightSignatures say
    TruthTimes mTimes;
    SurfaceBuffer mSurfaces;  // the last light's debug render: its memory serves the next
    ReferenceShadows mTruth;  // ... and its rays'
    ShadowReference& reference(const Scene& scene);
};

}  // namespace loom
