#pragma once
// The two graphs (docs/contributing.md, habit 11): the one the user edits, and the compile
// graph built from it — groups expanded, conversions materialised as ordinary nodes, nodes
// that do not reach the root pruned, topologically sorted. Every algorithm that follows wires
// (type and space resolution, cycle detection, the compiler) sees through groups as if the
// graph were flat; the user's graph is never changed by building a compile graph.
//
//     sg::CompileGraph compiled = sg::buildCompileGraph(doc.graph, library);
//     for (const sg::CompileNode& node : compiled.nodes) emit(node);  // sources first
//     auto properties = sg::materialProperties(doc.graph);
#include <string>
#include <vector>

#include "shadergraph/diagnostics.h"
#include "shadergraph/library.h"
#include "shadergraph/model.h"

namespace loom::sg {

// [SECTION] Rules over the whole graph
// Recomputes every slot's resolved type and space: generic slots take the type of what they
// are connected to, flood-filled through connected generic slots in both directions (thesis
// algorithm 2, fig. 5.4); with no concrete connection left they are generic again.
void resolveGraph(Graph& graph);

// Every rule the graph breaks, all at once: type mismatches, swizzle masks, spaces that meet
// without a Transform, cycles (thesis algorithm 1), dangling connections. Expects a
// resolved graph.
Diagnostics validateGraph(const Graph& graph);

// [SECTION] The compile graph
enum class NodeOrigin {
    User,       // a node of the user's graph (inside any depth of groups)
    Transform,  // a space conversion for an input's built-in default
    Normalize,  // a unit vector wanted where the source does not promise one
};

struct CompileInput {
    std::string name;
    SlotType type = SlotType::Float;  // resolved; generic with nothing connected -> float
    Space space = Space::Generic;
    bool normalized = false;
    int source = -1;         // index into CompileGraph::nodes, -1 when unconnected
    std::string sourceSlot;  // the output of that node
    bool broadcast = false;  // a float source spread over this input's type
    Value value;             // unconnected: the value (from the slot, or its group slot)
    std::string binding;     // unconnected: the built-in read instead of `value`
    bool published = false;  // unconnected top-level published inputs: a material property
    std::string property;    // that property's name ("_MainColor")
};

struct CompileOutput {
    std::string name;
    SlotType type = SlotType::Float;
    Space space = Space::Generic;
    bool normalized = false;
};

struct CompileNode {
    NodeId id = kNoNode;  // the user's node (for materialised nodes: the node they serve)
    NodeOrigin origin = NodeOrigin::User;
    std::string type;
    const NodeDefinition* definition = nullptr;
    Settings settings;
    std::vector<CompileInput> inputs;
    std::vector<CompileOutput> outputs;
    std::vector<NodeId> groups;   // the groups it sits in, outermost first
    std::string glsl;             // the snippet with settings substituted
    Stage stage = Stage::Either;  // the definition's (a Custom GLSL node's Stage setting)
};

struct CompileGraph {
    std::vector<CompileNode> nodes;  // topological: every source before its readers
    int root = -1;                   // the Output node (or the previewed node)
    // A preview: the root's output it shows ("": the compiler picks one), and the Output
    // node (-1: none) with only what its Vertex Position reads, so the preview's mesh moves
    // as the graph moves it.
    std::string rootOutput;
    int output = -1;
    Diagnostics diagnostics;
    const CompileNode* find(NodeId id) const;  // the user node `id`, if it survived pruning
};

struct CompileOptions {
    // kNoNode: the Output node; else preview this node's subgraph. A group previews what
    // feeds one of its outputs (`rootOutput`, or its first): the root is that inner node.
    NodeId root = kNoNode;
    std::string rootOutput;  // a preview's output ("": the compiler picks; a group: its first)
};

CompileGraph buildCompileGraph(const Graph& graph, const NodeLibrary& library,
                               const CompileOptions& options = {});

// [SECTION] Material properties: published top-level slots (thesis §5.3, §5.4)
enum class PropertyKind { Float, Range, Color, Vector, Texture, Cube };
std::string_view propertyKindName(PropertyKind kind);  // "Float", "Range", "Color", ...

struct MaterialProperty {
    std::string name;         // "_MainColor": unique, derived from the display name
    std::string displayName;  // "Main Color"
    PropertyKind kind = PropertyKind::Float;
    Value value;  // the default: a number, numbers, or a texture path
    std::optional<Range> range;
    SlotRef slot;
};

// Which property kind a slot type becomes, or false if none does.
bool propertyKindFor(SlotType type, bool hasRange, PropertyKind& kind);
// In node id order, then slot order.
std::vector<MaterialProperty> materialProperties(const Graph& graph);

}  // namespace loom::sg
