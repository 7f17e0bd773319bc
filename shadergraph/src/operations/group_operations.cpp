// Group nodes (thesis §5.2, §6.2.1, fig. 6.5): grouping a selection, ungrouping it back
// exactly, publishing slots onto groups and as material properties.
#include <algorithm>
#include <cmath>
#include <set>

#include "operations/operations_internal.h"
#include "shadergraph/compile_graph.h"

namespace loom::sg::detail {
namespace {

// Inserted Transforms sitting between selected nodes go into the group with them.
void addInsertedTransforms(const std::vector<Node>& siblings, NodeId scope, std::set<NodeId>& ids) {
    for (const auto& node : siblings) {
        if (ids.count(node.id) || !isInsertedTransform(node)) continue;
        const Slot* in = node.findSlot("In");
        if (!in || !in->connection || !ids.count(in->connection->source.node)) continue;
        bool readersInside = true, anyReader = false;
        for (const auto& other : siblings) {
            for (const auto& slot : other.inputs) {
                if (slot.connection && slot.connection->source.node == node.id) {
                    anyReader = true;
                    readersInside = readersInside && ids.count(other.id) > 0;
                }
            }
        }
        if (anyReader && readersInside && scope != node.id) ids.insert(node.id);
    }
}

// Inputs of the selection wired from outside become inputs of the group (one per source);
// unconnected top-level published inputs become published inputs of the group.
void makeGroupInputs(Node& group, std::vector<Node>& siblings, NodeId scope,
                     const std::set<NodeId>& ids) {
    std::map<SlotRef, std::string> bySource;
    for (auto& node : siblings) {
        if (!ids.count(node.id)) continue;
        for (auto& slot : node.inputs) {
            if (slot.connection && !ids.count(slot.connection->source.node)) {
                auto [it, added] = bySource.try_emplace(slot.connection->source);
                if (added) {
                    it->second = uniqueSlotName(group, slot.name);
                    Slot outer = makeGroupSlot(it->second, Direction::Input);
                    outer.value = slot.value;
                    outer.connection = Connection{slot.connection->source, false};
                    group.inputs.push_back(std::move(outer));
                }
                slot.connection->source = {group.id, it->second};
            } else if (!slot.connection && slot.published && scope == kNoNode) {
                Slot outer = makeGroupSlot(
                    uniqueSlotName(group, slot.displayName.empty() ? slot.name : slot.displayName),
                    Direction::Input);
                outer.value = slot.value;
                outer.published = true;
                outer.displayName = slot.displayName;
                outer.range = slot.range;
                slot.connection = Connection{{group.id, outer.name}, false};
                group.inputs.push_back(std::move(outer));
            }
        }
    }
}

// Outputs of the selection read from outside become outputs of the group.
void makeGroupOutputs(Graph& graph, Node& group, std::vector<Node>& siblings, NodeId scope,
                      const std::set<NodeId>& ids) {
    std::vector<Slot*> outside;
    for (auto& node : siblings) {
        if (ids.count(node.id)) continue;
        for (auto& slot : node.inputs) outside.push_back(&slot);
    }
    if (scope != kNoNode) {
        for (auto& slot : findNode(graph, scope)->outputs) outside.push_back(&slot);
    }
    for (auto& node : siblings) {
        if (!ids.count(node.id)) continue;
        for (auto& slot : node.outputs) {
            std::string name;
            for (Slot* reader : outside) {
                if (!reader->connection ||
                    reader->connection->source != SlotRef{node.id, slot.name})
                    continue;
                if (name.empty()) {
                    name = uniqueSlotName(group, slot.name);
                    Slot inner = makeGroupSlot(name, Direction::Output);
                    inner.connection = Connection{{node.id, slot.name}, false};
                    group.outputs.push_back(std::move(inner));
                }
                reader->connection->source = {group.id, name};
            }
        }
    }
}

Vec2 centroid(const Document& doc, const std::set<NodeId>& ids) {
    Vec2 sum;
    for (NodeId id : ids) {
        auto it = doc.layout.nodes.find(id);
        if (it == doc.layout.nodes.end()) continue;
        sum.x += it->second.position.x / static_cast<double>(ids.size());
        sum.y += it->second.position.y / static_cast<double>(ids.size());
    }
    return sum;
}

// The wire an inner reader of group input `in` gets when the group goes away.
void lift(Slot& reader, const Slot& in) {
    bool forced = reader.connection->forced;
    if (in.connection) {
        reader.connection = Connection{in.connection->source, forced || in.connection->forced};
        return;
    }
    reader.connection.reset();
    reader.value = in.value;
    reader.published = in.published;
    reader.displayName = in.displayName;
    reader.range = in.range;
}

// What an outside reader of group output `out` reads once the group is gone.
std::optional<Connection> through(const Node& group, const Slot& out, bool forced) {
    if (!out.connection) return std::nullopt;
    forced = forced || out.connection->forced;
    if (out.connection->source.node != group.id) return Connection{out.connection->source, forced};
    const Slot* in = group.findSlot(out.connection->source.slot);  // a pass-through
    if (!in || !in->connection) return std::nullopt;
    return Connection{in->connection->source, forced || in->connection->forced};
}

bool publishable(const Slot& slot, std::string& why) {
    PropertyKind kind;
    if (propertyKindFor(slot.type, slot.range.has_value(), kind)) return true;
    why = slot.type == SlotType::Generic
              ? "'" + slot.name +
                    "' is generic until something sets its type: connect or set it first"
              : "a " + std::string(typeName(slot.type)) + " cannot be a material property";
    return false;
}

}  // namespace

// [SECTION] Group
EditResult mutateGroup(Document& doc, const op::Group& group) {
    Graph& graph = doc.graph;
    if (group.nodes.empty()) {
        return refuse(Code::GroupEmpty, kNoNode, {}, "select the nodes to group");
    }
    NodeId scope = scopeOf(graph, group.nodes.front());
    std::set<NodeId> ids;
    for (NodeId id : group.nodes) {
        const Node* node = findNode(graph, id);
        if (!node) {
            return refuse(Code::NodeNotFound, id, {}, "there is no node " + std::to_string(id));
        }
        if (scopeOf(graph, id) != scope) {
            return refuse(Code::GroupScope, id, {}, "group nodes of one level at a time");
        }
        ids.insert(id);
    }
    int depth = scope == kNoNode ? 0 : depthOf(graph, scope) + 1;
    for (NodeId id : ids) {
        if (depth + 1 + groupHeight(*findNode(graph, id)) > kMaxGroupDepth) {
            return refuse(Code::LimitDepth, id, {}, "groups nest at most 32 deep");
        }
    }
    op::RestoreScope undo = snapshotScope(doc, scope);
    std::vector<Node>& siblings = *scopeNodes(graph, scope);
    addInsertedTransforms(siblings, scope, ids);
    Node node;
    node.id = graph.nextId++;
    node.type = std::string(kGroupType);
    node.name = group.name.empty() ? std::string("Group") : group.name;
    makeGroupInputs(node, siblings, scope, ids);
    makeGroupOutputs(graph, node, siblings, scope, ids);
    for (auto& sibling : siblings) {
        if (ids.count(sibling.id)) node.children.push_back(std::move(sibling));
    }
    std::erase_if(siblings, [&](const Node& n) { return ids.count(n.id) > 0; });
    doc.layout.nodes[node.id] = NodeLayout{centroid(doc, ids)};
    NodeId id = node.id;
    insertSorted(siblings, std::move(node));
    return done(std::move(undo), {id});
}

// [SECTION] Ungroup
EditResult mutateUngroup(Document& doc, const op::Ungroup& ungroup) {
    Graph& graph = doc.graph;
    NodePlace place = findPlace(graph, ungroup.group);
    if (!place.node) {
        return refuse(Code::NodeNotFound, ungroup.group, {},
                      "there is no node " + std::to_string(ungroup.group));
    }
    if (!place.node->isGroup()) {
        return refuse(Code::NotAGroup, ungroup.group, {}, place.node->title() + " is not a group");
    }
    NodeId scope = place.parent ? place.parent->id : kNoNode;
    op::RestoreScope undo = snapshotScope(doc, scope);
    Node group = *place.node;
    for (auto& child : group.children) {
        for (auto& slot : child.inputs) {
            if (!slot.connection || slot.connection->source.node != group.id) continue;
            if (const Slot* in = group.findSlot(slot.connection->source.slot)) lift(slot, *in);
        }
    }
    auto rewire = [&](Slot& reader) {
        if (!reader.connection || reader.connection->source.node != group.id) return;
        const Slot* out = group.findSlot(reader.connection->source.slot);
        reader.connection = out ? through(group, *out, reader.connection->forced) : std::nullopt;
    };
    std::vector<Node>& siblings = *place.siblings;
    std::erase_if(siblings, [&](const Node& n) { return n.id == group.id; });
    for (auto& sibling : siblings) {
        for (auto& slot : sibling.inputs) rewire(slot);
    }
    if (scope != kNoNode) {
        for (auto& slot : findNode(graph, scope)->outputs) rewire(slot);
    }
    for (auto& child : group.children) insertSorted(siblings, std::move(child));
    doc.layout.nodes.erase(group.id);
    return done(std::move(undo));
}

// [SECTION] Publish
namespace {

EditResult publishProperty(Node& node, Slot& slot, const op::Publish& publish, std::string name) {
    const SlotRef& at = publish.slot;
    if (slot.direction == Direction::Output) {
        return refuse(Code::PublishOutput, at.node, at.slot,
                      "outputs publish onto groups; top-level inputs become material properties");
    }
    if (slot.connection) {
        return refuse(Code::PublishConnected, at.node, at.slot,
                      "a connected input takes its value from the wire: disconnect it first");
    }
    std::string why;
    if (!publishable(slot, why)) return refuse(Code::PublishType, at.node, at.slot, why);
    Node old = node;
    old.children.clear();
    slot.published = true;
    slot.displayName = std::move(name);
    slot.range = publish.range;
    return done(op::ReplaceNode{std::move(old)});
}

EditResult publishOntoGroup(Document& doc, NodePlace place, Slot& slot, const op::Publish& publish,
                            std::string name) {
    const SlotRef& at = publish.slot;
    if (slot.published) return refuse(Code::PublishAlready, at.node, at.slot, "already published");
    if (slot.direction == Direction::Input && slot.connection) {
        return refuse(Code::PublishConnected, at.node, at.slot,
                      "a connected input takes its value from the wire: disconnect it first");
    }
    Node& group = *place.parent;
    op::RestoreScope undo = snapshotScope(doc, group.id);
    Slot outer = makeGroupSlot(uniqueSlotName(group, name), slot.direction);
    slot.published = true;
    slot.displayName = std::move(name);
    slot.range = publish.range;
    if (slot.direction == Direction::Input) {
        outer.value = slot.value;
        slot.connection = Connection{{group.id, outer.name}, false};
        group.inputs.push_back(std::move(outer));
    } else {
        outer.connection = Connection{{place.node->id, slot.name}, false};
        group.outputs.push_back(std::move(outer));
    }
    return done(std::move(undo));
}

// The name of the group slot that `slot` (of `node`, in `group`) is published as.
std::string publishedAs(const Node& group, const Node& node, const Slot& slot) {
    if (slot.direction == Direction::Input) {
        bool toGroup = slot.connection && slot.connection->source.node == group.id;
        return toGroup ? slot.connection->source.slot : std::string();
    }
    for (const auto& out : group.outputs) {
        if (out.connection && out.connection->source == SlotRef{node.id, slot.name}) {
            return out.name;
        }
    }
    return {};
}

EditResult unpublishFromGroup(Document& doc, NodePlace place, Slot& slot) {
    Node& group = *place.parent;
    std::string outerName = publishedAs(group, *place.node, slot);
    Slot* outer = outerName.empty() ? nullptr : group.findSlot(outerName);
    bool used =
        outer && (outer->published || (outer->direction == Direction::Input && outer->connection));
    for (Slot* reader : readersOf(doc.graph, scopeOf(doc.graph, group.id), group.id)) {
        used = used || (outer && reader->connection->source.slot == outerName);
    }
    if (used) {
        return refuse(
            Code::SlotInUse, group.id, outerName,
            "the group's slot '" + outerName + "' is wired or published outside: free it first");
    }
    op::RestoreScope undo = snapshotScope(doc, group.id);
    slot.published = false;
    slot.displayName.clear();
    slot.range.reset();
    if (outer) {
        if (slot.direction == Direction::Input) {
            slot.connection.reset();
            slot.value = outer->value;
        }
        auto& list = outer->direction == Direction::Input ? group.inputs : group.outputs;
        std::erase_if(list, [&](const Slot& s) { return s.name == outerName; });
    }
    return done(std::move(undo));
}

}  // namespace

EditResult mutatePublish(Document& doc, const op::Publish& publish) {
    const SlotRef& at = publish.slot;
    NodePlace place = findPlace(doc.graph, at.node);
    Slot* slot = place.node ? place.node->findSlot(at.slot) : nullptr;
    if (!slot) {
        return refuse(Code::SlotNotFound, at.node, at.slot, "no slot '" + at.slot + "' to publish");
    }
    std::string name = publish.name.empty() ? slot->name : publish.name;
    if (name.size() > 256) {
        return refuse(Code::LimitSize, at.node, at.slot, "names are at most 256 bytes");
    }
    const auto& range = publish.range;
    if (range &&
        !(range->min < range->max && std::isfinite(range->min) && std::isfinite(range->max))) {
        return refuse(Code::ValueOutOfRange, at.node, at.slot, "a range needs min < max");
    }
    if (!place.parent) return publishProperty(*place.node, *slot, publish, std::move(name));
    return publishOntoGroup(doc, place, *slot, publish, std::move(name));
}

EditResult mutateUnpublish(Document& doc, const op::Unpublish& unpublish) {
    const SlotRef& at = unpublish.slot;
    NodePlace place = findPlace(doc.graph, at.node);
    Slot* slot = place.node ? place.node->findSlot(at.slot) : nullptr;
    if (!slot) return refuse(Code::SlotNotFound, at.node, at.slot, "no slot '" + at.slot + "'");
    if (!slot->published) {
        return refuse(Code::PublishNot, at.node, at.slot, "'" + slot->name + "' is not published");
    }
    if (place.parent) return unpublishFromGroup(doc, place, *slot);
    Node old = *place.node;
    old.children.clear();
    slot->published = false;
    slot->displayName.clear();
    slot->range.reset();
    return done(op::ReplaceNode{std::move(old)});
}

// [SECTION] RestoreScope
EditResult mutateRestoreScope(Document& doc, const op::RestoreScope& restore) {
    std::vector<Node>* siblings = scopeNodes(doc.graph, restore.scope);
    if (!siblings) {
        return refuse(Code::NotAGroup, restore.scope, {},
                      "there is no group " + std::to_string(restore.scope));
    }
    op::RestoreScope undo = snapshotScope(doc, restore.scope);
    for (const auto& node : *siblings) {
        for (NodeId id : subtreeIds(node)) doc.layout.nodes.erase(id);
    }
    *siblings = restore.nodes;
    if (restore.scope != kNoNode) {
        Node* owner = findNode(doc.graph, restore.scope);
        owner->inputs = restore.inputs;
        owner->outputs = restore.outputs;
    }
    doc.graph.nextId = restore.nextId;
    for (const auto& [id, layout] : restore.layout) doc.layout.nodes[id] = layout;
    return done(std::move(undo));
}

}  // namespace loom::sg::detail
