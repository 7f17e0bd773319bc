// The compile graph (docs/contributing.md, habit 11): built from a resolved copy of the user's
// graph, so the user's graph is never touched. Groups disappear (the flat view), conversions
// become ordinary nodes, nodes that do not reach the root are pruned, and the rest is sorted
// so every source comes before its readers.
#include "shadergraph/compile_graph.h"

#include <algorithm>
#include <cctype>
#include <functional>
#include <map>
#include <set>

#include "model/flat_view.h"
#include "nodes/snippets.h"

namespace loom::sg {
namespace {

SlotType concrete(SlotType type) {
    return type == SlotType::Generic ? SlotType::Float : type;
}

// A value made to fit a type: numbers padded or cut to the type's components.
Value fitValue(const Value& value, SlotType type) {
    auto* numbers = std::get_if<std::vector<double>>(&value);
    int count = componentCount(type);
    if (!numbers || count == 0 || static_cast<int>(numbers->size()) == count) return value;
    if (count == 1) return numbers->empty() ? 0.0 : numbers->front();
    std::vector<double> fitted = *numbers;
    fitted.resize(static_cast<size_t>(count), 0.0);
    return fitted;
}

std::string propertyName(const std::string& displayName) {
    std::string name = "_";
    bool upper = true;
    for (char c : displayName) {
        if (!std::isalnum(static_cast<unsigned char>(c))) {
            upper = true;
            continue;
        }
        name += upper ? static_cast<char>(std::toupper(static_cast<unsigned char>(c))) : c;
        upper = false;
    }
    if (name.size() == 1 || std::isdigit(static_cast<unsigned char>(name[1]))) name.insert(1, "P");
    return name;
}

// "worldViewDirection" in tangent space: "tangentViewDirection", if there is one.
const BuiltinValue* builtinInSpace(const BuiltinValue& builtin, Space space) {
    std::string base = builtin.name;
    std::string_view from = spaceName(builtin.space);
    if (base.rfind(from, 0) == 0) base = base.substr(from.size());
    if (base.empty()) return nullptr;
    base[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(base[0])));
    const BuiltinValue* same = findBuiltin(std::string(spaceName(space)) + base);
    return same && same->space == space && same->type == builtin.type ? same : nullptr;
}

// [SECTION] Building
struct CompileBuilder {
    const Graph& graph;
    const NodeLibrary& library;
    FlatView flat;
    CompileGraph out;
    std::vector<int> compiled;  // flat node index -> compile node index, -1 when pruned
    std::map<const Slot*, std::string> properties;  // published top-level slot -> property

    CompileBuilder(Graph& copy, const NodeLibrary& lib) : graph(copy), library(lib) {
        flat = buildFlatView(copy);
        for (const auto& property : materialProperties(copy)) {
            const Node* owner = findNode(copy, property.slot.node);
            properties[owner->findSlot(property.slot.slot)] = property.name;
        }
    }

    void problem(Code code, NodeId node, std::string message) {
        out.diagnostics.push_back({code, Severity::Error, node, {}, std::move(message)});
    }

    // The Output node (the lowest id when there are several); -1 when there is none.
    int findOutput(bool report) {
        std::vector<size_t> outputs;
        for (size_t i = 0; i < flat.nodes.size(); ++i) {
            if (flat.nodes[i].node->type == "Output") outputs.push_back(i);
        }
        if (outputs.empty()) {
            if (report) problem(Code::NoOutput, kNoNode, "the graph has no Output node");
            return -1;
        }
        std::sort(outputs.begin(), outputs.end(), [&](size_t a, size_t b) {
            return flat.nodes[a].node->id < flat.nodes[b].node->id;
        });
        for (size_t i = 1; report && i < outputs.size(); ++i) {
            out.diagnostics.push_back({Code::SeveralOutputs,
                                       Severity::Warning,
                                       flat.nodes[outputs[i]].node->id,
                                       {},
                                       "only the first Output node (the lowest id) is used"});
        }
        return static_cast<int>(outputs.front());
    }

    // The node a preview of `requested` draws, and its output into `out.rootOutput`. A group
    // is no node of the compile graph: its preview is the inner node that feeds its output.
    int findPreviewRoot(NodeId requested, const std::string& output) {
        const Node* node = findNode(graph, requested);
        if (!node) {
            problem(Code::NodeNotFound, requested,
                    "no node " + std::to_string(requested) + " to preview");
            return -1;
        }
        if (!output.empty() &&
            !(node->findSlot(output) && node->findSlot(output)->direction == Direction::Output)) {
            problem(Code::SlotNotFound, requested,
                    node->title() + " has no output '" + output + "' to preview");
            return -1;
        }
        if (!node->isGroup()) {
            auto it = flat.nodeIndex.find(requested);
            if (it == flat.nodeIndex.end()) return -1;  // reported by the flat view
            out.rootOutput = output;
            return static_cast<int>(it->second);
        }
        if (node->outputs.empty()) {
            problem(Code::NoOutput, requested, node->title() + " has no output to preview");
            return -1;
        }
        const Slot& slot = output.empty() ? node->outputs.front() : *node->findSlot(output);
        Connection through;
        through.source = {requested, slot.name};
        FlatEnd end = flat.follow(through, scopeOf(graph, requested));
        if (!end.node) {
            problem(Code::NoOutput, requested,
                    node->title() + "'s output '" + slot.name +
                        "' has nothing inside the group feeding it: nothing to preview");
            return -1;
        }
        out.rootOutput = end.slot->name;
        return static_cast<int>(flat.nodeIndex.at(end.node->id));
    }

    // Depth-first from the roots through inputs: post-order is a topological order. Wires
    // that close a cycle (already reported) are not followed, nor those `follow` refuses.
    std::vector<size_t> order(const std::vector<size_t>& roots,
                              const std::function<bool(const FlatWire&)>& follow) {
        std::vector<std::vector<size_t>> sources(flat.nodes.size());
        for (const auto& wire : flat.wires) {
            if (wire.source && follow(wire)) sources[wire.readerNode].push_back(wire.sourceNode);
        }
        std::vector<char> state(flat.nodes.size(), 0);
        std::vector<size_t> sorted;
        for (size_t root : roots) {
            if (state[root] != 0) continue;
            std::vector<std::pair<size_t, size_t>> stack{{root, 0}};
            state[root] = 1;
            while (!stack.empty()) {
                auto& [node, next] = stack.back();
                if (next == sources[node].size()) {
                    state[node] = 2;
                    sorted.push_back(node);
                    stack.pop_back();
                    continue;
                }
                size_t source = sources[node][next++];
                if (state[source] == 0) {
                    state[source] = 1;
                    stack.push_back({source, 0});
                }
            }
        }
        return sorted;
    }

    void build(const CompileOptions& options) {
        bool preview = options.root != kNoNode;
        int root = preview ? findPreviewRoot(options.root, options.rootOutput) : findOutput(true);
        if (root < 0) return;
        // A preview keeps the Output node for what its Vertex Position reads, and nothing else
        // of it: the preview's mesh is where the graph moves it.
        int output = preview ? findOutput(false) : -1;
        if (output == root) output = -1;
        std::vector<size_t> roots{static_cast<size_t>(root)};
        if (output >= 0) roots.push_back(static_cast<size_t>(output));
        auto follow = [&](const FlatWire& wire) {
            return static_cast<int>(wire.readerNode) != output ||
                   wire.reader->name == "Vertex Position";
        };
        compiled.assign(flat.nodes.size(), -1);
        std::vector<std::vector<size_t>> wiresOf(flat.nodes.size());
        for (size_t w = 0; w < flat.wires.size(); ++w) {
            wiresOf[flat.wires[w].readerNode].push_back(w);
        }
        for (size_t index : order(roots, follow)) {
            CompileNode node = userNode(flat.nodes[index]);
            for (size_t w : wiresOf[index]) node.inputs.push_back(input(flat.wires[w]));
            materialise(node);
            compiled[index] = static_cast<int>(out.nodes.size());
            out.nodes.push_back(std::move(node));
        }
        out.root = compiled[static_cast<size_t>(root)];
        if (output >= 0) out.output = compiled[static_cast<size_t>(output)];
    }

    CompileNode userNode(const FlatNode& flatNode) {
        const Node& user = *flatNode.node;
        CompileNode node;
        node.id = user.id;
        node.type = user.type;
        node.definition = library.find(user.type);
        node.settings = user.settings;
        node.groups = flatNode.groups;
        if (node.definition) {
            node.glsl = node.definition->glslFor(user.settings);
            node.stage = node.definition->stage;
            const Value* stage = user.setting("Stage");
            auto* name = stage ? std::get_if<std::string>(stage) : nullptr;
            if (auto forced = name ? stageFromName(*name) : std::nullopt) node.stage = *forced;
            // The user's placement of this node (Node::stage) wins over everything else.
            if (user.stage != Stage::Either) node.stage = user.stage;
            checkPlaceholders(user, node.glsl);
        } else {
            out.diagnostics.push_back({Code::NodeUnknownType,
                                       Severity::Error,
                                       user.id,
                                       {},
                                       "no node type '" + user.type + "' in the library"});
        }
        for (const auto& slot : user.outputs) {
            node.outputs.push_back({slot.name, concrete(slot.type), slot.space, slot.normalized});
        }
        return node;
    }

    // Custom GLSL code may name ports that do not exist (the definitions of the library were
    // checked when they were added).
    void checkPlaceholders(const Node& user, const std::string& glsl) {
        for (const auto& p : placeholders(glsl)) {
            if (user.findSlot(p.name)) continue;
            out.diagnostics.push_back({Code::LibraryBadPlaceholder,
                                       Severity::Error,
                                       user.id,
                                       {},
                                       "{" + p.name + "} names no port of " + user.title()});
        }
    }

    CompileInput input(const FlatWire& wire) {
        const Slot& slot = *wire.reader;
        CompileInput in;
        in.name = slot.name;
        in.type = concrete(slot.type);
        // A generic input with nothing connected is a float, unless the node reads more
        // components of it (a Swizzle with mask "xyz" needs a vec3).
        static const SlotType kBySize[] = {SlotType::Float, SlotType::Float, SlotType::Vec2,
                                           SlotType::Vec3, SlotType::Vec4};
        if (slot.type == SlotType::Generic && slot.minComponents > 1 && slot.minComponents <= 4) {
            in.type = kBySize[slot.minComponents];
        }
        in.space = slot.space;
        in.normalized = slot.normalized;
        if (wire.source && compiled[wire.sourceNode] >= 0) {
            in.source = compiled[wire.sourceNode];
            in.sourceSlot = wire.source->name;
            in.broadcast = compatibility(concrete(wire.source->type), in.type).broadcast;
            return in;
        }
        const Slot& valueSlot = wire.valueSlot ? *wire.valueSlot : slot;
        in.value = fitValue(valueSlot.value, in.type);
        if (std::holds_alternative<std::monostate>(in.value)) in.binding = slot.binding;
        if (auto it = properties.find(&valueSlot); it != properties.end()) {
            in.published = true;
            in.property = it->second;
        }
        return in;
    }

    // [SECTION] Conversions materialised as nodes
    // The space of each of a node's space groups: its resolved space, or for a group with
    // nothing connected, the space of its first bound input.
    std::map<int, Space> groupSpaces(const Node& user) {
        std::map<int, Space> spaces;
        for (const auto& slot : user.inputs) {
            if (slot.space != Space::Generic && slot.spaceGroup >= 0) {
                spaces.try_emplace(slot.spaceGroup, slot.space);
            }
        }
        for (const auto& slot : user.inputs) {
            const BuiltinValue* b =
                slot.binding.empty() ? nullptr : findBuiltin(slot.binding.substr(1));
            if (b && b->space != Space::Generic && slot.spaceGroup >= 0) {
                spaces.try_emplace(slot.spaceGroup, b->space);
            }
        }
        return spaces;
    }

    void materialise(CompileNode& node) {
        const Node* user = findNode(graph, node.id);
        std::map<int, Space> spaces = groupSpaces(*user);
        for (size_t i = 0; i < node.inputs.size(); ++i) {
            CompileInput& in = node.inputs[i];
            const Slot& slot = user->inputs[i];
            if (!in.binding.empty()) convertBinding(node, in, slot, spaces);
            if (in.normalized && in.source >= 0) normalize(node, in);
        }
    }

    void convertBinding(CompileNode& reader, CompileInput& in, const Slot& slot,
                        const std::map<int, Space>& spaces) {
        const BuiltinValue* builtin = findBuiltin(in.binding.substr(1));
        if (!builtin || builtin->space == Space::Generic) return;
        Space want = in.space;
        if (want == Space::Generic && slot.spaceGroup >= 0 && spaces.count(slot.spaceGroup)) {
            want = spaces.at(slot.spaceGroup);
        }
        if (want == Space::Generic || want == builtin->space) {
            in.space = builtin->space;
            return;
        }
        // The same value given in the wanted space ("worldViewDirection" wanted in tangent
        // space is "tangentViewDirection"): the compiler rotates it per vertex, where a
        // Transform would rotate per fragment (thesis §5.4, §8.1).
        if (const BuiltinValue* same = builtinInSpace(*builtin, want)) {
            in.binding = "$" + same->name;
            in.space = want;
            return;
        }
        SpaceConversion conversion = spaceConversion(builtin->space, want, VectorKind::Direction);
        CompileNode transform;
        transform.id = reader.id;
        transform.origin = NodeOrigin::Transform;
        transform.type = "Transform";
        transform.definition = library.find("Transform");
        transform.groups = reader.groups;
        transform.settings = {{"From", std::string(spaceName(builtin->space))},
                              {"To", std::string(spaceName(want))},
                              {"Kind", std::string("direction")},
                              {"Inserted", true}};
        transform.glsl = "{Out} = " + conversion.glsl + ";";
        CompileInput source{"In", SlotType::Vec3, builtin->space, false, -1, {}, false,
                            {},   in.binding};
        transform.inputs = {source};
        transform.outputs = {
            {"Out", SlotType::Vec3, want, builtin->normalized && conversion.keepsLength}};
        in.binding.clear();
        in.space = want;
        in.source = static_cast<int>(out.nodes.size());
        in.sourceSlot = "Out";
        out.nodes.push_back(std::move(transform));
        if (in.normalized) normalize(reader, in);
    }

    void normalize(CompileNode& reader, CompileInput& in) {
        const CompileNode& source = out.nodes[static_cast<size_t>(in.source)];
        for (const auto& output : source.outputs) {
            if (output.name == in.sourceSlot && output.normalized) return;
        }
        CompileNode normalize;
        normalize.id = reader.id;
        normalize.origin = NodeOrigin::Normalize;
        normalize.type = "Normalize";
        normalize.definition = library.find("Normalize");
        normalize.groups = reader.groups;
        normalize.glsl = "{Out} = normalize({In});";
        normalize.inputs = {
            {"In", in.type, in.space, false, in.source, in.sourceSlot, in.broadcast, {}, {}}};
        normalize.outputs = {{"Out", in.type, in.space, true}};
        in.source = static_cast<int>(out.nodes.size());
        in.sourceSlot = "Out";
        in.broadcast = false;
        out.nodes.push_back(std::move(normalize));
    }
};

}  // namespace

const CompileNode* CompileGraph::find(NodeId id) const {
    for (const auto& node : nodes) {
        if (node.id == id && node.origin == NodeOrigin::User) return &node;
    }
    return nullptr;
}

CompileGraph buildCompileGraph(const Graph& graph, const NodeLibrary& library,
                               const CompileOptions& options) {
    Graph copy = graph;
    resolveGraph(copy);
    CompileBuilder builder(copy, library);
    for (const auto& d : validateGraph(copy)) builder.out.diagnostics.push_back(d);
    builder.build(options);
    return std::move(builder.out);
}

// [SECTION] Material properties
std::string_view propertyKindName(PropertyKind kind) {
    switch (kind) {
        case PropertyKind::Float: return "Float";
        case PropertyKind::Range: return "Range";
        case PropertyKind::Color: return "Color";
        case PropertyKind::Vector: return "Vector";
        case PropertyKind::Texture: return "2D";
        case PropertyKind::Cube: return "Cube";
    }
    return "Float";
}

bool propertyKindFor(SlotType type, bool hasRange, PropertyKind& kind) {
    switch (type) {
        case SlotType::Float:
            kind = hasRange ? PropertyKind::Range : PropertyKind::Float;
            return true;
        case SlotType::Vec2:
        case SlotType::Vec3:
        case SlotType::Vec4: kind = PropertyKind::Vector; return true;
        case SlotType::Color: kind = PropertyKind::Color; return true;
        case SlotType::Texture2D: kind = PropertyKind::Texture; return true;
        case SlotType::Cube: kind = PropertyKind::Cube; return true;
        default: return false;
    }
}

std::vector<MaterialProperty> materialProperties(const Graph& graph) {
    std::vector<MaterialProperty> properties;
    std::set<std::string> names;
    for (const auto& node : graph.nodes) {
        for (const auto& slot : node.inputs) {
            PropertyKind kind;
            if (!slot.published || slot.connection) continue;
            if (!propertyKindFor(slot.type, slot.range.has_value(), kind)) continue;
            MaterialProperty property;
            property.displayName = slot.displayName.empty() ? slot.name : slot.displayName;
            std::string base = propertyName(property.displayName), name = base;
            for (int n = 2; !names.insert(name).second; ++n) name = base + std::to_string(n);
            property.name = name;
            property.kind = kind;
            property.value = fitValue(slot.value, slot.type);
            if (auto* d = std::get_if<double>(&property.value);
                d && componentCount(slot.type) > 1) {
                property.value =
                    std::vector<double>(static_cast<size_t>(componentCount(slot.type)), *d);
            }
            property.range = slot.range;
            property.slot = {node.id, slot.name};
            properties.push_back(std::move(property));
        }
    }
    return properties;
}

}  // namespace loom::sg
