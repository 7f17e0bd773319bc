#include <engine/editor.h>

#include "commands.h"

namespace loom::tools {

Run addEdit(CLI::App& app) {
    auto o = std::make_shared<EditorOptions>();
    o->scene = contentPath("scenes/entrance.gltf");
    auto* cmd = app.add_subcommand(
        "edit",
        "Open the editor on a scene: scene view (right-drag orbits, middle-drag pans, "
        "wheel zooms, click selects; W / E / R move, rotate, scale with the gizmo, F "
        "frames the selection), hierarchy, inspector, the asset browser (drag a material "
        "onto an object or a hierarchy row; double-click one to open its graph), problems, "
        "Play / Stop, Create, the truth view of the shadows and Fix bias; "
        "Ctrl+D duplicates, Delete deletes, Ctrl+Z / Ctrl+Shift+Z undo and redo scene "
        "edits, Ctrl+S saves (docs/editor.md). It opens at once: shaders are built behind a "
        "grey placeholder (--no-fast-start waits for them). Drag hierarchy rows to reparent; "
        "double-click a scene in the asset browser to open it. A "
        "scene with errors opens all the same, its problems in the Problems panel, so "
        "that they can be fixed there; exit status 1 only when it cannot be read.");
    cmd->add_option("scene", o->scene, ".gltf or .glb file (default: the demo scene)")
        ->check(CLI::ExistingFile);
    cmd->add_option("--width", o->width, "window width (default 1600, or the screen's if smaller)")
        ->check(CLI::Range(320, 8192));
    cmd->add_option("--height", o->height,
                    "window height (default 900, or the screen's if smaller)")
        ->check(CLI::Range(240, 8192));
    cmd->add_option("--frames", o->frames, "stop after N frames (for scripts)");
    cmd->add_option("--screenshot", o->screenshot,
                    "write the last frame to this PNG (with --frames, the frames go on until no "
                    "shader is still being built, so that it shows no placeholder)");
    cmd->add_flag("--play", o->startPlaying, "start in play mode");
    cmd->add_flag("--truth-view", o->truthView,
                  "start with the truth view on (docs/shadows.md): Embree's verdict on the "
                  "shadows over the scene view, false shadow magenta, false light green");
    cmd->add_option("--select", o->select,
                    "select the node with this name at start (its graph material opens in the "
                    "Shader Graph panel)");
    cmd->add_option("--browse", o->browse,
                    "the asset browser's folder at start, relative to the project root "
                    "(e.g. materials)");
    cmd->add_option("--open", o->open,
                    "open this file at start as a double-click in the asset browser does (a "
                    "graph material: its graph)")
        ->check(CLI::ExistingFile);
    cmd->add_option("--startup-report", o->startupReport,
                    "write when the start-up's moments and parts came to this file (JSON, "
                    "milliseconds since the process started) at the first frame in which every "
                    "program is built, and close: what `loom bench open` reads");
    auto wholeStart = std::make_shared<bool>(false);
    cmd->add_flag("--no-fast-start", *wholeStart,
                  "build every program before the first frame (by default the window shows the "
                  "scene at once, with a placeholder grey where a material's programs are still "
                  "being built)");
    return [o, cmd, wholeStart] {
        o->startFast = !*wholeStart;
        // The default size fits the screen; a size asked for is kept (scripts, screenshots).
        o->fitScreen = cmd->count("--width") == 0 && cmd->count("--height") == 0;
        return runEditor(*o);
    };
}

}  // namespace loom::tools
