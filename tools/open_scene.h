#pragma once
// Opening a scene for a `loom` command: takes the scene file and how the command treats a
// broken scene; gives the GPU context (offscreen, or a window), the asset cache and the
// loaded scene, with the problems of loading it printed to standard error.
//
// One failure policy for every command: a scene that does not load, or loads with errors,
// ends the command with exit status 1 and the problems printed. A command that draws a
// broken scene on purpose (`loom render`, `loom play`: what is broken draws with the error
// shader, so that the user sees it) asks for SceneErrors::Draw and says so in its --help.
//
//     auto opened = openScene({"loom shadowcheck", o.scene});
//     if (!opened) return 1;
//     Renderer renderer(opened->assets);
#include <memory>
#include <string>

#include <engine/assets.h>
#include <engine/gpu.h>
#include <engine/scene.h>

namespace loom::tools {

enum class SceneErrors {
    Exit,  // the command cannot work on a broken scene: exit 1 with the problems
    Draw,  // the command draws it anyway; it still exits 1 if it says so in its help
};

struct SceneOpening {
    std::string command;  // "loom render": starts the message when no GPU context opens
    std::string scene;    // .gltf or .glb file
    SceneErrors onErrors = SceneErrors::Exit;
    // A window of this size titled after the scene (`loom play`); 0: offscreen.
    int windowWidth = 0, windowHeight = 0;
};

// What a command works on. The scene and every Renderer made for it point into `assets`,
// so it stays where openScene put it (the struct is held by pointer).
struct OpenedScene {
    std::unique_ptr<GpuContext> gpu;
    AssetCache assets;
    std::unique_ptr<Scene> scene;
    bool loadErrors = false;  // the scene loaded with errors (with SceneErrors::Draw only)
};

// The opened scene, or nullptr when the command is to exit 1 (why is printed).
std::unique_ptr<OpenedScene> openScene(const SceneOpening& opening);

}  // namespace loom::tools
