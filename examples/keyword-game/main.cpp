// keyword-game: a scene in a window, a behaviour of the game's own, and keywords switched from
// game code (docs/game.md). S turns shadows off and on for every object (a global keyword),
// F for the floor's material only (a material keyword); Esc quits.
#include <engine/behaviour.h>
#include <engine/gpu.h>
#include <engine/input.h>
#include <engine/renderer.h>
#include <plugin/graph_materials.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>

// The game's own behaviour: its node bobs up and down.
struct Hover : loom::Behaviour {
    float height = 0.25f, time = 0.0f, baseY = 0.0f;
    void start(loom::Scene& scene, loom::NodeId self) override {
        baseY = scene.node(self).local.translation.y;
    }
    void update(loom::Scene& scene, loom::NodeId self, float dt) override {
        time += dt;
        scene.node(self).local.translation.y = baseY + height * std::sin(time * 2.0f);
    }
};

struct Options {
    std::string scene, screenshot;
    int frames = 0, toggleShadowsAt = -1;  // frames 0: until Esc or the window closes
};

static bool parse(int argc, char** argv, Options& o) {
    for (int i = 1; i < argc; ++i) {
        std::string arg = argv[i];
        bool value = i + 1 < argc;
        if (arg == "--frames" && value)
            o.frames = std::atoi(argv[++i]);
        else if (arg == "--screenshot" && value)
            o.screenshot = argv[++i];
        else if (arg == "--toggle-shadows-at" && value)
            o.toggleShadowsAt = std::atoi(argv[++i]);
        else if (arg[0] != '-' && o.scene.empty())
            o.scene = arg;
        else
            return false;
    }
    return !o.scene.empty();
}

int main(int argc, char** argv) {
    Options o;
    if (!parse(argc, argv, o)) {
        std::cout << "usage: keyword-game SCENE [--frames N] [--screenshot FILE.png]"
                     " [--toggle-shadows-at FRAME]\n  S: shadows on/off, F: the floor's"
                     " shadows on/off, Esc: quit. With --screenshot it draws offscreen.\n";
        return argc == 2 && std::string(argv[1]) == "--help" ? 0 : 2;
    }
    loom::plugin::registerGraphMaterials();  // the scene's graph .mat files load
    loom::registerBehaviour("Hover",
                            [](const nlohmann::json&) { return std::make_unique<Hover>(); });

    std::string error;
    auto gpu = o.screenshot.empty()
                   ? loom::GpuContext::createWindow(1280, 720, "keyword-game", error)
                   : loom::GpuContext::createOffscreen(error);
    if (!gpu) return std::cerr << "keyword-game: " << error << '\n', 1;
    loom::AssetCache assets;
    std::vector<loom::Diagnostic> problems;
    auto scene = loom::loadGltfScene(o.scene, assets, problems);
    std::vector<loom::Diagnostic> fromAssets = assets.problems();  // its materials' and effects'
    problems.insert(problems.end(), fromAssets.begin(), fromAssets.end());
    if (!scene) {
        for (const loom::Diagnostic& d : problems) std::cerr << d.format() << '\n';
        return 1;
    }
    loom::BehaviourRunner behaviours(*scene, problems);  // those the scene's nodes name
    for (const loom::Diagnostic& d : problems) std::cerr << d.format() << '\n';
    if (loom::NodeId sphere = scene->find("Sphere"); sphere != loom::kNoNode)
        behaviours.attach(sphere, std::make_unique<Hover>());
    loom::NodeId floor = scene->find("Floor");

    loom::Renderer renderer(assets);
    loom::Input input(*gpu);
    bool windowed = o.screenshot.empty();  // no size: the window's framebuffer
    auto target = windowed ? std::make_unique<loom::RenderTarget>()
                           : std::make_unique<loom::RenderTarget>(640, 360);
    bool shadows = true, floorShadows = true;
    size_t reported = 0;
    auto last = std::chrono::steady_clock::now();
    for (int frame = 0; gpu->pollEvents() && (o.frames == 0 || frame < o.frames); ++frame) {
        input.update();
        if (input.pressed(loom::Key::Escape)) break;
        if (input.pressed(loom::Key::S) || frame == o.toggleShadowsAt) {
            shadows = !shadows;  // off: no draw may pick SHADOW, so NOSHADOW is drawn
            if (shadows)
                loom::clearGlobalKeyword("SHADOW");
            else
                loom::setGlobalKeyword("SHADOW", false);
        }
        if (input.pressed(loom::Key::F) && floor != loom::kNoNode) {
            floorShadows = !floorShadows;
            for (loom::MeshRenderer& r : scene->node(floor).renderers) {
                if (!r.material) continue;  // off: this material draws NOSHADOW, whatever else
                if (floorShadows)
                    r.material->clearKeyword("SHADOW");
                else
                    r.material->setKeyword("SHADOW", false);
            }
        }
        auto now = std::chrono::steady_clock::now();  // scripted runs: the same steps each time
        behaviours.update(o.frames ? 1.0f / 60.0f
                                   : std::chrono::duration<float>(now - last).count());
        last = now;
        int w = target->width(), h = target->height();
        if (windowed) {
            gpu->framebufferSize(w, h);
            target->resize(w, h);
        }
        if (w <= 0 || h <= 0) continue;  // minimised
        renderer.time = behaviours.time();
        renderer.render(*scene, loom::sceneCameraView(*scene, scene->firstCamera(), float(w) / h),
                        *target);
        for (; reported < renderer.problems().size(); ++reported)  // a shader that failed
            std::cerr << renderer.problems()[reported].format() << '\n';
        gpu->swapBuffers();
    }
    if (!windowed && !loom::writePng(o.screenshot, target->readPixels()))
        return std::cerr << "keyword-game: cannot write " << o.screenshot << '\n', 1;
    return 0;
}
