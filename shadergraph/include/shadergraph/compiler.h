#pragma once
// The shader graph compiler (thesis §5.4, §6.3; docs/architecture.md): a graph becomes an
// effect file the engine loads like a hand-written one, plus a source map from the generated
// lines to the nodes that wrote them. It works on the compile graph (groups expanded,
// conversions inserted, unused nodes pruned) and never changes the user's graph.
//
// Phases, in order (each in its own file of src/):
//   1. optimise the compile graph: transforms that cancel go, constants fold, identical
//      nodes are shared (each value is computed once) (optimise.cpp);
//   2. per pass (Base: ambient + emission; Light: once per light) the values it needs: the
//      nodes' snippets for that pass and the built-in values they read (compile_passes.cpp);
//   3. stage placement: a value goes to the vertex stage only when interpolating it is exact
//      (linear in per-vertex values) or the user forces it; texture reads and everything
//      else run per fragment (Placement::Thesis: the thesis's "vertex unless it reads a
//      fragment value", for comparison) (compile_placement.cpp);
//   4. the vertex-to-fragment values packed into as few vec4 slots as fit (thesis fig. 5.5)
//      (compile_interpolators.cpp);
//   5. emission: Properties from published slots and textures, render state from the Output
//      node, keyword lines only where a value needs them, then the GLSL
//      (compile_effect_writer.cpp, whose Compiler runs the phases in this order).
//
//     sg::CompiledEffect effect = sg::compileGraph(doc.graph, library, {.name = "Silver"});
//     if (effect.ok()) write(effect.text);
//     NodeId culprit = effect.sourceMap.nodeAt(glslErrorLine);
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "shadergraph/compile_graph.h"
#include "shadergraph/diagnostics.h"
#include "shadergraph/library.h"
#include "shadergraph/model.h"

namespace loom::sg {

enum class Placement {
    Exact,   // vertex only where interpolation is exact (Loom's default)
    Thesis,  // vertex unless the value reads a fragment-only value (thesis §5.2.1)
};

struct CompilerOptions {
    std::string name = "Graph";  // the effect is "Graph/<name>"
    Placement placement = Placement::Exact;
    // Compile this node's subgraph instead, its output as the color (a node preview): on the
    // mesh as the graph's vertex stage moves it (the Output node's Vertex Position), unlit
    // unless `previewLit` (a lighting node's output is lit either way). A group previews what
    // feeds its output.
    NodeId preview = kNoNode;
    std::string previewOutput;  // "": the first color output, else the first; a group: its first
    bool previewLit = false;    // the color lit as a matte surface: every light, its shadows
    int maxInterpolators = 15;  // vec4 slots between the stages (GL 4.5 guarantees 15 + position)
};

// Generated line (1-based, of `CompiledEffect::text`) -> the node whose code it is.
struct SourceMap {
    std::vector<NodeId> lines;  // index line - 1; kNoNode for the frame around the nodes
    NodeId nodeAt(int line) const;
};

// Where each value of a pass was placed, for tests and the editor's code view.
struct PlacedValue {
    NodeId node = kNoNode;        // kNoNode for built-in values
    std::string name;             // the GLSL variable
    Stage stage = Stage::Either;  // Either: depends on uniforms only (emitted where it is read)
    bool interpolated = false;    // computed per vertex and read per fragment
};

struct CompiledPass {
    std::string name;                       // "BASE", "LIGHT", "SHADOWCASTER"
    std::string lightMode;                  // "Base", "Light", "ShadowCaster"
    std::vector<std::string> keywordLines;  // "POINT SPOT DIRECTIONAL", ...
    int interpolatorSlots = 0;
    std::vector<PlacedValue> values;
};

struct CompiledEffect {
    std::string text;  // the effect file
    SourceMap sourceMap;
    std::vector<CompiledPass> passes;
    std::vector<MaterialProperty> properties;  // published slots, as material properties
    // Property values the effect file cannot hold (texture paths, relative to the material),
    // in the `.mat` "properties" format: {"_NormalMap": {"path": "...", "linear": true}}.
    nlohmann::json textures = nlohmann::json::object();
    Diagnostics diagnostics;
    bool ok() const { return !hasErrors(diagnostics); }
};

CompiledEffect compileGraph(const Graph& graph, const NodeLibrary& library,
                            const CompilerOptions& options = {});

}  // namespace loom::sg
