// `loom bench truth`: the truth view's update after a light moves (docs/benchmarks.md), as the
// editor's scene view does it: the light moves, the frame is drawn (its shadow map with it),
// then TruthView::update renders the light's shadow debug buffers, traces Embree's rays and
// compares them. Offscreen, no window.
#include <engine/renderer.h>
#include <engine/truth_view.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>

#include <glm/gtc/quaternion.hpp>

#include "commands.h"
#include "open_scene.h"

namespace loom::tools {

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

double percentile(std::vector<double> v, double p) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, size_t(p * double(v.size() - 1) + 0.5))];
}

struct Series {
    std::vector<double> update, gpu, reference, compare, frame;
    long covered = 0;
};

// Moves `light` a little, back and forth (a point or spot light along x by 5 cm, a
// directional one turned by half a degree), draws the frame, then times the truth view's
// update; `samples` times after two warm-up moves (programs built, the reference made).
Series timeUpdates(const TruthBench& o, Scene& scene, Renderer& renderer, NodeId light,
                   const std::vector<NodeId>& shown) {
    RenderTarget target(o.width, o.height);
    View view = sceneCameraView(scene, scene.firstCamera(), float(o.width) / float(o.height));
    TruthView truth;
    Series series;
    Transform& at = scene.node(light).local;
    const bool directional = scene.node(light).light->type == LightType::Directional;
    for (int i = 0; i < o.samples + 2; ++i) {
        const float sign = i % 2 ? -1.0f : 1.0f;
        if (directional)
            at.rotation =
                glm::angleAxis(glm::radians(0.5f) * sign, glm::vec3(0, 1, 0)) * at.rotation;
        else
            at.translation.x += 0.05f * sign;
        Clock::time_point start = Clock::now();
        renderer.render(scene, view, target);
        finishGpu();
        const double frame = msSince(start);
        start = Clock::now();
        const bool computed = truth.update(scene, view, renderer, o.width, o.height, shown);
        const double update = msSince(start);
        if (i < 2 || !computed) continue;
        series.update.push_back(update);
        series.gpu.push_back(truth.times().gpu);
        series.reference.push_back(truth.times().reference);
        series.compare.push_back(truth.times().compare);
        series.frame.push_back(frame);
    }
    for (const LightTruth& l : truth.lights()) series.covered += l.comparison.coveredPixels;
    return series;
}

}  // namespace

int benchTruth(const TruthBench& o) {
    auto opened = openScene({"loom bench truth", o.scene});
    if (!opened) return 1;
    Scene& scene = *opened->scene;
    std::vector<NodeId> lights = shadowCastingLights(scene, o.light);
    if (lights.empty()) {
        std::cerr << "loom bench truth: " << o.scene << ": no shadow-casting light"
                  << (o.light.empty() ? "" : " named '" + o.light + "'") << '\n';
        return 1;
    }
    Renderer renderer(opened->assets);
    // Each light as the selected one, then (several) every light at once, the first moving.
    std::vector<std::vector<NodeId>> runs;
    for (NodeId id : lights) runs.push_back({id});
    if (lights.size() > 1) runs.push_back(lights);
    nlohmann::json results = nlohmann::json::array();
    for (const std::vector<NodeId>& shown : runs) {
        Series t = timeUpdates(o, scene, renderer, shown.front(), shown);
        nlohmann::json names = nlohmann::json::array();
        std::string label;
        for (NodeId id : shown) {
            names.push_back(scene.node(id).name);
            label += (label.empty() ? "" : "+") + scene.node(id).name;
        }
        results.push_back({{"lights", names},
                           {"moved", scene.node(shown.front()).name},
                           {"samples", t.update.size()},
                           {"covered_px", t.covered},
                           {"p50_ms", percentile(t.update, 0.5)},
                           {"p95_ms", percentile(t.update, 0.95)},
                           {"gpu_ms_p50", percentile(t.gpu, 0.5)},
                           {"reference_ms_p50", percentile(t.reference, 0.5)},
                           {"compare_ms_p50", percentile(t.compare, 0.5)},
                           {"frame_ms_p50", percentile(t.frame, 0.5)}});
        if (!o.json)
            std::printf(
                "%-24s update p50 %6.1f ms, p95 %6.1f (GPU %5.1f, Embree %5.1f, compare "
                "%5.1f; %ld px compared); the frame before it %5.1f ms\n",
                label.c_str(), percentile(t.update, 0.5), percentile(t.update, 0.95),
                percentile(t.gpu, 0.5), percentile(t.reference, 0.5), percentile(t.compare, 0.5),
                t.covered, percentile(t.frame, 0.5));
    }
    if (o.json)
        std::cout << nlohmann::json{{"scene", o.scene},
                                    {"width", o.width},
                                    {"height", o.height},
                                    {"renderer", opened->gpu->renderer()},
                                    {"runs", results}}
                         .dump()
                  << '\n';
    else
        std::printf("%s at %dx%d, %d samples each, on %s\n", o.scene.c_str(), o.width, o.height,
                    o.samples, opened->gpu->renderer().c_str());
    return 0;
}

}  // namespace loom::tools
