// Wires (operations.h): connecting an output into an input, with a Transform inserted where
// the two sides are in different spaces (unless the wire is forced), rewiring and
// disconnecting. Each takes the scratch document and gives the inverse, or a refusal.
#include <optional>

#include "model/flat_view.h"
#include "operations/operations_internal.h"
#include "shadergraph/compile_graph.h"

namespace loom::sg::detail {

// [SECTION] Wires
namespace {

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

}  // namespace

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

}  // namespace loom::sg::detail
