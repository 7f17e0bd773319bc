#pragma once
// The node library: every node type declared once (docs/contributing.md, habit 13) — its
// ports, settings, the GLSL it emits, the stage it forces and whether its result interpolates
// linearly — and registered in one place. Built-in nodes are small C++ declarations
// (src/nodes/nodes_*.cpp); more nodes come from JSON data files (content/nodes/*.json), loaded
// at runtime, so a node with a GLSL snippet is added without recompiling Loom (thesis §6.2.1).
// A group saved with saveGroupDefinition() is a data file too, and instantiates as a copy of
// the group.
//
// GLSL snippets (what the compiler emits for a node):
//   {Port}       the variable of a port: for an input, its value (the connected variable,
//                already converted to the port's type, or its default); for an output, the
//                variable to assign. Texture and cube inputs expand to their sampler uniform.
//   {Port.type}  the GLSL type the port resolved to ("vec3"), for locals of generic nodes.
//   {Setting}    the text of a setting (a Swizzle's mask), substituted first.
//   $builtin     a value the compiler provides in whichever stage the node lands, e.g.
//                $worldNormal, $uv0, $lightAttenuation (builtinValues() lists them all).
// The compiler declares every output, then emits the snippet in a block of its own, so a
// snippet may declare locals freely. Helper functions go in `functions` and are emitted once
// per program. A node whose outputs are independent (Time, Light, Split) gives one
// `expression` per output instead, so only the outputs a graph uses are computed.
//
//     sg::NodeLibrary library = sg::NodeLibrary::builtIn();
//     sg::Diagnostics problems = library.loadDirectory("content/nodes");
//     sg::Node multiply = sg::makeNode(library, "Multiply");
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "shadergraph/diagnostics.h"
#include "shadergraph/model.h"

namespace loom::sg {

// How a Transform converts a vec3: positions translate, directions rotate, normals use the
// inverse transpose.
enum class VectorKind { Direction, Point, Normal };
std::string_view vectorKindName(VectorKind kind);
std::optional<VectorKind> vectorKindFromName(std::string_view name);

struct PortDefinition {
    std::string name;
    SlotType type = SlotType::Generic;
    Space space = Space::Generic;
    bool normalized = false;
    TypeSet accepts = kVectorTypes;  // generic ports only
    int typeGroup = 0;
    int spaceGroup = 0;
    Value defaultValue;           // inputs: the literal used when unconnected
    std::string binding;          // inputs: a built-in used when unconnected instead
    std::optional<Range> range;   // the slider a published input gets
    int minComponents = 0;        // inputs: components the node reads (a Swizzle's mask)
    Stage stage = Stage::Either;  // e.g. the Output's Vertex Position is vertex-only
    VectorKind vector = VectorKind::Direction;  // outputs: what an inserted Transform moves
    std::string expression;                     // outputs: the value, when the node has no `glsl`
    std::vector<std::string> keywords;          // keyword lines the port needs when used
    std::string description;
};

struct SettingDefinition {
    std::string name;
    std::vector<std::string> options;  // empty: free text (or bool when the default is one)
    Value defaultValue;
    std::string description;
};

using Settings = std::map<std::string, Value>;

// Nodes whose ports depend on their settings (Swizzle, Transform, Custom GLSL, the input
// nodes with a Space) fill the port lists from the settings, or say why they cannot.
using ConfigureFunction =
    std::function<std::string(const Settings& settings, std::vector<PortDefinition>& inputs,
                              std::vector<PortDefinition>& outputs)>;
// Nodes whose GLSL depends on their settings beyond {Setting} substitution (Transform).
using EmitFunction = std::function<std::string(const Settings& settings)>;

struct NodeDefinition {
    std::string type;      // unique; what files store ("Multiply", "Texture 2D")
    std::string category;  // "Input", "Math", "Channel", "Texture", "Transform", ...
    std::string description;
    std::vector<std::string> aliases;  // what users of other tools search for ("Mix")
    std::vector<PortDefinition> inputs;
    std::vector<PortDefinition> outputs;
    std::vector<SettingDefinition> settings;
    std::string glsl;             // the snippet, in the Light pass and wherever no light is drawn
    std::string baseGlsl;         // light nodes: the snippet for the Base pass (ambient terms)
    std::string functions;        // helper GLSL, once per program
    Stage stage = Stage::Either;  // Fragment: samples textures; Vertex: moves vertices
    // The result is affine in each input while the others stay constant, so a value
    // computed per vertex and interpolated is exact when at most one input varies.
    bool linear = false;
    // Linear in all its inputs together (sums, swizzles, constructors): exact however many
    // of them vary. Multiply is linear but not additive.
    bool additive = false;
    bool light = false;  // reads the light being drawn: Light pass only (baseGlsl elsewhere)
    ConfigureFunction configure;
    EmitFunction emit;
    std::optional<Node> groupTemplate;         // a saved group: instantiated as a copy
    std::map<NodeId, NodeLayout> groupLayout;  // where its nodes sit inside the group
    std::string source = "built-in";           // or the data file it came from

    // The ports for these settings (the declared ones unless `configure` changes them).
    std::string portsFor(const Settings& values, std::vector<PortDefinition>& in,
                         std::vector<PortDefinition>& out) const;
    Settings defaultSettings() const;
    // The snippet for these settings, settings substituted: `emit`, else `glsl` (`baseGlsl`
    // in the Base pass when there is one), else one assignment per output `expression`.
    std::string glslFor(const Settings& values, bool basePass = false) const;
    std::string functionsFor(const Settings& values) const;
};

// A value the compiler provides to snippets (and to unconnected inputs with a binding).
struct BuiltinValue {
    std::string name;  // without the '$'
    SlotType type;
    Space space = Space::Generic;
    bool normalized = false;
    std::string glsl;      // how to compute it in the vertex stage (may use other builtins)
    std::string baseGlsl;  // light values: what it is in the Base pass, where no light is drawn
    Stage stage = Stage::Either;  // Fragment: only exists there (Loom.glsl light functions)
    bool linear = true;           // exact when computed per vertex and interpolated
    bool light = false;           // reads the light being drawn
    // Whether the unit vectors it reads must be unit. False for a basis (mat3 of interpolated
    // vectors: what it rotates is normalised where that is wanted) and for code that
    // normalises its inputs itself (loom_shadow): an interpolated unit vector read only by
    // such values is not normalised again per fragment.
    bool unitInputs = true;
    // A keyword without which the value is `baseGlsl` and reads nothing ("SHADOW": no shadow
    // lookup, so what only the lookup reads is neither computed nor interpolated).
    std::string guard;
    std::vector<std::string> keywords;
    std::string description;
};
const std::vector<BuiltinValue>& builtinValues();
const BuiltinValue* findBuiltin(std::string_view name);

// The GLSL that converts `{In}` between two spaces (an explicit table, src/model/builtins.cpp),
// and whether it keeps unit vectors unit.
struct SpaceConversion {
    std::string glsl;
    bool keepsLength = false;
};
SpaceConversion spaceConversion(Space from, Space to, VectorKind kind);

class NodeLibrary {
public:
    // Every node declared in src/nodes/nodes_*.cpp.
    static NodeLibrary builtIn();

    const NodeDefinition* find(std::string_view type) const;
    const std::vector<NodeDefinition>& definitions() const { return mDefinitions; }
    // Adds a definition after checking it (names, types, placeholders); refuses duplicates.
    Diagnostics add(NodeDefinition definition);
    // A data-file node or a saved group (JSON); `text` is the file's content.
    Diagnostics addFromJson(std::string_view text, const std::string& source);
    Diagnostics loadFile(const std::filesystem::path& file);
    // Every *.json file in `folder`, in name order.
    Diagnostics loadDirectory(const std::filesystem::path& folder);
    // Definitions whose type, alias or category contains `text` (case-insensitive).
    std::vector<const NodeDefinition*> search(std::string_view text) const;

private:
    std::vector<NodeDefinition> mDefinitions;
    std::map<std::string, size_t, std::less<>> mIndex;
};

// Problems with a definition: duplicate names, unknown placeholders or builtins, defaults
// that do not fit their type. Empty when it is sound.
Diagnostics checkDefinition(const NodeDefinition& definition);

// A node of `type` with its declared slots, default values and default settings, id
// kNoNode (AddNode gives it one). Unknown types give a node with no slots and a diagnostic.
Node makeNode(const NodeLibrary& library, std::string_view type, Diagnostics* problems = nullptr);
// A slot as a port declares it, with the port's default value.
Slot makeSlot(const PortDefinition& port, Direction direction);
// A slot of a group node: generic, forwarding whatever it is wired to.
Slot makeGroupSlot(std::string name, Direction direction);
// Rebuilds `node`'s slots for `settings`: slots that keep their name keep their state (a value
// that no longer fits the type goes back to the default). Returns why it cannot, or "".
std::string configureNode(const NodeDefinition& definition, Node& node, const Settings& settings);

// The node reference page (docs/nodes.md), generated from the declarations.
std::string nodeReferenceMarkdown(const NodeLibrary& library);

}  // namespace loom::sg
