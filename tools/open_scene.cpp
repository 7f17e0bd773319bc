#include "open_scene.h"

#include <iostream>

#include "commands.h"

namespace loom::tools {

static std::unique_ptr<GpuContext> openGpu(const SceneOpening& o) {
    std::string error;
    auto gpu = o.windowWidth > 0 ? GpuContext::createWindow(o.windowWidth, o.windowHeight,
                                                            "Loom - " + o.scene, error)
                                 : GpuContext::createOffscreen(error);
    if (!gpu) std::cerr << o.command << ": " << error << '\n';
    return gpu;
}

std::unique_ptr<OpenedScene> openScene(const SceneOpening& o) {
    auto opened = std::make_unique<OpenedScene>();
    opened->gpu = openGpu(o);
    if (!opened->gpu) return nullptr;
    std::vector<Diagnostic> problems;
    opened->scene = loadGltfScene(o.scene, opened->assets, problems);
    opened->loadErrors = printProblems(problems);
    if (!opened->scene) return nullptr;
    if (opened->loadErrors && o.onErrors == SceneErrors::Exit) return nullptr;
    return opened;
}

}  // namespace loom::tools
