// The truth view (docs/shadows.md): the GPU's shadow debug render of each light, Embree's rays
// from the same points, their comparison and overlay; when to compute them again; Fix bias.
#include "engine/truth_view.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <optional>

#include "engine/signature.h"
#include "engine/variants.h"

namespace loom {

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// What the debug renders and the reference see of the scene but its lights: every transform,
// mesh and renderer (its material and effect decide the culling, its switches the shadows), and
// the global keywords.
uint64_t geometrySignature(const Scene& scene) {
    Signature s;
    s.add(scene.nodes.size());
    for (NodeId id = 0; id < scene.nodes.size(); ++id) {
        const Node& node = scene.node(id);
        s.add(node.renderers.size());
        if (node.renderers.empty()) continue;
        s.add(scene.worldMatrix(id));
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

// What every light's comparison depends on besides the light: the geometry, the view, the size,
// the band and the renderer's shadow tuning.
uint64_t viewSignature(uint64_t geometry, const View& view, const Renderer& renderer, int width,
                       int height, int bandPixels) {
    Signature s;
    s.add(geometry);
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
    return s.value;
}

// One light's comparison: the view's signature, the light's place and what shapes its shadow.
// Never 0 (TruthView's "nothing computed").
uint64_t lightSignature(uint64_t viewSig, const Scene& scene, NodeId id) {
    Signature s;
    s.add(viewSig);
    s.add(id);
    s.add(scene.worldMatrix(id));
    const Light& l = *scene.node(id).light;
    s.add(l.type);
    s.add(l.range);
    s.add(l.innerConeAngle);
    s.add(l.outerConeAngle);
    s.add(l.shadowResolution);
    s.add(l.shadowBias);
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
    invalidate();
    update(scene, view, renderer, width, height, lights, bandPixels);
}

bool TruthView::update(const Scene& scene, const View& view, Renderer& renderer, int width,
                       int height, const std::vector<NodeId>& lights, int bandPixels) {
    const uint64_t viewSig =
        viewSignature(geometrySignature(scene), view, renderer, width, height, bandPixels);
    std::vector<NodeId> shown;
    std::vector<uint64_t> signatures;
    for (NodeId id : lights)
        if (castsShadows(scene, id)) {
            shown.push_back(id);
            signatures.push_back(lightSignature(viewSig, scene, id));
        }
    if (mValid && signatures == mLightSignatures && width == mWidth && height == mHeight) {
        for (LightTruth& l : mLights) l.name = scene.node(l.light).name;  // a rename shows
        return false;
    }
    if (!mValid) mLightSignatures.clear();  // nothing kept

    const Clock::time_point start = Clock::now();
    mTimes = {};
    mRecomputed = 0;
    // A light whose signature is one computed last time keeps its comparison (moving one light
    // with every light shown computes that one); the others are computed, in the buffers of
    // those no longer shown (no new memory, no page faults: on a loaded machine those cost more
    // than the rays).
    std::vector<LightTruth> previous = std::move(mLights);
    std::vector<uint64_t> previousSignatures = std::move(mLightSignatures);
    std::vector<bool> reused(previous.size(), false);
    std::vector<std::optional<size_t>> keep(shown.size());
    for (size_t i = 0; i < shown.size(); ++i)
        for (size_t j = 0; j < std::min(previous.size(), previousSignatures.size()); ++j)
            if (!reused[j] && previousSignatures[j] == signatures[i] &&
                previous[j].light == shown[i]) {
                keep[i] = j;
                reused[j] = true;
                break;
            }
    std::vector<LightTruth> spare;
    for (size_t j = 0; j < previous.size(); ++j)
        if (!reused[j]) spare.push_back(std::move(previous[j]));
    mLights.assign(shown.size(), LightTruth{});
    ShadowReference* rays = nullptr;
    for (size_t i = 0; i < shown.size(); ++i) {
        if (keep[i]) {
            mLights[i] = std::move(previous[*keep[i]]);
            continue;
        }
        if (!rays) {
            Clock::time_point t = Clock::now();
            rays = &reference(scene);
            mTimes.reference += msSince(t);  // building or refitting the BVH
        }
        const NodeId id = shown[i];
        Clock::time_point t = Clock::now();
        renderer.renderShadowDebug(scene, view, id, width, height, mSurfaces);
        mTimes.gpu += msSince(t);
        t = Clock::now();
        traceReference(mSurfaces, shadowLightOf(scene, id), *rays, mTruth);
        mTimes.reference += mTruth.ms;
        const double traced = msSince(t);
        t = Clock::now();
        LightTruth& light = mLights[i];
        if (!spare.empty()) {
            light = std::move(spare.back());
            spare.pop_back();
        }
        const Node& node = scene.node(id);
        light.light = id;
        light.name = node.name;
        light.type = node.light->type;
        compareShadows(mSurfaces, mTruth, bandPixels, light.comparison);
        ++mRecomputed;
        mTimes.compare += msSince(t) + (traced - mTruth.ms);  // the edge distances are the rest
    }
    for (size_t i = 0; i < shown.size(); ++i) mLights[i].name = scene.node(shown[i]).name;
    const Clock::time_point t = Clock::now();
    std::vector<const ShadowComparison*> comparisons;
    for (const LightTruth& l : mLights) comparisons.push_back(&l.comparison);
    truthOverlay(comparisons, mOverlay);
    if (mOverlay.width == 0)  // no light: a transparent overlay of the view's size
        mOverlay = Image{width, height, std::vector<uint8_t>(size_t(width) * height * 4, 0)};
    mTimes.compare += msSince(t);
    mWidth = width;
    mHeight = height;
    mLightSignatures = std::move(signatures);
    mValid = true;
    ++mComputed;
    mTimes.total = msSince(start);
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
