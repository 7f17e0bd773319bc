// libFuzzer target for `.mat` materials, effect materials ("shader") and graph materials
// ("graph", through the plugin's importer, registered here as the editor does): any bytes,
// parsed as the scratch project's materials/fuzz.mat (fuzz_scratch.h), so "../shaders/...",
// "../textures/..." and the data-file nodes resolve as in content/materials. A fresh
// AssetCache per input. Loading must not crash, hang or throw.
// Run: tools/fuzz.sh material SECONDS (docs/fuzzing.md).
#include <cstdint>
#include <string_view>

#include <engine/assets.h>
#include <plugin/graph_materials.h>

#include "fuzz_scratch.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    loom::plugin::registerGraphMaterials();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const std::string file =
        (loom::fuzz::scratchProject("material") / "materials" / "fuzz.mat").string();
    std::string_view text(reinterpret_cast<const char*>(data), size);
    loom::AssetCache assets;
    loom::Material material;
    std::vector<loom::Diagnostic> problems;
    loom::parseMaterial(text, file, assets, material, problems);
    for (const loom::Diagnostic& d : problems) (void)d.format();
    for (const loom::Diagnostic& d : assets.problems()) (void)d.format();
    return 0;
}
