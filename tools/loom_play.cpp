#include <engine/behaviour.h>
#include <engine/renderer.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <chrono>
#include <iostream>

#include "commands.h"

namespace loom::tools {

namespace {

struct PlayOptions {
    std::string scene;
    int width = 1280, height = 720;
    int frames = 0;  // 0: until the window closes
    std::string screenshot;
};

int play(const PlayOptions& o) {
    std::string error;
    auto gpu = GpuContext::createWindow(o.width, o.height, "Loom - " + o.scene, error);
    if (!gpu) {
        std::cerr << "loom play: " << error << '\n';
        return 1;
    }
    AssetCache assets;
    std::vector<Diagnostic> problems;
    std::unique_ptr<Scene> scene = loadGltfScene(o.scene, assets, problems);
    printProblems(problems);
    if (!scene) return 1;
    problems.clear();
    BehaviourRunner behaviours(*scene, problems);
    printProblems(problems);
    assets.onReload = [](const std::string& path, bool ok) {
        std::cerr << (ok ? "reloaded " : "reload failed (still drawing the last good version): ")
                  << path << '\n';
    };
    Renderer renderer(assets);
    RenderTarget window;
    size_t reported = 0;
    auto last = std::chrono::steady_clock::now();
    for (int frame = 0; !glfwWindowShouldClose(gpu->window()); ++frame) {
        glfwPollEvents();
        if (glfwGetKey(gpu->window(), GLFW_KEY_ESCAPE) == GLFW_PRESS) break;
        auto now = std::chrono::steady_clock::now();
        behaviours.update(std::chrono::duration<float>(now - last).count());
        last = now;
        int w = 0, h = 0;
        gpu->framebufferSize(w, h);
        if (w <= 0 || h <= 0) continue;
        window.resize(w, h);
        renderer.time = behaviours.time();
        renderer.render(*scene, sceneCameraView(*scene, scene->firstCamera(), float(w) / h),
                        window);
        for (; reported < renderer.problems().size(); ++reported)
            std::cerr << renderer.problems()[reported].format() << '\n';
        bool lastFrame = o.frames > 0 && frame + 1 >= o.frames;
        if (lastFrame && !o.screenshot.empty()) writePng(o.screenshot, window.readPixels());
        gpu->swapBuffers();
        if (lastFrame) break;
    }
    return 0;
}

}  // namespace

Run addPlay(CLI::App& app) {
    auto o = std::make_shared<PlayOptions>();
    auto* cmd = app.add_subcommand(
        "play", "Run a scene in a window: behaviours update, edited effect/material/texture "
                "files reload within a second. Esc quits.");
    cmd->add_option("scene", o->scene, ".gltf or .glb file")->required()->check(CLI::ExistingFile);
    cmd->add_option("--width", o->width, "window width")->check(CLI::Range(64, 8192));
    cmd->add_option("--height", o->height, "window height")->check(CLI::Range(64, 8192));
    cmd->add_option("--frames", o->frames, "stop after N frames (for scripts)");
    cmd->add_option("--screenshot", o->screenshot, "write the last frame to this PNG");
    return [o] { return play(*o); };
}

}  // namespace loom::tools
