#include <engine/renderer.h>
#include <engine/variants.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <thread>

#include "commands.h"
#include "open_scene.h"

namespace loom::tools {

namespace {

struct VariantBench {
    std::string file;
    bool json = false;
    bool noDedup = false;
    int repeat = 5;
    unsigned threads = 0;
};

// Validates every variant to SPIR-V with a fresh compiler `repeat` times (after one warm-up
// run that pays glslang's one-time start-up) and reports the median.
int benchVariants(const VariantBench& o) {
    std::vector<Diagnostic> problems;
    std::optional<Effect> effect = loadEffectFile(o.file, problems);
    if (printProblems(problems) || !effect) return 1;
    std::vector<CompileStats> runs;
    for (int i = 0; i <= o.repeat; ++i) {
        VariantCompiler compiler(false);
        CompileStats stats = compiler.compileAll(*effect, o.threads, !o.noDedup);
        if (i > 0) runs.push_back(stats);
    }
    std::sort(runs.begin(), runs.end(),
              [](const CompileStats& a, const CompileStats& b) { return a.seconds < b.seconds; });
    const CompileStats& median = runs[runs.size() / 2];
    unsigned threads = o.threads ? o.threads : std::max(1u, std::thread::hardware_concurrency());
    if (o.json) {
        nlohmann::json out = {{"file", o.file},
                              {"variants", median.variants},
                              {"stage_compiles", median.stageCompiles},
                              {"seconds", median.seconds},
                              {"seconds_min", runs.front().seconds},
                              {"seconds_max", runs.back().seconds},
                              {"runs", runs.size()},
                              {"threads", threads},
                              {"deduplicated", !o.noDedup}};
        std::cout << out.dump() << '\n';
    } else {
        std::printf(
            "%s: %llu variants validated to SPIR-V with %llu stage compiles on %u "
            "threads: median %.3f s (min %.3f, max %.3f, %zu runs)\n",
            o.file.c_str(), (unsigned long long)median.variants,
            (unsigned long long)median.stageCompiles, threads, median.seconds, runs.front().seconds,
            runs.back().seconds, runs.size());
    }
    return 0;
}

struct FrameBench {
    std::string scene;
    int width = 1280, height = 720;
    int frames = 30;
    bool json = false;
    bool noShadowCache = false;
    bool noLightVolumes = false;
    bool flat = false;              // every object with the built-in Flat material
    bool noShadows = false;         // no light casts shadows
    std::vector<std::string> only;  // keep only the lights of these nodes
};

// Turns the loaded scene into the variant `o` asks for; false (with a message) for a light
// name the scene has not.
bool adaptScene(const FrameBench& o, Scene& scene, AssetCache& assets) {
    for (const std::string& name : o.only) {
        bool found = false;
        for (const Node& n : scene.nodes) found |= n.light && n.name == name;
        if (!found) {
            std::cerr << "loom bench frame: " << o.scene << " has no light node named '" << name
                      << "'\n";
            return false;
        }
    }
    std::shared_ptr<Material> flat;
    if (o.flat) {
        flat = std::make_shared<Material>();
        flat->name = "Flat";
        flat->effect = assets.builtinEffect("Flat");
    }
    for (Node& n : scene.nodes) {
        if (n.light && !o.only.empty() &&
            std::find(o.only.begin(), o.only.end(), n.name) == o.only.end())
            n.light.reset();
        if (n.light && o.noShadows) n.light->castShadows = false;
        if (flat)
            for (MeshRenderer& r : n.renderers) r.material = flat;
    }
    return true;
}

// What a frame benchmark measured.
struct FrameTimes {
    std::vector<double> ms;    // the timed frames, sorted
    FrameStats stats;          // of the last timed frame
    int64_t lightSamples = 0;  // pixels the Light passes shade
};

// Renders the scene offscreen `frames` times after two warm-up frames (which build the
// programs), each frame finished on the GPU before the clock stops.
FrameTimes timeFrames(const FrameBench& o, const Scene& scene, Renderer& renderer) {
    RenderTarget target(o.width, o.height);
    View view = sceneCameraView(scene, scene.firstCamera(), float(o.width) / float(o.height));
    FrameTimes times;
    for (int i = 0; i < o.frames + 2; ++i) {
        auto start = std::chrono::steady_clock::now();
        times.stats = renderer.render(scene, view, target);
        finishGpu();
        double t =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
        if (i >= 2) times.ms.push_back(t);
    }
    // One more, untimed frame counts the pixels the Light passes shade (its queries wait).
    renderer.countLightSamples = true;
    times.lightSamples = renderer.render(scene, view, target).lightSamples;
    std::sort(times.ms.begin(), times.ms.end());
    return times;
}

void printFrameTimes(const FrameBench& o, const Scene& scene, const FrameTimes& t,
                     const std::string& gpu) {
    double p50 = t.ms[t.ms.size() / 2];
    double screens = double(t.lightSamples) / (double(o.width) * double(o.height));
    const FrameStats& stats = t.stats;
    int lights = 0;
    for (const Node& n : scene.nodes) lights += n.light.has_value();
    if (o.json) {
        std::cout << nlohmann::json{{"scene", o.scene},
                                    {"width", o.width},
                                    {"height", o.height},
                                    {"lights", lights},
                                    {"flat", o.flat},
                                    {"shadows", !o.noShadows},
                                    {"fps", 1000.0 / p50},
                                    {"frame_ms_p50", p50},
                                    {"frame_ms_min", t.ms.front()},
                                    {"frame_ms_max", t.ms.back()},
                                    {"draw_calls", stats.drawCalls},
                                    {"base_passes", stats.basePasses},
                                    {"light_passes", stats.lightPasses},
                                    {"shadow_maps", stats.shadowMaps},
                                    {"shadow_maps_reused", stats.shadowMapsReused},
                                    {"shadow_caster_draws", stats.shadowCasterDraws},
                                    {"light_volumes", stats.lightVolumes},
                                    {"light_pixels", t.lightSamples},
                                    {"light_screens", screens},
                                    {"renderer", gpu}}
                         .dump()
                  << '\n';
    } else {
        std::printf(
            "%s at %dx%d, %d lights%s: %.1f fps (frame p50 %.1f ms, min %.1f, max %.1f; "
            "%d draws: %d base, %d light, %d into %d shadow maps; %d light volumes; "
            "light passes shade %.2f screens) on %s\n",
            o.scene.c_str(), o.width, o.height, lights,
            o.flat ? (o.noShadows ? ", flat, no shadows" : ", flat")
                   : (o.noShadows ? ", no shadows" : ""),
            1000.0 / p50, p50, t.ms.front(), t.ms.back(), stats.drawCalls, stats.basePasses,
            stats.lightPasses, stats.shadowCasterDraws, stats.shadowMaps, stats.lightVolumes,
            screens, gpu.c_str());
    }
}

int benchFrame(const FrameBench& o) {
    auto opened = openScene({"loom bench frame", o.scene});
    if (!opened || !adaptScene(o, *opened->scene, opened->assets)) return 1;
    Renderer renderer(opened->assets);
    renderer.cacheShadowMaps = !o.noShadowCache;
    renderer.stencilLights = !o.noLightVolumes;
    FrameTimes times = timeFrames(o, *opened->scene, renderer);
    printFrameTimes(o, *opened->scene, times, opened->gpu->renderer());
    return 0;
}

// A `loom bench` subcommand and what runs it when it was parsed.
using Bench = std::pair<CLI::App*, Run>;

Bench addVariantsBench(CLI::App& cmd) {
    auto v = std::make_shared<VariantBench>();
    v->file = contentPath("shaders/table91.shader");
    auto* variants =
        cmd.add_subcommand("variants",
                           "Time to validate every variant of an effect to SPIR-V (default: the "
                           "thesis's table 9.1 Ward shader, 768 variants).");
    variants->add_option("file", v->file, ".shader file")->check(CLI::ExistingFile);
    variants->add_flag("--json", v->json, "one JSON object on standard output");
    variants->add_flag("--no-dedup", v->noDedup,
                       "compile both stages of every variant, as the thesis did");
    variants->add_option("--repeat", v->repeat, "timed runs (median reported)")
        ->check(CLI::Range(1, 100));
    variants->add_option("--threads", v->threads, "worker threads (default: all cores)");
    return {variants, [v] { return benchVariants(*v); }};
}

Bench addFrameBench(CLI::App& cmd) {
    auto f = std::make_shared<FrameBench>();
    f->scene = contentPath("scenes/entrance.gltf");
    auto* frame = cmd.add_subcommand(
        "frame",
        "Frame time of a scene rendered offscreen (default: content/scenes/entrance.gltf, "
        "three lights with shadows, 1280x720).");
    frame->add_option("scene", f->scene, ".gltf or .glb file")->check(CLI::ExistingFile);
    frame->add_option("--width", f->width)->check(CLI::Range(16, 8192));
    frame->add_option("--height", f->height)->check(CLI::Range(16, 8192));
    frame->add_option("--frames", f->frames, "timed frames (median reported)")
        ->check(CLI::Range(1, 10000));
    frame->add_flag("--json", f->json, "one JSON object on standard output");
    frame->add_flag("--no-shadow-cache", f->noShadowCache,
                    "render every shadow map every frame (the scene and camera are still, so by "
                    "default the maps are kept)");
    frame->add_flag("--no-light-volumes", f->noLightVolumes,
                    "shade each light's whole screen rectangle, not only the pixels inside a "
                    "point or spot light's volume");
    frame->add_flag("--flat", f->flat,
                    "draw every object (transparent ones too, as opaque) with the built-in Flat "
                    "material: one color, lit with attenuation, shadow and facing; no textures. "
                    "What the passes and shadow lookups cost apart from the scene's materials");
    frame->add_flag("--no-shadows", f->noShadows, "no light casts shadows");
    frame->add_option("--light", f->only,
                      "keep only the light of this node (repeat for several); the others are "
                      "removed");
    return {frame, [f] { return benchFrame(*f); }};
}

Bench addEditBench(CLI::App& cmd) {
    auto ed = std::make_shared<EditBench>();
    ed->scene = contentPath("scenes/entrance.gltf");
    auto* editCmd = cmd.add_subcommand(
        "edit",
        "In the running editor (a window: use Xvfb without a display), the time from a "
        "graph edit (alternately a connection change and a published constant) to the "
        "first frame drawn with the edited shader.");
    editCmd->add_option("scene", ed->scene, ".gltf or .glb file (default: the entrance scene)")
        ->check(CLI::ExistingFile);
    editCmd->add_option("--node", ed->node, "the node whose graph material is edited");
    editCmd->add_option("--samples", ed->samples, "edits of each kind")->check(CLI::Range(1, 1000));
    editCmd->add_option("--width", ed->width)->check(CLI::Range(320, 8192));
    editCmd->add_option("--height", ed->height)->check(CLI::Range(240, 8192));
    editCmd->add_flag("--json", ed->json, "one JSON object on standard output");
    return {editCmd, [ed] { return benchEdit(*ed); }};
}

Bench addBrowserBench(CLI::App& cmd) {
    auto b = std::make_shared<BrowserBench>();
    auto* browser = cmd.add_subcommand(
        "browser",
        "In the running editor (a window: use Xvfb without a display), the asset browser on a "
        "folder of generated graph materials: the panel's first paint, the time until every "
        "thumbnail is drawn, cold (no thumbnail cache, an empty Mesa shader cache) and warm, "
        "and the frame time while thumbnails are made against after.");
    browser->add_option("--materials", b->materials, "generated graph materials (default 200)")
        ->check(CLI::Range(1, 5000));
    browser->add_option("--width", b->width)->check(CLI::Range(320, 8192));
    browser->add_option("--height", b->height)->check(CLI::Range(240, 8192));
    browser->add_flag("--json", b->json, "one JSON object on standard output");
    browser->add_flag("--paint-only", b->paintOnly,
                      "stop each run at the panel's first paint (no thumbnail times)");
    return {browser, [b] { return benchBrowser(*b); }};
}

Bench addOpenBench(CLI::App& cmd) {
    auto b = std::make_shared<OpenBench>();
    auto* open = cmd.add_subcommand(
        "open",
        "From process start to the editor's first frame (placeholders allowed) and to the first "
        "frame in which every object draws with its own programs, with the parts (process, window, "
        "scene, textures, graph compiles, GLSL validation, GL programs, uploads), cold (an "
        "empty Mesa shader cache) and warm; each run a new `loom edit` process (a window: use "
        "Xvfb without a display).");
    open->add_option("scene", b->scene, ".gltf or .glb file (default: the entrance scene)")
        ->check(CLI::ExistingFile);
    open->add_option("--generate-materials", b->generateMaterials,
                     "open a generated scene instead: this many spheres, each with a graph "
                     "material of its own")
        ->check(CLI::Range(1, 1000));
    open->add_option("--generate-instances", b->generateInstances,
                     "open a generated scene instead: this many spheres, each with its own "
                     "instance (its own color) of one graph material")
        ->check(CLI::Range(1, 1000))
        ->excludes("--generate-materials");
    open->add_option("--runs", b->runs, "runs of each kind (the median is reported)")
        ->check(CLI::Range(1, 50));
    open->add_option("--width", b->width)->check(CLI::Range(320, 8192));
    open->add_option("--height", b->height)->check(CLI::Range(240, 8192));
    auto* cold = open->add_flag("--cold", b->coldOnly, "cold runs only");
    open->add_flag("--warm", b->warmOnly, "warm runs only")->excludes(cold);
    open->add_flag("--json", b->json, "one JSON object on standard output");
    return {open, [b] { return benchOpen(*b); }};
}

Bench addTruthBench(CLI::App& cmd) {
    auto t = std::make_shared<TruthBench>();
    t->scene = contentPath("scenes/entrance.gltf");
    auto* truth = cmd.add_subcommand(
        "truth",
        "The truth view's update after a light moves (docs/shadows.md), offscreen at 1280x720: "
        "the frame is drawn, then the light's shadow debug render, Embree's rays and the "
        "comparison; for each shadow-casting light as the selected one, then all of them.");
    truth->add_option("scene", t->scene, ".gltf or .glb file (default: the entrance scene)")
        ->check(CLI::ExistingFile);
    truth->add_option("--light", t->light, "only this light (its node name)");
    truth->add_option("--samples", t->samples, "light moves timed (p50 and p95 reported)")
        ->check(CLI::Range(1, 1000));
    truth->add_option("--width", t->width)->check(CLI::Range(16, 8192));
    truth->add_option("--height", t->height)->check(CLI::Range(16, 8192));
    truth->add_flag("--json", t->json, "one JSON object on standard output");
    return {truth, [t] { return benchTruth(*t); }};
}

}  // namespace

Run addBench(CLI::App& app) {
    auto* cmd = app.add_subcommand("bench", "Benchmarks that print figures (docs/benchmarks.md).");
    cmd->require_subcommand(1);
    std::vector<Bench> benches{addVariantsBench(*cmd), addFrameBench(*cmd), addEditBench(*cmd),
                               addBrowserBench(*cmd),  addOpenBench(*cmd),  addTruthBench(*cmd)};
    return [benches] {
        for (const auto& [bench, run] : benches)
            if (bench->parsed()) return run();
        return 2;
    };
}

}  // namespace loom::tools
