#include <engine/renderer.h>

#include <iostream>

#include "commands.h"
#include "open_scene.h"

namespace loom::tools {

namespace {

struct RenderOptions {
    std::string scene;
    std::string output;
    int width = 1280, height = 720;
    std::string camera;
    std::vector<std::string> keywords;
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
    Renderer renderer(opened->assets);
    RenderTarget target(o.width, o.height);
    View view = sceneCameraView(scene, camera, float(o.width) / float(o.height));
    FrameStats stats = renderer.render(scene, view, target);
    printProblems(renderer.problems());
    if (!writePng(o.output, target.readPixels())) {
        std::cerr << "loom render: cannot write " << o.output << '\n';
        return 1;
    }
    std::cout << "wrote " << o.output << " (" << o.width << "x" << o.height << ", "
              << stats.drawCalls << " draws: " << stats.basePasses << " base, " << stats.lightPasses
              << " light, " << stats.shadowCasterDraws << " into " << stats.shadowMaps
              << " shadow maps; " << opened->gpu->renderer() << ")\n";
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
    return [o] { return render(*o); };
}

}  // namespace loom::tools
