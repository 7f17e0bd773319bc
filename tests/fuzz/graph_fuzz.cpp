// libFuzzer target for the shader graph's own loaders (no engine): any bytes, as a graph
// material (sg::parseMaterial) and as a node library data file. Loading must never crash
// (ASan, UBSan), what it keeps must satisfy the model's invariants, and saving it then loading
// that must give the same document and bytes. Run: tools/fuzz.sh graph SECONDS
// (docs/fuzzing.md).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "shadergraph/compile_graph.h"
#include "shadergraph/library.h"
#include "shadergraph/material_file.h"
#include "shadergraph/operations.h"

using namespace loom::sg;

namespace {

const NodeLibrary& library() {
    static const NodeLibrary lib = NodeLibrary::builtIn();
    return lib;
}

[[noreturn]] void fail(const char* what) {
    std::fprintf(stderr, "graph_fuzz: %s\n", what);
    std::abort();
}

void material(std::string_view text) {
    LoadOptions options;
    options.file = "/fuzz/project/materials/fuzz.mat";
    options.projectRoot = "/fuzz/project";
    options.limits.maxNodes = 512;  // keeps each input fast; the limits are tested elsewhere
    Diagnostics problems;
    MaterialAsset asset = parseMaterial(text, library(), options, problems);
    if (!invariantViolations(asset.document).empty()) fail("the loaded graph breaks an invariant");
    std::string saved = saveMaterial(asset);
    Diagnostics again;
    MaterialAsset reloaded = parseMaterial(saved, library(), options, again);
    if (!(reloaded.document == asset.document)) fail("save then load changed the document");
    if (saveMaterial(reloaded) != saved) fail("save is not stable");
    CompileGraph compiled = buildCompileGraph(asset.document.graph, library());
    for (size_t i = 0; i < compiled.nodes.size(); ++i) {
        for (const auto& in : compiled.nodes[i].inputs) {
            if (in.source >= static_cast<int>(i)) fail("the compile graph is not sorted");
        }
    }
    (void)materialProperties(asset.document.graph);
}

void nodeFile(std::string_view text) {
    NodeLibrary copy = library();
    size_t before = copy.definitions().size();
    copy.addFromJson(text, "fuzz.json");
    if (copy.definitions().size() == before) return;
    const NodeDefinition& added = copy.definitions().back();
    Document doc;
    EditResult result = apply(doc, copy, makeAddNode(copy, added.type));
    if (result.applied && !invariantViolations(doc).empty()) {
        fail("an added data-file node breaks an invariant");
    }
    (void)added.glslFor(added.defaultSettings());
    (void)nodeReferenceMarkdown(copy);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::string_view text(reinterpret_cast<const char*>(data), size);
    material(text);
    if (text.find("\"graph\"") == std::string_view::npos) nodeFile(text);
    return 0;
}
