// Compiled into every program that links Loom::core from the installed package
// (lib/cmake/Loom/LoomConfig.cmake): tells the engine where its package is, before main, so
// that it finds its shaders, GLSL includes and image module there (engine/engine_files.h).
#include <engine/engine_files.h>

namespace {
const bool kRegistered = (loom::registerInstallPrefix(LOOM_INSTALL_PREFIX), true);
}  // namespace
