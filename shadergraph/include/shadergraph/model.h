#pragma once
// The shader graph model (docs/shadergraph.md, thesis §5.2–5.3, §6.2): plain data, no GL, no
// editor.
//
// A Graph holds Nodes; a Node holds input and output Slots; a connection is stored on the
// input slot that reads it (one source per input, any number of readers per output). A group
// node holds its own child nodes: its input slots are read by the children (a child's
// connection names the group's id), its output slots hold a connection to the child output
// they forward (thesis fig. 6.5). Ids are unique across the whole graph, groups included.
//
// Types and spaces: every slot has a declared type and space (from its node definition) and
// a resolved one, recomputed after every edit by the flood fill (resolveGraph() in
// compile_graph.h). Generic means "whatever it is connected to".
//
// Editor-only data (where a node sits, its window mode, whether an inserted transform is
// shown) lives in Layout, beside the graph; the compiler never sees it.
//
//     sg::Document doc;
//     auto result = sg::apply(doc, library, sg::op::AddNode{sg::kNoNode,
//                                                  sg::makeNode(library, "Multiply")});
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "shadergraph/diagnostics.h"

namespace loom::sg {

// [SECTION] Types and spaces
enum class SlotType { Generic, Float, Vec2, Vec3, Vec4, Mat3, Mat4, Color, Int, Texture2D, Cube };
enum class Space { Generic, Object, World, Tangent, View };
enum class Direction { Input, Output };

// A set of slot types, for generic slots that take only some (Normalize takes vectors, not
// matrices).
using TypeSet = std::uint32_t;
constexpr TypeSet typeBit(SlotType t) {
    return TypeSet(1) << static_cast<int>(t);
}
inline constexpr TypeSet kVectorTypes = typeBit(SlotType::Float) | typeBit(SlotType::Vec2) |
                                        typeBit(SlotType::Vec3) | typeBit(SlotType::Vec4) |
                                        typeBit(SlotType::Color);
inline constexpr TypeSet kMatrixTypes = typeBit(SlotType::Mat3) | typeBit(SlotType::Mat4);

// Names as files and snippets spell them: "float", "vec3", "color", "texture2D", "world".
std::string_view typeName(SlotType type);
std::optional<SlotType> typeFromName(std::string_view name);
std::string_view glslTypeName(SlotType type);  // color -> "vec3", texture2D -> "sampler2D"
std::string_view spaceName(Space space);
std::optional<Space> spaceFromName(std::string_view name);

// Where a node's work runs. Either lets the compiler decide; a node definition, a port or a
// user's override (Node::stage) can force one. Names: "either", "vertex", "fragment".
enum class Stage { Either, Vertex, Fragment };
std::string_view stageName(Stage stage);
std::optional<Stage> stageFromName(std::string_view name);

// [SECTION] The rules, each an explicit table (src/model/rules.cpp)
// Type compatibility for a connection between two concrete types: equal types connect; a
// float connects into any vector or color (broadcast); anything else is refused, with the
// reason the editor shows.
struct Compatibility {
    bool allowed = false;
    bool broadcast = false;   // a float spread over every component of the target
    std::string_view reason;  // why it is refused, and what to use instead
};
Compatibility compatibility(SlotType from, SlotType to);

// Components of a value type (float 1 ... vec4 4, color 3, mat3 9); 0 for samplers.
int componentCount(SlotType type);
// Only vec3 (and generic) slots carry a space: colors, scalars and UVs have none.
bool isSpatial(SlotType type);

// What happens to spaces across a connection (thesis §5.3.2).
enum class SpaceRule { Same, TakeSource, TakeTarget, InsertTransform };
SpaceRule spaceRule(Space source, Space target);

// [SECTION] Values
// A slot's default or published value, or a node setting: nothing, a boolean, one number,
// several numbers (vectors, colors, matrices), or text (texture paths, swizzle masks, code).
using Value = std::variant<std::monostate, bool, double, std::vector<double>, std::string>;
inline constexpr double kMaxMagnitude = 1e9;

// Whether `value` can be the value of a slot of `type` ("" when it can, else why not).
std::string valueProblem(SlotType type, const Value& value);
std::string formatValue(const Value& value);  // "0.5", "[1, 0, 0]", "\"white\"", "true"

struct Range {
    double min = 0.0;
    double max = 1.0;
    bool operator==(const Range&) const = default;
};

// [SECTION] Slots, nodes and the graph
struct SlotRef {
    NodeId node = kNoNode;
    std::string slot;
    bool operator==(const SlotRef&) const = default;
    auto operator<=>(const SlotRef&) const = default;
};

// Stored on the reading input. `forced` connects two different spaces without a Transform:
// what is left when the user deletes a shown Transform (thesis §5.3.2).
struct Connection {
    SlotRef source;
    bool forced = false;
    bool operator==(const Connection&) const = default;
};

struct Slot {
    std::string name;  // unique within the node (inputs and outputs together)
    Direction direction = Direction::Input;
    // Declared by the node definition (or, for group slots, generic).
    SlotType declaredType = SlotType::Generic;
    Space declaredSpace = Space::Generic;
    TypeSet accepts = kVectorTypes;  // generic slots: the types they may take
    int typeGroup = 0;   // generic slots of one node with the same group take one type; -1 alone
    int spaceGroup = 0;  // likewise for spaces
    bool normalized = false;  // inputs: wants a unit vector; outputs: gives one
    std::string binding;      // inputs: the built-in read when unconnected ("$worldNormal")
    int minComponents = 0;    // inputs: e.g. a Swizzle with mask "xz" needs 3
    // Resolved by the flood fill after every edit.
    SlotType type = SlotType::Generic;
    Space space = Space::Generic;
    // Instance state.
    Value value;                           // inputs: used when unconnected
    std::optional<Connection> connection;  // inputs: the source; group outputs: the inside
    bool published = false;   // top level: a material property; in a group: a slot of the group
    std::string displayName;  // the property's or group slot's name, when published
    std::optional<Range> range;

    bool operator==(const Slot&) const = default;
};

inline constexpr std::string_view kGroupType = "Group";

struct Node {
    NodeId id = kNoNode;
    std::string type;  // a node library type ("Multiply") or kGroupType
    std::string name;  // the title a user gave it; empty shows the type
    std::vector<Slot> inputs;
    std::vector<Slot> outputs;
    std::map<std::string, Value> settings;  // e.g. {"Mask": "xyz"}
    std::vector<Node> children;             // group nodes only, sorted by id
    // The user's placement override: Either lets the compiler decide. Groups have none (each
    // of their nodes has its own).
    Stage stage = Stage::Either;

    bool isGroup() const { return type == kGroupType; }
    const Slot* findSlot(std::string_view slotName) const;
    Slot* findSlot(std::string_view slotName);
    const Value* setting(std::string_view settingName) const;
    std::string title() const { return name.empty() ? type : name; }
    bool operator==(const Node&) const = default;
};

// The top level of a graph. Siblings are kept sorted by id, so an order never depends on
// the history of edits (group then ungroup gives back the same vector).
struct Graph {
    std::vector<Node> nodes;
    NodeId nextId = 1;  // the id the next new node gets; never moves backwards except by undo
    bool operator==(const Graph&) const = default;
};

// [SECTION] Editor-only data, beside the model
enum class WindowMode { Minimized, Normal, Maximized };
std::string_view windowModeName(WindowMode mode);
std::optional<WindowMode> windowModeFromName(std::string_view name);

struct Vec2 {
    double x = 0.0;
    double y = 0.0;
    bool operator==(const Vec2&) const = default;
};

struct NodeLayout {
    Vec2 position;
    WindowMode mode = WindowMode::Normal;
    bool hidden = false;  // an inserted Transform the user chose not to see
    bool operator==(const NodeLayout&) const = default;
};

struct Layout {
    std::map<NodeId, NodeLayout> nodes;
    bool operator==(const Layout&) const = default;
};

// What the editor edits and saves: the graph and, beside it, its layout.
struct Document {
    Graph graph;
    Layout layout;
    bool operator==(const Document&) const = default;
};

// [SECTION] Finding things
// Where a node sits: its siblings and the group that holds them (null at the top level).
struct NodePlace {
    std::vector<Node>* siblings = nullptr;
    Node* parent = nullptr;
    Node* node = nullptr;
};
NodePlace findPlace(Graph& graph, NodeId id);
const Node* findNode(const Graph& graph, NodeId id);
Node* findNode(Graph& graph, NodeId id);
// The children of scope `scope` (kNoNode: the top level), or null if it is not a group.
std::vector<Node>* scopeNodes(Graph& graph, NodeId scope);
const std::vector<Node>* scopeNodes(const Graph& graph, NodeId scope);
// The scope a node is in (kNoNode at the top level); kNoNode also when it is not found.
NodeId scopeOf(const Graph& graph, NodeId id);
// Calls `visit(node)` for every node, groups before their children.
template <typename GraphT, typename Visit>
void forEachNode(GraphT& graph, Visit&& visit);
// Every id in a subtree, the node itself first.
std::vector<NodeId> subtreeIds(const Node& node);

// Inserts keeping siblings sorted by id.
void insertSorted(std::vector<Node>& siblings, Node node);

// [SECTION] Model invariants (for tests and assertions): ids unique and below nextId,
// siblings sorted, slot names unique, connections point at existing slots of the right
// direction in the right scope, layout entries exactly for the nodes, no stage on a group.
// Empty when all hold.
std::vector<std::string> invariantViolations(const Document& document);

// ---------------------------------------------------------------------------------------
template <typename NodeT, typename Visit>
void forEachNodeIn(NodeT& node, Visit&& visit) {
    visit(node);
    for (auto& child : node.children) forEachNodeIn(child, visit);
}

template <typename GraphT, typename Visit>
void forEachNode(GraphT& graph, Visit&& visit) {
    for (auto& node : graph.nodes) forEachNodeIn(node, visit);
}

}  // namespace loom::sg
