#include <engine/renderer.h>
#include <engine/truth_view.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>

#include "commands.h"
#include "light_truth.h"
#include "open_scene.h"

namespace loom::tools {

namespace {

struct RenderOptions {
    std::string scene;
    std::string output;
    int width = 1280, height = 720;
    std::string camera;
    std::vector<std::string> keywords;
    bool truthView = false;  // Embree's verdict on the shadows over the picture
    std::string light;       // ... of this light only
    int band = 1;
    bool json = false;
};

// "SHADOW=off" -> global keyword switch; returns false for anything else.
bool applyKeyword(const std::string& spec) {
    size_t eq = spec.find('=');
    if (eq == std::string::npos || eq == 0) return false;
    std::string name = spec.substr(0, eq), value = spec.substr(eq + 1);
    if (value != "on" && value != "off") return false;
    setGlobalKeyword(name, value == "on");
    return true;
}

// The truth view over `picture` (docs/shadows.md); prints each light's counts (unless --json)
// and gives them as `loom shadowcheck --json` does.
nlohmann::json drawTruthView(const RenderOptions& o, const Scene& scene, const View& view,
                             Renderer& renderer, Image& picture) {
    TruthView truth;
    truth.compute(scene, view, renderer, o.width, o.height, shadowCastingLights(scene, o.light),
                  o.band);
    blendOver(picture, truth.overlay());
    nlohmann::json lights = nlohmann::json::array();
    for (const LightTruth& l : truth.lights()) {
        const ShadowComparison& c = l.comparison;
        if (!o.json)
            std::printf(
                "truth view: %-12s %-11s %ld false shadow px, %ld false lit px (%ld "
                "outside the %d-px band) of %ld px\n",
                l.name.c_str(), lightTypeName(l.type), c.falseShadow, c.falseLit,
                c.outsideBandPixels, c.bandPixels, c.coveredPixels);
        lights.push_back(lightTruthJson(l));
    }
    return lights;
}

int render(const RenderOptions& o) {
    for (const std::string& k : o.keywords)
        if (!applyKeyword(k)) {
            std::cerr << "loom render: --keyword wants NAME=on or NAME=off, got '" << k << "'\n";
            return 2;
        }
    // A broken scene is still drawn and written (its --help says so): the image shows what
    // is wrong. The status is 1 all the same.
    auto opened = openScene({"loom render", o.scene, SceneErrors::Draw});
    if (!opened) return 1;
    const Scene& scene = *opened->scene;
    NodeId camera = o.camera.empty() ? scene.firstCamera() : scene.find(o.camera);
    if (!o.camera.empty() && (camera == kNoNode || !scene.node(camera).camera)) {
        std::cerr << o.scene << ": no camera named '" << o.camera << "'\n";
        return 1;
    }
    if (o.truthView && shadowCastingLights(scene, o.light).empty()) {
        std::cerr << o.scene << ": no shadow-casting light"
                  << (o.light.empty() ? "" : " named '" + o.light + "'") << " for --truth-view\n";
        return 1;
    }
    Renderer renderer(opened->assets);
    RenderTarget target(o.width, o.height);
    View view = sceneCameraView(scene, camera, float(o.width) / float(o.height));
    FrameStats stats = renderer.render(scene, view, target);
    Image picture = target.readPixels();
    nlohmann::json truth;
    if (o.truthView) truth = drawTruthView(o, scene, view, renderer, picture);
    printProblems(renderer.problems());
    if (!writePng(o.output, picture)) {
        std::cerr << "loom render: cannot write " << o.output << '\n';
        return 1;
    }
    if (o.json)
        std::cout << nlohmann::json{{"scene", o.scene},
                                    {"output", o.output},
                                    {"width", o.width},
                                    {"height", o.height},
                                    {"draw_calls", stats.drawCalls},
                                    {"lights", truth}}
                         .dump()
                  << '\n';
    else
        std::cout << "wrote " << o.output << " (" << o.width << "x" << o.height << ", "
                  << stats.drawCalls << " draws: " << stats.basePasses << " base, "
                  << stats.lightPasses << " light, " << stats.shadowCasterDraws << " into "
                  << stats.shadowMaps << " shadow maps; " << opened->gpu->renderer() << ")\n";
    return opened->loadErrors || !renderer.problems().empty() ? 1 : 0;
}

}  // namespace

Run addRender(CLI::App& app) {
    auto o = std::make_shared<RenderOptions>();
    auto* cmd = app.add_subcommand(
        "render",
        "Render a glTF scene offscreen (no display needed) into a PNG. A scene "
        "with errors is rendered all the same, so that the image shows what is "
        "wrong: what can be read is drawn (a broken shader with the magenta error "
        "shader), the PNG written, the problems printed, and the exit status is 1.");
    cmd->add_option("scene", o->scene, ".gltf or .glb file")->required()->check(CLI::ExistingFile);
    cmd->add_option("-o,--output", o->output, "PNG file to write")->required();
    cmd->add_option("--width", o->width, "image width in pixels")->check(CLI::Range(1, 8192));
    cmd->add_option("--height", o->height, "image height in pixels")->check(CLI::Range(1, 8192));
    cmd->add_option("--camera", o->camera, "camera node name (default: the first camera)");
    cmd->add_option("--keyword", o->keywords,
                    "global keyword switch NAME=on|off, e.g. SHADOW=off (repeatable)");
    auto* truth = cmd->add_flag(
        "--truth-view", o->truthView,
        "the truth view over the picture (docs/shadows.md): Embree's shadow rays from the points "
        "the GPU shaded, for every shadow-casting light; false shadow (acne, over-darkening) "
        "magenta, false light (peter-panning, leaks) green, opaque outside the edge band and "
        "translucent "
        "within it, agreement untouched. Prints each light's counts, the same as `loom "
        "shadowcheck` gives for the same size and camera");
    cmd->add_option("--light", o->light, "the truth view of this light only (its node name)")
        ->needs(truth);
    cmd->add_option("--band", o->band, "the truth view's edge band in pixels (default 1)")
        ->check(CLI::Range(0, 64))
        ->needs(truth);
    cmd->add_flag("--json", o->json,
                  "one JSON object on standard output; with --truth-view its \"lights\" hold the "
                  "fields of `loom shadowcheck --json` (false_shadow_px, false_lit_px, ...)");
    return [o] { return render(*o); };
}

}  // namespace loom::tools
