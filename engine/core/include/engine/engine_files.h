#pragma once
// Where the engine's own files are: its shaders (`shaders/*.shader`, what `builtin:` names),
// its GLSL includes (`glsl/Loom.glsl`) and the image module (docs/game.md, docs/textures.md).
//
// Looked for, in order: beside the program as an installed tree lays it out
// (`<program>/../share/loom`, `<program>/../lib/loom`: an installed `loom`, or a game shipped
// in that shape, docs/game.md); under the prefix the installed package registered (a game built
// with `find_package(Loom)` registers it before main: share/loom and lib/loom; such a program
// looks nowhere else); in the source tree this build came from (the build tree's programs).
#include <filesystem>
#include <vector>

namespace loom {

// The folder that holds `shaders/` and `glsl/`.
const std::filesystem::path& engineDataDir();

// Folders to look for the image module in, best first.
std::vector<std::filesystem::path> engineModuleDirs();

// Called by the installed package's registration (share/loom/cmake/loom_prefix.cpp) before
// main: `prefix` is where `cmake --install` put Loom. Takes effect only before the first
// engineDataDir() call.
void registerInstallPrefix(const std::filesystem::path& prefix);

}  // namespace loom
