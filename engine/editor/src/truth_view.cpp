// The truth view (docs/shadows.md): the GPU's shadow debug render of each light, Embree's rays
// from the same points, their comparison and overlay; when to compute them again; Fix bias.
#include "engine/truth_view.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>

#include "engine/signature.h"
#include "engine/variants.h"

namespace loom {

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// What the debug render and the reference see of the scene: every transform, light, mesh and
// renderer (its material and effect decide the culling, its switches the shadows), and the
// global keywords.
uint64_t sceneSignature(const Scene& scene) {
    Signature s;
    s.add(scene.nodes.size());
    for (NodeId id = 0; id < scene.nodes.size(); ++id) {
        const Node& node = scene.node(id);
        s.add(scene.worldMatrix(id));
        s.add(node.light.has_value());
        if (const std::optional<Light>& l = node.light) {
            s.add(l->type);
            s.add(l->range);
            s.add(l->innerConeAngle);
            s.add(l->outerConeAngle);
            s.add(l->castShadows);
            s.add(l->shadowResolution);
            s.add(l->shadowBias);
        }
        s.add(node.renderers.size());
        for (const MeshRenderer& r : node.renderers) {
            s.add(r.mesh.get());
            if (r.mesh) s.add(r.mesh->revision);
            s.add(r.material.get());
            if (r.material) {
                s.add(r.material->revision);
                s.add(r.material->effect.get());
                if (r.material->effect) s.add(r.material->effect->revision);
            }
            s.add(r.castShadows);
            s.add(r.receiveShadows);
        }
    }
    for (const auto& [keyword, on] : globalKeywords()) {
        s.text(keyword);
        s.add(on);
    }
    return s.value;
}

uint64_t viewSignature(uint64_t scene, const View& view, const Renderer& renderer, int width,
                       int height, const std::vector<NodeId>& lights, int bandPixels) {
    Signature s;
    s.add(scene);
    s.add(view.view);
    s.add(view.projection);
    s.add(view.position);
    s.add(width);
    s.add(height);
    s.add(bandPixels);
    const ShadowTuning& t = renderer.shadows;
    s.add(t.normalOffsetTexels);
    s.add(t.depthBiasTexels);
    s.add(t.slopeFactor);
    s.add(t.slopeUnits);
    s.add(t.shiftTexels);
    s.add(lights.size());
    for (NodeId id : lights) s.add(id);
    return s.value == 0 ? 1 : s.value;
}

bool castsShadows(const Scene& scene, NodeId id) {
    return id < scene.nodes.size() && scene.node(id).light && scene.node(id).light->castShadows;
}

// A comparison's wrong pixels as Fix bias ranks them: those outside the band first.
struct Score {
    long outside = 0, wrong = 0;
    bool operator<(const Score& o) const {
        return outside != o.outside ? outside < o.outside : wrong < o.wrong;
    }
};

}  // namespace

std::vector<NodeId> shadowCastingLights(const Scene& scene, const std::string& name) {
    std::vector<NodeId> lights;
    for (NodeId id = 0; id < scene.nodes.size(); ++id)
        if (castsShadows(scene, id) && (name.empty() || scene.node(id).name == name))
            lights.push_back(id);
    return lights;
}

std::vector<NodeId> truthLights(const Scene& scene, NodeId selection) {
    if (castsShadows(scene, selection)) return {selection};
    return shadowCastingLights(scene);
}

TruthView::TruthView() = default;
TruthView::~TruthView() = default;

// Made from the scene at the first compute (a static, high-quality BVH: what `loom
// shadowcheck` traces); moved to the scene's state when it changed since.
ShadowReference& TruthView::reference(const Scene& scene) {
    if (!mReference)
        mReference = std::make_unique<ShadowReference>(scene);
    else
        mReference->update(scene);
    return *mReference;
}

void TruthView::compute(const Scene& scene, const View& view, Renderer& renderer, int width,
                        int height, const std::vector<NodeId>& lights, int bandPixels) {
    const Clock::time_point start = Clock::now();
    mTimes = {};
    ShadowReference& rays = reference(scene);
    mTimes.reference += msSince(start);  // building or refitting the BVH
    // The last compute's buffers are reused (no new memory, no page faults: on a loaded
    // machine those cost more than the rays).
    std::vector<LightTruth> previous = std::move(mLights);
    mLights.clear();
    for (NodeId id : lights) {
        if (!castsShadows(scene, id)) continue;
        Clock::time_point t = Clock::now();
        renderer.renderShadowDebug(scene, view, id, width, height, mSurfaces);
        mTimes.gpu += msSince(t);
        t = Clock::now();
        traceReference(mSurfaces, shadowLightOf(scene, id), rays, mTruth);
        mTimes.reference += mTruth.ms;
        const double traced = msSince(t);
        t = Clock::now();
        LightTruth light;
        if (mLights.size() < previous.size()) light = std::move(previous[mLights.size()]);
        const Node& node = scene.node(id);
        light.light = id;
        light.name = node.name;
        light.type = node.light->type;
        compareShadows(mSurfaces, mTruth, bandPixels, light.comparison);
        mLights.push_back(std::move(light));
        mTimes.compare += msSince(t) + (traced - mTruth.ms);  // the edge distances are the rest
    }
    const Clock::time_point t = Clock::now();
    std::vector<const ShadowComparison*> comparisons;
    for (const LightTruth& l : mLights) comparisons.push_back(&l.comparison);
    truthOverlay(comparisons, mOverlay);
    if (mOverlay.width == 0)  // no light: a transparent overlay of the view's size
        mOverlay = Image{width, height, std::vector<uint8_t>(size_t(width) * height * 4, 0)};
    mTimes.compare += msSince(t);
    mWidth = width;
    mHeight = height;
    ++mComputed;
    mTimes.total = msSince(start);
    mSignature =
        viewSignature(sceneSignature(scene), view, renderer, width, height, lights, bandPixels);
}

bool TruthView::update(const Scene& scene, const View& view, Renderer& renderer, int width,
                       int height, const std::vector<NodeId>& lights, int bandPixels) {
    uint64_t now =
        viewSignature(sceneSignature(scene), view, renderer, width, height, lights, bandPixels);
    if (now == mSignature) return false;
    compute(scene, view, renderer, width, height, lights, bandPixels);
    return true;
}

std::vector<BiasFix> TruthView::fixBias(Scene& scene, const View& view, Renderer& renderer,
                                        int width, int height, const std::vector<NodeId>& lights,
                                        int bandPixels) {
    std::vector<BiasFix> fixes;
    ShadowReference& rays = reference(scene);
    for (NodeId id : lights) {
        if (!castsShadows(scene, id)) continue;
        Light& light = *scene.node(id).light;
        BiasFix fix{id, scene.node(id).name, light.shadowBias, light.shadowBias};
        // The reference's answer depends on the surfaces' points only: traced once.
        renderer.renderShadowDebug(scene, view, id, width, height, mSurfaces);
        traceReference(mSurfaces, shadowLightOf(scene, id), rays, mTruth);
        ShadowComparison current = compareShadows(mSurfaces, mTruth, bandPixels);
        fix.covered = current.coveredPixels;
        fix.wrongBefore = current.wrongPixels;
        fix.outsideBefore = current.outsideBandPixels;
        // Biases in hundredths, each rendered once.
        std::map<int, Score> scores;
        ShadowComparison c;  // each try's, its memory reused
        auto score = [&](int hundredths) {
            auto it = scores.find(hundredths);
            if (it != scores.end()) return it->second;
            light.shadowBias = float(hundredths) / 100.0f;
            renderer.renderShadowDebug(scene, view, id, width, height, mSurfaces);
            compareShadows(mSurfaces, mTruth, bandPixels, c);
            ++fix.tried;
            return scores[hundredths] = Score{c.outsideBandPixels, c.wrongPixels};
        };
        auto best = [&] {  // the lowest score seen; ties: the smaller bias
            auto b = scores.begin();
            for (auto it = scores.begin(); it != scores.end(); ++it)
                if (it->second < b->second) b = it;
            return b->first;
        };
        // A coarse scan, then a golden-section search between the best one's neighbours (the
        // wrong pixels fall as acne goes and rise as light leaks: one valley, mostly; the best
        // seen is kept wherever it was).
        const std::vector<int> coarse = {0, 12, 25, 50, 75, 100, 150, 200, 300, 400, 600, 800};
        for (int h : coarse) score(h);
        int at = int(std::find(coarse.begin(), coarse.end(), best()) - coarse.begin());
        int lo = coarse[std::max(at - 1, 0)], hi = coarse[std::min(at + 1, int(coarse.size()) - 1)];
        while (hi - lo > 3) {
            int a = hi - int(std::lround(0.618 * (hi - lo))),
                b = lo + int(std::lround(0.618 * (hi - lo)));
            if (a == b) ++b;
            if (score(b) < score(a))
                lo = a;
            else
                hi = b;
        }
        for (int h = lo; h <= hi; ++h) score(h);
        Score chosen = scores[best()];
        Score kept{current.outsideBandPixels, current.wrongPixels};
        light.shadowBias = chosen < kept ? float(best()) / 100.0f : fix.before;
        fix.after = light.shadowBias;
        fix.wrongAfter = chosen < kept ? chosen.wrong : kept.wrong;
        fix.outsideAfter = chosen < kept ? chosen.outside : kept.outside;
        fixes.push_back(fix);
    }
    compute(scene, view, renderer, width, height, lights, bandPixels);
    return fixes;
}

}  // namespace loom
