#pragma once
// Every edit is an operation (docs/shadergraph.md): a plain struct that apply() carries out on a
// Document. apply() returns the operation that undoes it, so applying an operation and then
// its inverse gives back an identical document; applying the inverse's inverse redoes it.
// A refused operation changes nothing and says why, with every problem it found.
//
//     auto added = sg::apply(doc, library, sg::op::AddNode{sg::kNoNode,
//                                                  sg::makeNode(library, "Multiply")});
//     sg::NodeId multiply = added.created.front();
//     auto wired = sg::apply(doc, library, sg::op::Connect{{uv, "UV"}, {multiply, "A"}});
//     if (!wired.applied) showProblems(wired.diagnostics);
//     undoStack.push_back(std::move(wired.inverse));
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "shadergraph/diagnostics.h"
#include "shadergraph/library.h"
#include "shadergraph/model.h"

namespace loom::sg {

struct Operation;

namespace op {

// Adds `node` (from makeNode()) inside group `parent` (kNoNode: the top level). A node with
// id kNoNode gets fresh ids for itself and everything it holds; a node with ids keeps them.
// `inner` places the nodes inside a group (keyed by the ids `node` holds).
struct AddNode {
    NodeId parent = kNoNode;
    Node node;
    NodeLayout layout;
    std::map<NodeId, NodeLayout> inner;
};

// Removes nodes of one scope and every wire they have. Deleting an inserted Transform keeps
// the connection it sat on, forced across the two spaces (thesis §5.3.2). `nextId` (set by
// undoing an AddNode) winds the id allocator back.
struct RemoveNodes {
    std::vector<NodeId> nodes;
    std::optional<NodeId> nextId;
};

// Connects an output to an input of the same scope (from inside a group, the group's input
// slots are sources and its output slots are targets). Replaces the input's old wire. When
// the two sides are in different spaces, a Transform node is inserted between them unless
// `forced`.
struct Connect {
    SlotRef source;
    SlotRef target;
    bool forced = false;
};

struct Disconnect {
    SlotRef target;
};

// Sets an input's wire exactly as given (or none): no Transform is inserted. For undo.
struct SetConnection {
    SlotRef target;
    std::optional<Connection> connection;
};

struct SetValue {
    SlotRef slot;
    Value value;
};

// Changes a setting; the node's ports follow (a Swizzle mask changes its output's type).
struct SetSetting {
    NodeId node = kNoNode;
    std::string setting;
    Value value;
};

struct Rename {
    NodeId node = kNoNode;
    std::string name;
};

// Forces a node's work into one stage (a lighting node in the vertex stage is per-vertex
// lighting), or with Either gives the choice back to the compiler. Refused for a group: its
// nodes each have their own.
struct SetStage {
    NodeId node = kNoNode;
    Stage stage = Stage::Either;
};

// Editor-only data: position, window mode, whether an inserted transform is shown.
struct SetLayout {
    NodeId node = kNoNode;
    NodeLayout layout;
};

struct Move {
    NodeId node = kNoNode;
    Vec2 position;
};

// Moves sibling nodes into a new group node; wires crossing the selection become the
// group's slots, and published inputs stay published through the group.
struct Group {
    std::vector<NodeId> nodes;
    std::string name = "Group";
};

// Puts a group's children back in its place, rewired exactly as before grouping.
struct Ungroup {
    NodeId group = kNoNode;
};

// Top level: the input becomes a material property named `name`. In a group: the slot
// (input or output) becomes a slot of the group called `name`.
struct Publish {
    SlotRef slot;
    std::string name;
    std::optional<Range> range;
};

struct Unpublish {
    SlotRef slot;
};

// Puts a node's settings, slots and name back exactly (its children stay): the inverse of
// SetSetting and of publishing at the top level.
struct ReplaceNode {
    Node node;
};

// Puts one scope back as it was: the inverse of structural edits.
struct RestoreScope {
    NodeId scope = kNoNode;
    std::vector<Node> nodes;
    std::vector<Slot> inputs;  // the scope's own slots, when it is a group
    std::vector<Slot> outputs;
    NodeId nextId = 1;
    std::map<NodeId, NodeLayout> layout;  // every node of the scope
};

// Several operations as one undo step; refused as a whole if one step is.
struct Batch {
    std::vector<Operation> steps;
};

}  // namespace op

using OperationVariant =
    std::variant<op::AddNode, op::RemoveNodes, op::Connect, op::Disconnect, op::SetConnection,
                 op::SetValue, op::SetSetting, op::Rename, op::SetStage, op::SetLayout, op::Move,
                 op::Group, op::Ungroup, op::Publish, op::Unpublish, op::ReplaceNode,
                 op::RestoreScope, op::Batch>;

struct Operation {
    OperationVariant op;
    template <typename T>
    Operation(T value) : op(std::move(value)) {}
};

struct EditResult {
    bool applied = false;
    Diagnostics diagnostics;  // why it was refused; or warnings about what it did
    Operation inverse = op::Batch{};
    std::vector<NodeId> created;  // nodes it added (a new group, an inserted Transform)
};

// Applies `operation`: all or nothing. The document must be resolved (apply() and the loader
// keep it so; call resolveGraph() on one built by hand).
EditResult apply(Document& document, const NodeLibrary& library, const Operation& operation);

// The AddNode for a new node of `type` at `position` (a saved group keeps its inner layout).
op::AddNode makeAddNode(const NodeLibrary& library, std::string_view type, NodeId parent = kNoNode,
                        Vec2 position = {});

// A short text for an undo menu: "Connect 3.Out -> 5.A".
std::string describe(const Operation& operation);

}  // namespace loom::sg
