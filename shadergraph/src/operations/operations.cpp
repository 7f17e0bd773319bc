// Edits as operations with inverses (docs/architecture.md): what the families of operations
// share (refusals, locating the ends of a wire, snapshots of a scope), the dispatch from an
// operation to its family (node_operations.cpp, wire_operations.cpp,
// group_operations.cpp), and apply(), which works on a copy, validates the result as a whole
// and only then replaces the document, so a refused edit changes nothing. Also the
// descriptions of operations for an undo menu.
#include "shadergraph/operations.h"

#include <algorithm>
#include <set>
#include <tuple>
#include <type_traits>

#include "operations/operations_internal.h"
#include "shadergraph/compile_graph.h"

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

bool isInsertedTransform(const Node& node) {
    const Value* inserted = node.setting("Inserted");
    return node.type == "Transform" && inserted && *inserted == Value(true);
}

}  // namespace detail

namespace {

using namespace detail;

// A batch: its steps in order; the inverse undoes them in reverse.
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
