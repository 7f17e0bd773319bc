// Edits as operations with inverses (DESIGN.md §6). apply() works on a copy, validates the
// result as a whole and only then replaces the document, so a refused edit changes nothing.
#include "shadergraph/operations.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>
#include <type_traits>

#include "flat_view.h"
#include "operations_internal.h"
#include "shadergraph/compile_graph.h"
#include "snippets.h"

namespace loom::sg {
namespace detail {

// [SECTION] Helpers shared by the operations
EditResult refuse(Code code, NodeId node, std::string slot, std::string message) {
    EditResult result;
    result.diagnostics.push_back(
        {code, Severity::Error, node, std::move(slot), std::move(message)});
    return result;
}

EditResult done(Operation inverse, std::vector<NodeId> created) {
    EditResult result;
    result.applied = true;
    result.inverse = std::move(inverse);
    result.created = std::move(created);
    return result;
}

bool locateTarget(Graph& graph, const SlotRef& ref, Target& target, EditResult& refusal) {
    NodePlace place = findPlace(graph, ref.node);
    if (!place.node) {
        refusal = refuse(Code::NodeNotFound, ref.node, {},
                         "there is no node " + std::to_string(ref.node));
        return false;
    }
    Slot* slot = place.node->findSlot(ref.slot);
    if (!slot) {
        refusal = refuse(Code::SlotNotFound, ref.node, ref.slot,
                         place.node->title() + " has no slot '" + ref.slot + "'");
        return false;
    }
    if (slot->direction == Direction::Input) {
        target = {place.node, slot, place.parent ? place.parent->id : kNoNode};
        return true;
    }
    if (place.node->isGroup()) {  // the group's output, wired from inside
        target = {place.node, slot, place.node->id};
        return true;
    }
    refusal = refuse(Code::ConnectionDirection, ref.node, ref.slot,
                     "'" + ref.slot + "' is an output: a wire goes from an output into an input");
    return false;
}

Slot* locateSource(Graph& graph, const SlotRef& ref, NodeId scope) {
    if (scope != kNoNode && ref.node == scope) {
        Slot* slot = findNode(graph, scope)->findSlot(ref.slot);
        return slot && slot->direction == Direction::Input ? slot : nullptr;
    }
    for (auto& node : *scopeNodes(graph, scope)) {
        if (node.id != ref.node) continue;
        Slot* slot = node.findSlot(ref.slot);
        return slot && slot->direction == Direction::Output ? slot : nullptr;
    }
    return nullptr;
}

std::vector<Slot*> readersOf(Graph& graph, NodeId scope, NodeId node) {
    std::vector<Slot*> readers;
    auto reads = [node](const Slot& slot) {
        return slot.connection && slot.connection->source.node == node;
    };
    for (auto& sibling : *scopeNodes(graph, scope)) {
        for (auto& slot : sibling.inputs) {
            if (reads(slot)) readers.push_back(&slot);
        }
    }
    if (scope != kNoNode) {
        for (auto& slot : findNode(graph, scope)->outputs) {
            if (reads(slot)) readers.push_back(&slot);
        }
    }
    return readers;
}

op::RestoreScope snapshotScope(const Document& document, NodeId scope) {
    op::RestoreScope snapshot;
    snapshot.scope = scope;
    snapshot.nodes = *scopeNodes(document.graph, scope);
    if (scope != kNoNode) {
        const Node* owner = findNode(document.graph, scope);
        snapshot.inputs = owner->inputs;
        snapshot.outputs = owner->outputs;
    }
    snapshot.nextId = document.graph.nextId;
    for (const auto& node : snapshot.nodes) {
        for (NodeId id : subtreeIds(node)) {
            auto it = document.layout.nodes.find(id);
            if (it != document.layout.nodes.end()) snapshot.layout[id] = it->second;
        }
    }
    return snapshot;
}

std::string uniqueSlotName(const Node& node, const std::string& base) {
    std::string stem = base.empty() ? std::string("Slot") : base;
    std::string name = stem;
    for (int n = 2; node.findSlot(name); ++n) name = stem + " " + std::to_string(n);
    return name;
}

int depthOf(const Graph& graph, NodeId id) {
    int depth = 0;
    for (NodeId scope = scopeOf(graph, id); scope != kNoNode; scope = scopeOf(graph, scope)) {
        ++depth;
    }
    return depth;
}

int groupHeight(const Node& node) {
    int height = 0;
    for (const auto& child : node.children) height = std::max(height, 1 + groupHeight(child));
    return height;
}

}  // namespace detail

namespace {

using namespace detail;

bool isInsertedTransform(const Node& node) {
    const Value* inserted = node.setting("Inserted");
    return node.type == "Transform" && inserted && *inserted == Value(true);
}

// [SECTION] Adding and removing nodes
// Fresh ids for a node and everything it holds, with its inner wires and layout following.
void assignFreshIds(Node& root, NodeId& nextId, std::map<NodeId, NodeLayout>& inner) {
    std::map<NodeId, NodeId> fresh;
    forEachNodeIn(root, [&](Node& node) { fresh[node.id] = nextId++; });
    auto remap = [&](std::optional<Connection>& connection) {
        if (!connection) return;
        auto it = fresh.find(connection->source.node);
        if (it != fresh.end()) connection->source.node = it->second;
    };
    forEachNodeIn(root, [&](Node& node) {
        if (&node != &root) {
            for (auto& slot : node.inputs) remap(slot.connection);
        }
        for (auto& slot : node.outputs) remap(slot.connection);
        node.id = fresh[node.id];
    });
    std::map<NodeId, NodeLayout> placed;
    for (const auto& [id, layout] : inner) {
        if (auto it = fresh.find(id); it != fresh.end()) placed[it->second] = layout;
    }
    inner = std::move(placed);
}

void sortChildren(Node& node) {
    std::sort(node.children.begin(), node.children.end(),
              [](const Node& a, const Node& b) { return a.id < b.id; });
    for (auto& child : node.children) sortChildren(child);
}

EditResult mutateAddNode(Document& doc, const NodeLibrary& library, const op::AddNode& add) {
    Graph& graph = doc.graph;
    if (!scopeNodes(graph, add.parent)) {
        return refuse(Code::NotAGroup, add.parent, {}, "nodes can only be added inside a group");
    }
    Node node = add.node;
    if (!node.isGroup() && !library.find(node.type)) {
        return refuse(Code::NodeUnknownType, kNoNode, {}, "no node type '" + node.type + "'");
    }
    int depth = add.parent == kNoNode ? 0 : depthOf(graph, add.parent) + 1;
    if (depth + groupHeight(node) > kMaxGroupDepth) {
        return refuse(Code::LimitDepth, add.parent, {}, "groups nest at most 32 deep");
    }
    NodeId oldNextId = graph.nextId;
    std::map<NodeId, NodeLayout> inner = add.inner;
    if (node.id == kNoNode) {
        assignFreshIds(node, graph.nextId, inner);
    } else {
        std::set<NodeId> ids;
        for (NodeId id : subtreeIds(node)) {
            if (id <= kNoNode || findNode(graph, id) || !ids.insert(id).second) {
                return refuse(Code::NodeDuplicateId, id, {},
                              "node id " + std::to_string(id) + " is taken");
            }
            graph.nextId = std::max(graph.nextId, id + 1);
        }
    }
    sortChildren(node);
    for (NodeId id : subtreeIds(node)) {
        doc.layout.nodes[id] = inner.count(id) ? inner[id] : NodeLayout{};
    }
    doc.layout.nodes[node.id] = add.layout;
    NodeId id = node.id;
    insertSorted(*scopeNodes(graph, add.parent), std::move(node));
    return done(op::RemoveNodes{{id}, oldNextId}, {id});
}

// The wire a reader of a deleted node gets: an inserted Transform leaves a forced wire from
// its own source (the user's way to connect across spaces); anything else leaves none.
std::optional<Connection> bridgeFor(const Node& removed, const std::set<NodeId>& ids) {
    if (!isInsertedTransform(removed)) return std::nullopt;
    const Slot* in = removed.findSlot("In");
    if (!in || !in->connection || ids.count(in->connection->source.node)) return std::nullopt;
    return Connection{in->connection->source, true};
}

EditResult mutateRemoveNodes(Document& doc, const op::RemoveNodes& remove) {
    Graph& graph = doc.graph;
    if (remove.nodes.empty()) return refuse(Code::NodeNotFound, kNoNode, {}, "no nodes to remove");
    std::set<NodeId> ids(remove.nodes.begin(), remove.nodes.end());
    NodeId scope = scopeOf(graph, remove.nodes.front());
    for (NodeId id : ids) {
        if (!findNode(graph, id)) {
            return refuse(Code::NodeNotFound, id, {}, "there is no node " + std::to_string(id));
        }
        if (scopeOf(graph, id) != scope) {
            return refuse(Code::GroupScope, id, {}, "remove nodes of one group at a time");
        }
    }
    std::vector<Node>& siblings = *scopeNodes(graph, scope);
    op::Batch undo;
    for (const auto& node : siblings) {
        if (!ids.count(node.id)) continue;
        op::AddNode restore{scope, node, doc.layout.nodes[node.id], {}};
        for (NodeId inner : subtreeIds(node)) {
            if (inner != node.id) restore.inner[inner] = doc.layout.nodes[inner];
        }
        undo.steps.push_back(std::move(restore));
    }
    // Readers outside the removed set, in a fixed order: siblings, then the group's outputs.
    auto rewire = [&](NodeId owner, Slot& slot) {
        if (!slot.connection || !ids.count(slot.connection->source.node)) return;
        const Node* source = nullptr;
        for (const auto& node : siblings) {
            if (node.id == slot.connection->source.node) source = &node;
        }
        undo.steps.push_back(op::SetConnection{{owner, slot.name}, slot.connection});
        slot.connection = source ? bridgeFor(*source, ids) : std::nullopt;
    };
    for (auto& node : siblings) {
        if (ids.count(node.id)) continue;
        for (auto& slot : node.inputs) rewire(node.id, slot);
    }
    if (scope != kNoNode) {
        for (auto& slot : findNode(graph, scope)->outputs) rewire(scope, slot);
    }
    for (const auto& node : siblings) {
        if (!ids.count(node.id)) continue;
        for (NodeId id : subtreeIds(node)) doc.layout.nodes.erase(id);
    }
    std::erase_if(siblings, [&](const Node& node) { return ids.count(node.id) > 0; });
    if (remove.nextId) graph.nextId = *remove.nextId;
    return done(std::move(undo));
}

// [SECTION] Wires
struct SideTypes {
    SlotType type = SlotType::Generic;
    Space space = Space::Generic;
    const Node* realNode = nullptr;  // the source side: the real node it comes from
    std::string realSlot;
    bool declared = false;  // the type is the slot's own, not flooded into it
};

// What the target side of a wire is while the wire is not there.
SideTypes targetSide(const FlatView& flat, const Slot& target) {
    SideTypes side{
        target.type, target.space, nullptr, {}, target.declaredType != SlotType::Generic};
    for (size_t w : flat.wiresThrough(&target)) {
        const Slot& reader = *flat.wires[w].reader;
        if (side.type == SlotType::Generic) side.type = reader.type;
        if (side.space == Space::Generic) side.space = reader.space;
        side.declared = reader.declaredType != SlotType::Generic;
    }
    return side;
}

SideTypes sourceSide(const FlatView& flat, const Slot& source, const SlotRef& ref, NodeId scope) {
    FlatEnd end = flat.follow(Connection{ref, false}, scope);
    if (end.slot) {
        return {end.slot->type, end.slot->space, end.node, end.slot->name,
                end.slot->declaredType != SlotType::Generic};
    }
    return {source.type, source.space, nullptr, {}, false};
}

VectorKind kindOf(const NodeLibrary& library, const Node* node, const std::string& slot) {
    const NodeDefinition* definition = node ? library.find(node->type) : nullptr;
    if (!definition) return VectorKind::Direction;
    std::vector<PortDefinition> inputs, outputs;
    definition->portsFor(node->settings, inputs, outputs);
    for (const auto& port : outputs) {
        if (port.name == slot) return port.vector;
    }
    return VectorKind::Direction;
}

Vec2 between(const Document& doc, NodeId a, NodeId b) {
    auto position = [&](NodeId id, Vec2 fallback) {
        auto it = doc.layout.nodes.find(id);
        return it == doc.layout.nodes.end() ? fallback : it->second.position;
    };
    Vec2 pb = position(b, {});
    Vec2 pa = position(a, {pb.x - 240.0, pb.y});
    return {(pa.x + pb.x) / 2.0, (pa.y + pb.y) / 2.0};
}

EditResult insertTransform(Document& doc, const NodeLibrary& library, const op::Connect& connect,
                           const Target& target, const SideTypes& from, const SideTypes& to,
                           std::optional<Connection> old) {
    const NodeDefinition* definition = library.find("Transform");
    if (!definition) {
        return refuse(Code::NodeUnknownType, kNoNode, {}, "the library has no Transform node");
    }
    Settings settings = definition->defaultSettings();
    settings["From"] = std::string(spaceName(from.space));
    settings["To"] = std::string(spaceName(to.space));
    settings["Kind"] = std::string(vectorKindName(kindOf(library, from.realNode, from.realSlot)));
    settings["Inserted"] = true;
    Node transform;
    transform.type = "Transform";
    configureNode(*definition, transform, settings);
    NodeId oldNextId = doc.graph.nextId;
    transform.id = doc.graph.nextId++;
    transform.findSlot("In")->connection = Connection{connect.source, false};
    target.slot->connection = Connection{{transform.id, "Out"}, false};
    doc.layout.nodes[transform.id] = NodeLayout{between(doc, connect.source.node, target.node->id)};
    NodeId id = transform.id;
    insertSorted(*scopeNodes(doc.graph, target.scope), std::move(transform));
    return done(op::Batch{{op::SetConnection{connect.target, std::move(old)},
                           op::RemoveNodes{{id}, oldNextId}}},
                {id});
}

EditResult mutateConnect(Document& doc, const NodeLibrary& library, const op::Connect& connect) {
    Target target;
    EditResult refusal;
    if (!locateTarget(doc.graph, connect.target, target, refusal)) return refusal;
    Slot* source = locateSource(doc.graph, connect.source, target.scope);
    const Node* sourceNode = findNode(doc.graph, connect.source.node);
    if (!source && (!sourceNode || !sourceNode->findSlot(connect.source.slot))) {
        return refuse(
            Code::SlotNotFound, connect.source.node, connect.source.slot,
            "there is no slot " + std::to_string(connect.source.node) + "." + connect.source.slot);
    }
    if (!source) {
        return refuse(Code::ConnectionDirection, connect.source.node, connect.source.slot,
                      "a wire goes from an output of a node beside the input (or, inside a "
                      "group, from one of the group's inputs)");
    }
    if (target.slot->published) {
        return refuse(Code::PublishConnected, connect.target.node, connect.target.slot,
                      "'" + connect.target.slot + "' is published: unpublish it to connect it");
    }
    std::optional<Connection> old = target.slot->connection;
    target.slot->connection.reset();
    resolveGraph(doc.graph);
    FlatView flat = buildFlatView(doc.graph);
    SideTypes from = sourceSide(flat, *source, connect.source, target.scope);
    SideTypes to = targetSide(flat, *target.slot);
    // Two concrete slots: the table decides now. A generic side may still widen (a float
    // chain takes a vec3); validating the whole result decides that.
    Compatibility c = compatibility(from.type, to.type);
    if (!c.allowed && from.declared && to.declared) {
        return refuse(Code::TypeMismatch, connect.target.node, connect.target.slot,
                      "a " + std::string(typeName(from.type)) + " cannot connect into a " +
                          std::string(typeName(to.type)) + ": " + std::string(c.reason));
    }
    bool spatial = isSpatial(from.type) && isSpatial(to.type);
    if (!connect.forced && spatial &&
        spaceRule(from.space, to.space) == SpaceRule::InsertTransform) {
        return insertTransform(doc, library, connect, target, from, to, std::move(old));
    }
    target.slot->connection = Connection{connect.source, connect.forced};
    return done(op::SetConnection{connect.target, std::move(old)});
}

EditResult mutateSetConnection(Document& doc, const op::SetConnection& set) {
    Target target;
    EditResult refusal;
    if (!locateTarget(doc.graph, set.target, target, refusal)) return refusal;
    std::optional<Connection> old = target.slot->connection;
    target.slot->connection = set.connection;
    return done(op::SetConnection{set.target, std::move(old)});
}

EditResult mutateDisconnect(Document& doc, const op::Disconnect& disconnect) {
    Target target;
    EditResult refusal;
    if (!locateTarget(doc.graph, disconnect.target, target, refusal)) return refusal;
    if (target.slot->published && target.slot->connection) {
        return refuse(Code::PublishConnected, disconnect.target.node, disconnect.target.slot,
                      "this wire publishes the slot onto its group: unpublish it instead");
    }
    std::optional<Connection> old = target.slot->connection;
    target.slot->connection.reset();
    return done(op::SetConnection{disconnect.target, std::move(old)});
}

// [SECTION] Values, settings, names, stages, layout
EditResult mutateSetValue(Document& doc, const op::SetValue& set) {
    Node* node = findNode(doc.graph, set.slot.node);
    Slot* slot = node ? node->findSlot(set.slot.slot) : nullptr;
    if (!slot || slot->direction != Direction::Input) {
        return refuse(Code::SlotNotFound, set.slot.node, set.slot.slot,
                      "no input '" + set.slot.slot + "' to set");
    }
    // Generic slots take any vector value: it is fitted to the resolved type when compiled,
    // so a value set while the slot was a vec2 can always be put back.
    SlotType type = slot->declaredType;
    if (auto* text = std::get_if<std::string>(&set.value); text && text->size() > (64u << 10)) {
        return refuse(Code::LimitSize, set.slot.node, set.slot.slot,
                      "text values are at most 64 KiB");
    }
    if (std::string problem = valueProblem(type, set.value); !problem.empty()) {
        bool range = problem.find("finite") != std::string::npos;
        return refuse(range ? Code::ValueOutOfRange : Code::ValueBadShape, set.slot.node,
                      set.slot.slot, problem);
    }
    if (auto* text = std::get_if<std::string>(&set.value);
        text && !text->empty() && (*text)[0] == '/') {
        return refuse(Code::PathAbsolute, set.slot.node, set.slot.slot,
                      "texture paths are relative to the material");
    }
    Value old = slot->value;
    slot->value = set.value;
    return done(op::SetValue{set.slot, std::move(old)});
}

std::string settingProblem(const SettingDefinition& definition, const Value& value) {
    if (!definition.options.empty()) {
        auto* text = std::get_if<std::string>(&value);
        bool known = text && std::find(definition.options.begin(), definition.options.end(),
                                       *text) != definition.options.end();
        return known ? "" : "not one of the options of " + definition.name;
    }
    if (value.index() != definition.defaultValue.index()) {
        return definition.name + " takes another kind of value";
    }
    if (auto* text = std::get_if<std::string>(&value); text && text->size() > (64u << 10)) {
        return definition.name + " is at most 64 KiB";
    }
    if (auto* number = std::get_if<double>(&value)) return valueProblem(SlotType::Float, *number);
    return "";
}

// Slots a new configuration drops must not be in use.
std::string droppedSlotInUse(Graph& graph, const Node& before, const Node& after) {
    for (const auto& slot : before.inputs) {
        if (!after.findSlot(slot.name) && (slot.connection || slot.published)) return slot.name;
    }
    NodeId scope = scopeOf(graph, before.id);
    for (Slot* reader : readersOf(graph, scope, before.id)) {
        if (!after.findSlot(reader->connection->source.slot)) {
            return reader->connection->source.slot;
        }
    }
    return "";
}

EditResult mutateSetSetting(Document& doc, const NodeLibrary& library, const op::SetSetting& set) {
    Node* node = findNode(doc.graph, set.node);
    if (!node) {
        return refuse(Code::NodeNotFound, set.node, {},
                      "there is no node " + std::to_string(set.node));
    }
    const NodeDefinition* definition = library.find(node->type);
    const SettingDefinition* it = nullptr;
    if (definition) {
        for (const auto& setting : definition->settings) {
            if (setting.name == set.setting) it = &setting;
        }
    }
    if (!it) {
        return refuse(Code::SettingUnknown, set.node, {},
                      node->title() + " has no setting '" + set.setting + "'");
    }
    if (auto* text = std::get_if<std::string>(&set.value);
        text && !glslDirectiveIn(*text).empty() && node->type == "Custom GLSL") {
        return refuse(Code::CustomDirective, set.node, {},
                      glslDirectiveIn(*text) + " is not allowed in a Custom GLSL node");
    }
    if (std::string problem = settingProblem(*it, set.value); !problem.empty()) {
        return refuse(Code::SettingBadValue, set.node, {}, problem);
    }
    Settings settings = node->settings;
    settings[set.setting] = set.value;
    Node updated = *node;
    if (std::string problem = configureNode(*definition, updated, settings); !problem.empty()) {
        return refuse(Code::SettingBadValue, set.node, {}, problem);
    }
    if (std::string slot = droppedSlotInUse(doc.graph, *node, updated); !slot.empty()) {
        return refuse(Code::SlotInUse, set.node, slot,
                      "'" + slot + "' is connected or published: free it first");
    }
    Node old = *node;
    *node = std::move(updated);
    return done(op::ReplaceNode{std::move(old)});
}

EditResult mutateReplaceNode(Document& doc, const op::ReplaceNode& replace) {
    Node* node = findNode(doc.graph, replace.node.id);
    if (!node) {
        return refuse(Code::NodeNotFound, replace.node.id, {},
                      "there is no node " + std::to_string(replace.node.id));
    }
    if (node->type != replace.node.type) {
        return refuse(Code::NodeUnknownType, node->id, {}, "ReplaceNode keeps the node's type");
    }
    Node old = *node;
    old.children.clear();
    std::vector<Node> children = std::move(node->children);
    *node = replace.node;
    node->children = std::move(children);
    return done(op::ReplaceNode{std::move(old)});
}

EditResult mutateRename(Document& doc, const op::Rename& rename) {
    Node* node = findNode(doc.graph, rename.node);
    if (!node) {
        return refuse(Code::NodeNotFound, rename.node, {},
                      "there is no node " + std::to_string(rename.node));
    }
    if (rename.name.size() > 256) {
        return refuse(Code::LimitSize, rename.node, {}, "names are at most 256 bytes");
    }
    std::string old = node->name;
    node->name = rename.name;
    return done(op::Rename{rename.node, std::move(old)});
}

EditResult mutateSetStage(Document& doc, const op::SetStage& set) {
    Node* node = findNode(doc.graph, set.node);
    if (!node) {
        return refuse(Code::NodeNotFound, set.node, {},
                      "there is no node " + std::to_string(set.node));
    }
    if (node->isGroup()) {
        return refuse(Code::NodeBadStage, set.node, {},
                      node->title() + " is a group: set the stage of the nodes inside it");
    }
    Stage old = node->stage;
    node->stage = set.stage;
    return done(op::SetStage{set.node, old});
}

bool finitePosition(Vec2 p) {
    return std::isfinite(p.x) && std::isfinite(p.y) && std::fabs(p.x) <= kMaxMagnitude &&
           std::fabs(p.y) <= kMaxMagnitude;
}

EditResult mutateSetLayout(Document& doc, const op::SetLayout& set) {
    auto it = doc.layout.nodes.find(set.node);
    if (it == doc.layout.nodes.end()) {
        return refuse(Code::NodeNotFound, set.node, {},
                      "there is no node " + std::to_string(set.node));
    }
    if (!finitePosition(set.layout.position)) {
        return refuse(Code::ValueOutOfRange, set.node, {}, "positions are finite, within +-1e9");
    }
    NodeLayout old = it->second;
    it->second = set.layout;
    return done(op::SetLayout{set.node, old});
}

EditResult mutateMove(Document& doc, const op::Move& move) {
    auto it = doc.layout.nodes.find(move.node);
    if (it == doc.layout.nodes.end()) {
        return refuse(Code::NodeNotFound, move.node, {},
                      "there is no node " + std::to_string(move.node));
    }
    if (!finitePosition(move.position)) {
        return refuse(Code::ValueOutOfRange, move.node, {}, "positions are finite, within +-1e9");
    }
    Vec2 old = it->second.position;
    it->second.position = move.position;
    return done(op::Move{move.node, old});
}

EditResult mutateBatch(Document& doc, const NodeLibrary& library, const op::Batch& batch) {
    op::Batch undo;
    std::vector<NodeId> created;
    for (const auto& step : batch.steps) {
        EditResult result = mutate(doc, library, step);
        if (!result.applied) return result;
        undo.steps.push_back(std::move(result.inverse));
        created.insert(created.end(), result.created.begin(), result.created.end());
    }
    std::reverse(undo.steps.begin(), undo.steps.end());
    return done(std::move(undo), std::move(created));
}

// [SECTION] Validation of a whole edit
std::tuple<Code, NodeId, std::string> problemKey(const Diagnostic& d) {
    return {d.code, d.node, d.slot};
}

// The errors of `after` that `before` did not have: an edit is refused for what it breaks,
// not for what was already broken (a loaded file's problems).
Diagnostics newProblems(const Diagnostics& before, const Diagnostics& after) {
    std::multiset<std::tuple<Code, NodeId, std::string>> old;
    for (const auto& d : before) old.insert(problemKey(d));
    Diagnostics fresh;
    for (const auto& d : after) {
        auto it = old.find(problemKey(d));
        if (it != old.end()) {
            old.erase(it);
        } else if (d.severity == Severity::Error) {
            fresh.push_back(d);
        }
    }
    return fresh;
}

bool layoutOnly(const Operation& operation) {
    return std::holds_alternative<op::Move>(operation.op) ||
           std::holds_alternative<op::SetLayout>(operation.op) ||
           std::holds_alternative<op::Rename>(operation.op);
}

}  // namespace

// [SECTION] Dispatch
EditResult detail::mutate(Document& doc, const NodeLibrary& library, const Operation& operation) {
    return std::visit(
        [&](const auto& o) -> EditResult {
            using T = std::decay_t<decltype(o)>;
            if constexpr (std::is_same_v<T, op::AddNode>)
                return mutateAddNode(doc, library, o);
            else if constexpr (std::is_same_v<T, op::RemoveNodes>)
                return mutateRemoveNodes(doc, o);
            else if constexpr (std::is_same_v<T, op::Connect>)
                return mutateConnect(doc, library, o);
            else if constexpr (std::is_same_v<T, op::Disconnect>)
                return mutateDisconnect(doc, o);
            else if constexpr (std::is_same_v<T, op::SetConnection>)
                return mutateSetConnection(doc, o);
            else if constexpr (std::is_same_v<T, op::SetValue>)
                return mutateSetValue(doc, o);
            else if constexpr (std::is_same_v<T, op::SetSetting>)
                return mutateSetSetting(doc, library, o);
            else if constexpr (std::is_same_v<T, op::Rename>)
                return mutateRename(doc, o);
            else if constexpr (std::is_same_v<T, op::SetStage>)
                return mutateSetStage(doc, o);
            else if constexpr (std::is_same_v<T, op::SetLayout>)
                return mutateSetLayout(doc, o);
            else if constexpr (std::is_same_v<T, op::Move>)
                return mutateMove(doc, o);
            else if constexpr (std::is_same_v<T, op::Group>)
                return mutateGroup(doc, o);
            else if constexpr (std::is_same_v<T, op::Ungroup>)
                return mutateUngroup(doc, o);
            else if constexpr (std::is_same_v<T, op::Publish>)
                return mutatePublish(doc, o);
            else if constexpr (std::is_same_v<T, op::Unpublish>)
                return mutateUnpublish(doc, o);
            else if constexpr (std::is_same_v<T, op::ReplaceNode>)
                return mutateReplaceNode(doc, o);
            else if constexpr (std::is_same_v<T, op::RestoreScope>)
                return mutateRestoreScope(doc, o);
            else
                return mutateBatch(doc, library, o);
        },
        operation.op);
}

EditResult apply(Document& document, const NodeLibrary& library, const Operation& operation) {
    if (layoutOnly(operation)) return mutate(document, library, operation);
    Document scratch = document;
    EditResult result = mutate(scratch, library, operation);
    if (!result.applied) {
        result.inverse = op::Batch{};
        return result;
    }
    resolveGraph(scratch.graph);
    Diagnostics fresh = newProblems(validateGraph(document.graph), validateGraph(scratch.graph));
    if (!fresh.empty()) {
        EditResult refused;
        refused.diagnostics = std::move(fresh);
        return refused;
    }
    document = std::move(scratch);
    return result;
}

op::AddNode makeAddNode(const NodeLibrary& library, std::string_view type, NodeId parent,
                        Vec2 position) {
    op::AddNode add{parent, makeNode(library, type), {position}, {}};
    if (const NodeDefinition* definition = library.find(type)) add.inner = definition->groupLayout;
    return add;
}

// [SECTION] Descriptions for an undo menu
std::string describe(const Operation& operation) {
    auto ref = [](const SlotRef& r) { return std::to_string(r.node) + "." + r.slot; };
    return std::visit(
        [&](const auto& o) -> std::string {
            using T = std::decay_t<decltype(o)>;
            if constexpr (std::is_same_v<T, op::AddNode>)
                return "Add " + o.node.title();
            else if constexpr (std::is_same_v<T, op::RemoveNodes>)
                return "Delete " + std::to_string(o.nodes.size()) + " node(s)";
            else if constexpr (std::is_same_v<T, op::Connect>)
                return "Connect " + ref(o.source) + " -> " + ref(o.target);
            else if constexpr (std::is_same_v<T, op::Disconnect>)
                return "Disconnect " + ref(o.target);
            else if constexpr (std::is_same_v<T, op::SetConnection>)
                return "Rewire " + ref(o.target);
            else if constexpr (std::is_same_v<T, op::SetValue>)
                return "Set " + ref(o.slot) + " to " + formatValue(o.value);
            else if constexpr (std::is_same_v<T, op::SetSetting>)
                return "Set " + o.setting + " of " + std::to_string(o.node);
            else if constexpr (std::is_same_v<T, op::Rename>)
                return "Rename " + std::to_string(o.node);
            else if constexpr (std::is_same_v<T, op::SetStage>)
                return "Set stage of " + std::to_string(o.node) + " to " +
                       std::string(stageName(o.stage));
            else if constexpr (std::is_same_v<T, op::SetLayout>)
                return "Change view of " + std::to_string(o.node);
            else if constexpr (std::is_same_v<T, op::Move>)
                return "Move " + std::to_string(o.node);
            else if constexpr (std::is_same_v<T, op::Group>)
                return "Group " + std::to_string(o.nodes.size()) + " node(s)";
            else if constexpr (std::is_same_v<T, op::Ungroup>)
                return "Ungroup " + std::to_string(o.group);
            else if constexpr (std::is_same_v<T, op::Publish>)
                return "Publish " + ref(o.slot) + " as " + o.name;
            else if constexpr (std::is_same_v<T, op::Unpublish>)
                return "Unpublish " + ref(o.slot);
            else if constexpr (std::is_same_v<T, op::ReplaceNode>)
                return "Restore " + std::to_string(o.node.id);
            else if constexpr (std::is_same_v<T, op::RestoreScope>)
                return "Restore group " + std::to_string(o.scope);
            else
                return "Edit (" + std::to_string(o.steps.size()) + " steps)";
        },
        operation.op);
}

}  // namespace loom::sg
