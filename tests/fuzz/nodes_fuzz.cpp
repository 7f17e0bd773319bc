// libFuzzer target for data-file nodes (content/nodes/*.json, and saved groups): any bytes,
// through NodeLibrary::addFromJson on a copy of the built-in library. Loading must not crash,
// hang or throw; a node it accepts must add to a graph without breaking an invariant, and its
// subgraph must compile (CompilerOptions::preview) without crashing.
// Run: tools/fuzz.sh nodes SECONDS (docs/fuzzing.md).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include <shadergraph/compiler.h>
#include <shadergraph/library.h>
#include <shadergraph/operations.h>

using namespace loom::sg;

namespace {

const NodeLibrary& builtIn() {
    static const NodeLibrary library = NodeLibrary::builtIn();
    return library;
}

[[noreturn]] void fail(const char* what) {
    std::fprintf(stderr, "nodes_fuzz: %s\n", what);
    std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::string_view text(reinterpret_cast<const char*>(data), size);
    NodeLibrary library = builtIn();
    size_t before = library.definitions().size();
    library.addFromJson(text, "fuzz.json");
    if (library.definitions().size() == before) return 0;
    const NodeDefinition& added = library.definitions().back();
    (void)added.glslFor(added.defaultSettings());
    (void)added.glslFor(added.defaultSettings(), true);
    (void)added.functionsFor(added.defaultSettings());
    Document doc;
    EditResult result = apply(doc, library, makeAddNode(library, added.type));
    (void)nodeReferenceMarkdown(library);
    if (!result.applied || result.created.empty()) return 0;
    if (!invariantViolations(doc).empty()) fail("an added data-file node breaks an invariant");
    CompilerOptions options;
    options.preview = result.created.front();
    (void)compileGraph(doc.graph, library, options);
    return 0;
}
