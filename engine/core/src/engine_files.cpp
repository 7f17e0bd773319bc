// Where the engine's own files are (engine/engine_files.h).
#include "engine/engine_files.h"

#include <system_error>

namespace loom {

namespace {

std::filesystem::path& registeredPrefix() {
    static std::filesystem::path prefix;
    return prefix;
}

std::filesystem::path programDir() {
    std::error_code ec;
    std::filesystem::path program = std::filesystem::read_symlink("/proc/self/exe", ec);
    return ec ? std::filesystem::path() : program.parent_path();
}

bool holdsEngineData(const std::filesystem::path& dir) {
    std::error_code ec;
    return !dir.empty() && std::filesystem::is_regular_file(dir / "shaders/Default.shader", ec);
}

std::filesystem::path findDataDir() {
    std::filesystem::path program = programDir();
    if (!program.empty() && holdsEngineData(program / "../share/loom"))
        return std::filesystem::weakly_canonical(program / "../share/loom");
    // A program built against the installed package reads the package's files and no others
    // (were they missing, a fallback to a source tree would hide it).
    if (!registeredPrefix().empty()) return registeredPrefix() / "share/loom";
    return LOOM_SOURCE_ENGINE_DIR;  // the build tree: engine/shaders and engine/glsl
}

}  // namespace

void registerInstallPrefix(const std::filesystem::path& prefix) {
    registeredPrefix() = prefix;
}

const std::filesystem::path& engineDataDir() {
    static const std::filesystem::path dir = findDataDir();  // once, thread-safe
    return dir;
}

std::vector<std::filesystem::path> engineModuleDirs() {
    std::vector<std::filesystem::path> dirs;
    std::filesystem::path program = programDir();
    if (!program.empty()) {
        dirs.push_back(program);  // the build tree puts every binary and the module in build/bin
        dirs.push_back(program / "../lib/loom");
    }
    if (!registeredPrefix().empty()) dirs.push_back(registeredPrefix() / "lib/loom");
    return dirs;
}

}  // namespace loom
