#include <engine/behaviour.h>
#include <engine/input.h>
#include <engine/renderer.h>

#include <chrono>
#include <iostream>

#include "commands.h"
#include "open_scene.h"

namespace loom::tools {

namespace {

struct PlayOptions {
    std::string scene;
    int width = 1280, height = 720;
    int frames = 0;  // 0: until the window closes
    std::string screenshot;
};

// Prints the renderer's problems that are new since the last call (a reload can bring some).
void printNewProblems(const Renderer& renderer, size_t& reported) {
    for (; reported < renderer.problems().size(); ++reported)
        std::cerr << renderer.problems()[reported].format() << '\n';
}

int play(const PlayOptions& o) {
    // A scene with errors runs all the same: a broken shader draws with the error shader
    // until its fixed file reloads, which is what a user running a scene is here to do.
    auto opened = openScene({"loom play", o.scene, SceneErrors::Draw, o.width, o.height});
    if (!opened) return 1;
    Scene& scene = *opened->scene;
    GpuContext& gpu = *opened->gpu;
    std::vector<Diagnostic> problems;
    BehaviourRunner behaviours(scene, problems);
    printProblems(problems);
    opened->assets.onReload = [](const std::string& path, bool ok) {
        std::cerr << (ok ? "reloaded " : "reload failed (still drawing the last good version): ")
                  << path << '\n';
    };
    Renderer renderer(opened->assets);
    RenderTarget window;
    size_t reported = 0;
    auto last = std::chrono::steady_clock::now();
    Input input(gpu);
    for (int frame = 0; gpu.pollEvents(); ++frame) {
        input.update();
        if (input.held(Key::Escape)) break;
        auto now = std::chrono::steady_clock::now();
        behaviours.update(std::chrono::duration<float>(now - last).count());
        last = now;
        int w = 0, h = 0;
        gpu.framebufferSize(w, h);
        if (w <= 0 || h <= 0) continue;
        window.resize(w, h);
        renderer.time = behaviours.time();
        renderer.render(scene, sceneCameraView(scene, scene.firstCamera(), float(w) / h), window);
        printNewProblems(renderer, reported);
        bool lastFrame = o.frames > 0 && frame + 1 >= o.frames;
        if (lastFrame && !o.screenshot.empty()) writePng(o.screenshot, window.readPixels());
        gpu.swapBuffers();
        if (lastFrame) break;
    }
    return 0;
}

}  // namespace

Run addPlay(CLI::App& app) {
    auto o = std::make_shared<PlayOptions>();
    auto* cmd = app.add_subcommand(
        "play",
        "Run a scene in a window: behaviours update, edited effect/material/texture "
        "files reload within a second. Esc quits. A scene with errors runs all the "
        "same, as in an editor's play mode: the problems are printed, what can be read "
        "is drawn (a broken shader with the magenta error shader, until its fixed file "
        "reloads) and the exit status stays 0.");
    cmd->add_option("scene", o->scene, ".gltf or .glb file")->required()->check(CLI::ExistingFile);
    cmd->add_option("--width", o->width, "window width")->check(CLI::Range(64, 8192));
    cmd->add_option("--height", o->height, "window height")->check(CLI::Range(64, 8192));
    cmd->add_option("--frames", o->frames, "stop after N frames (for scripts)");
    cmd->add_option("--screenshot", o->screenshot, "write the last frame to this PNG");
    return [o] { return play(*o); };
}

}  // namespace loom::tools
