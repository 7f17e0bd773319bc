#pragma once
// The scratch project of the fuzz targets whose loaders read files by path: a copy of content/
// (so an input's references to scene buffers, ../materials, ../shaders, ../textures and the
// data-file nodes resolve as they would in the project) plus the files the corpus seeds refer
// to, in a folder of this process's own: $LOOM_FUZZ_SCRATCH/<target>-<pid>, by default under
// the build folder (build-fuzz/fuzz-scratch). Inputs are written there, never in the source
// tree; the folder is removed at a normal exit (tools/fuzz.sh removes what a crash leaves).
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace loom::fuzz {

namespace detail {
inline std::filesystem::path gScratch;

inline void copyFiles(const std::filesystem::path& from, const std::filesystem::path& to,
                      const char* extension) {
    namespace fs = std::filesystem;
    for (const auto& entry : fs::directory_iterator(from))
        if (entry.is_regular_file() && entry.path().extension() == extension)
            fs::copy_file(entry.path(), to / entry.path().filename(),
                          fs::copy_options::overwrite_existing);
}
}  // namespace detail

// The scratch project, made on the first call.
inline const std::filesystem::path& scratchProject(const char* target) {
    namespace fs = std::filesystem;
    if (!detail::gScratch.empty()) return detail::gScratch;
    const char* base = std::getenv("LOOM_FUZZ_SCRATCH");
    fs::path root = base && *base ? fs::path(base) : fs::path(LOOM_FUZZ_SCRATCH);
    fs::path dir = root / (std::string(target) + "-" + std::to_string(getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    fs::path source = LOOM_SOURCE_DIR;
    fs::copy(source / "content", dir, fs::copy_options::recursive);
    fs::path corpus = source / "tests" / "corpus";
    detail::copyFiles(corpus / "materials", dir / "materials", ".shader");
    detail::copyFiles(corpus / "materials", dir / "materials", ".png");
    detail::copyFiles(corpus / "effects", dir / "shaders", ".glsl");
    detail::copyFiles(corpus / "effects" / "valid", dir / "shaders", ".glsl");
    detail::gScratch = dir;
    std::atexit([] {
        std::error_code ec;
        fs::remove_all(detail::gScratch, ec);
    });
    return detail::gScratch;
}

inline void writeFile(const std::filesystem::path& file, const uint8_t* data, size_t size) {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
}

}  // namespace loom::fuzz
