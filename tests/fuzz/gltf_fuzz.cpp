// libFuzzer target for glTF scenes, .gltf text and .glb binary: any bytes, written into the
// scratch project's scenes folder (fuzz_scratch.h) so buffers, images and `extras.material`
// files resolve as in content/scenes, then loadGltfScene with a fresh AssetCache and the graph
// importer registered. Images decode on the CPU (OpenImageIO): nothing here needs GL. Loading
// must not crash, hang or throw, and what it returns must be a sound hierarchy.
// Run: tools/fuzz.sh gltf SECONDS (docs/fuzzing.md).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include <engine/assets.h>
#include <engine/scene.h>
#include <plugin/graph_materials.h>

#include "fuzz_scratch.h"

namespace {

[[noreturn]] void fail(const char* what) {
    std::fprintf(stderr, "gltf_fuzz: %s\n", what);
    std::abort();
}

void checkHierarchy(const loom::Scene& scene) {
    for (loom::NodeId id = 0; id < scene.nodes.size(); ++id) {
        const loom::Node& node = scene.node(id);
        for (loom::NodeId child : node.children)
            if (child >= scene.nodes.size() || scene.node(child).parent != id)
                fail("a child does not name its parent");
        for (const loom::MeshRenderer& r : node.renderers) {
            if (!r.mesh || !r.material) fail("a renderer without a mesh or a material");
            if (r.mesh->indices.size() % 3 != 0) fail("a triangle list with a partial triangle");
            for (uint32_t index : r.mesh->indices)
                if (index >= r.mesh->vertices.size()) fail("an index past the vertices");
        }
        (void)scene.worldMatrix(id);
    }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    loom::plugin::registerGraphMaterials();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const auto& project = loom::fuzz::scratchProject("gltf");
    bool binary = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
    auto file = project / "scenes" / (binary ? "fuzz.glb" : "fuzz.gltf");
    loom::fuzz::writeFile(file, data, size);
    loom::AssetCache assets;
    std::vector<loom::Diagnostic> problems;
    std::unique_ptr<loom::Scene> scene = loom::loadGltfScene(file.string(), assets, problems);
    if (scene) checkHierarchy(*scene);
    for (const loom::Diagnostic& d : problems) (void)d.format();
    for (const loom::Diagnostic& d : assets.problems()) (void)d.format();
    return 0;
}
