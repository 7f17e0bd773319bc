// Edits of nodes (operations.h): adding a node (with fresh ids, or the ids an undo gives
// back) and removing nodes (their readers rewired, an inserted Transform leaving a forced
// wire across), and setting what a node holds: input values, settings (the slots a new
// configuration drops must be free), its name, its stage and its place in the editor. Each
// takes the scratch document and gives the inverse that undoes it, or a refusal.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "nodes/snippets.h"
#include "operations/operations_internal.h"

namespace loom::sg::detail {

// [SECTION] Adding and removing nodes
namespace {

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

// The wire a reader of a deleted node gets: an inserted Transform leaves a forced wire from
// its own source (the user's way to connect across spaces); anything else leaves none.
std::optional<Connection> bridgeFor(const Node& removed, const std::set<NodeId>& ids) {
    if (!isInsertedTransform(removed)) return std::nullopt;
    const Slot* in = removed.findSlot("In");
    if (!in || !in->connection || ids.count(in->connection->source.node)) return std::nullopt;
    return Connection{in->connection->source, true};
}

}  // namespace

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

namespace {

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

bool finitePosition(Vec2 p) {
    return std::isfinite(p.x) && std::isfinite(p.y) && std::fabs(p.x) <= kMaxMagnitude &&
           std::fabs(p.y) <= kMaxMagnitude;
}

}  // namespace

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

}  // namespace loom::sg::detail
