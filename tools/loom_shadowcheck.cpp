#include <engine/renderer.h>
#include <engine/truth_view.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>

#include "commands.h"
#include "light_truth.h"
#include "open_scene.h"

namespace loom::tools {

const char* lightTypeName(LightType t) {
    switch (t) {
        case LightType::Directional: return "directional";
        case LightType::Point: return "point";
        case LightType::Spot: return "spot";
    }
    return "?";
}

nlohmann::json lightTruthJson(const LightTruth& light) {
    const ShadowComparison& c = light.comparison;
    return {{"light", light.name},
            {"type", lightTypeName(light.type)},
            {"covered_px", c.coveredPixels},
            {"mismatch_pct", c.mismatchPercent},
            {"false_shadow_px", c.falseShadow},
            {"false_lit_px", c.falseLit},
            {"iou", c.iou},
            {"outside_band_px", c.outsideBandPixels},
            {"band_px", c.bandPixels},
            {"reference_ms", c.referenceMs}};
}

namespace {

struct ShadowCheckOptions {
    std::string scene;
    std::string light;
    int width = 512, height = 512;
    std::string out;
    bool json = false;
    int band = 1;
    double maxMismatchPercent = 0.1;
    double minIou = 0.99;
    ShadowTuning tuning;
    std::vector<float> shift;
};

// DIFF.png -> DIFF-Sun.png when several lights are checked.
std::string diffPath(const std::string& out, const std::string& light, bool several) {
    if (!several) return out;
    std::filesystem::path p(out);
    return (p.parent_path() / (p.stem().string() + "-" + light + p.extension().string())).string();
}

// Whether one light's comparison holds; prints its line (unless --json) and gives its JSON
// result, whose "pass" says so.
nlohmann::json reportLight(const ShadowCheckOptions& o, const LightTruth& light, bool several) {
    const ShadowComparison& c = light.comparison;
    bool pass =
        c.outsideBandPixels == 0 && c.mismatchPercent <= o.maxMismatchPercent && c.iou >= o.minIou;
    if (!o.out.empty()) writePng(diffPath(o.out, light.name, several), c.difference);
    if (!o.json)
        std::printf(
            "%-12s %-11s covered %7ld px  wrong %5.3f %% (%ld false shadow, %ld false "
            "lit)  IoU %.4f  outside %d-px band %ld  reference %.1f ms  %s\n",
            light.name.c_str(), lightTypeName(light.type), c.coveredPixels, c.mismatchPercent,
            c.falseShadow, c.falseLit, c.iou, c.bandPixels, c.outsideBandPixels, c.referenceMs,
            pass ? "ok" : "FAILED");
    nlohmann::json result = lightTruthJson(light);
    result["pass"] = pass;
    return result;
}

int shadowcheck(const ShadowCheckOptions& o) {
    auto opened = openScene({"loom shadowcheck", o.scene});
    if (!opened) return 1;
    const Scene& scene = *opened->scene;
    std::vector<NodeId> lights = shadowCastingLights(scene, o.light);
    if (lights.empty()) {
        std::cerr << o.scene << ": no shadow-casting light"
                  << (o.light.empty() ? "" : " named '" + o.light + "'") << '\n';
        return 1;
    }
    Renderer renderer(opened->assets);
    renderer.shadows = o.tuning;
    if (o.shift.size() == 2) renderer.shadows.shiftTexels = {o.shift[0], o.shift[1]};
    View view = sceneCameraView(scene, scene.firstCamera(), float(o.width) / float(o.height));
    // The truth view's comparison (engine/truth_view.h): `loom render --truth-view` and the
    // editor count with the same.
    TruthView truth;
    truth.compute(scene, view, renderer, o.width, o.height, lights, o.band);
    nlohmann::json results = nlohmann::json::array();
    bool failed = false;
    for (const LightTruth& light : truth.lights()) {
        results.push_back(reportLight(o, light, lights.size() > 1));
        failed |= !results.back()["pass"].get<bool>();
    }
    printProblems(renderer.problems());
    if (o.json)
        std::cout << nlohmann::json{{"scene", o.scene},
                                    {"width", o.width},
                                    {"height", o.height},
                                    {"lights", results}}
                         .dump()
                  << '\n';
    return failed ? 1 : 0;
}

}  // namespace

Run addShadowcheck(CLI::App& app) {
    auto o = std::make_shared<ShadowCheckOptions>();
    auto* cmd = app.add_subcommand(
        "shadowcheck",
        "Compare the GPU's shadows with Embree's for each shadow-casting light: shadow rays from "
        "the exact points the GPU shaded. Fails (exit 1) unless every light has 0 wrong pixels "
        "outside the edge band, at most 0.1 % wrong overall and shadow IoU >= 0.99.");
    cmd->add_option("scene", o->scene, ".gltf or .glb file")->required()->check(CLI::ExistingFile);
    cmd->add_option("--light", o->light, "check only the light with this node name");
    cmd->add_option("--width", o->width, "view width in pixels")->check(CLI::Range(16, 8192));
    cmd->add_option("--height", o->height, "view height in pixels")->check(CLI::Range(16, 8192));
    cmd->add_option("--out", o->out, "difference image (PNG; -LIGHT is added with several lights)");
    cmd->add_option("--band", o->band, "edge band in pixels (default 1)")->check(CLI::Range(0, 64));
    cmd->add_flag("--json", o->json, "one JSON object on standard output");
    auto* tuning = "shadow tuning (to explore biases; defaults are the engine's)";
    cmd->add_option("--normal-offset", o->tuning.normalOffsetTexels, "normal offset in texels")
        ->group(tuning);
    cmd->add_option("--depth-bias", o->tuning.depthBiasTexels, "bias towards the light in texels")
        ->group(tuning);
    cmd->add_option("--slope-factor", o->tuning.slopeFactor, "polygon offset factor")
        ->group(tuning);
    cmd->add_option("--slope-units", o->tuning.slopeUnits, "polygon offset units")->group(tuning);
    cmd->add_option("--shift", o->shift, "shift the 2D shadow matrices by X Y texels")
        ->expected(2)
        ->group(tuning);
    return [o] { return shadowcheck(*o); };
}

}  // namespace loom::tools
