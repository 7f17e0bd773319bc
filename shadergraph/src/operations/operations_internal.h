#pragma once
// Shared by the operations: each `mutate` changes a scratch document (or refuses before it
// changes anything); apply() then validates the result as a whole. The helpers are in
// operations.cpp, each family of mutations in a file of its own (node_operations.cpp,
// wire_operations.cpp, group_operations.cpp); mutate() dispatches to them.
#include <string>

#include "shadergraph/operations.h"

namespace loom::sg::detail {

inline constexpr int kMaxGroupDepth = 32;

EditResult refuse(Code code, NodeId node, std::string slot, std::string message);
EditResult done(Operation inverse, std::vector<NodeId> created = {});

// The end of a wire that reads: an input of a node in `scope`, or (from inside) an output of
// the group `scope`.
struct Target {
    Node* node = nullptr;
    Slot* slot = nullptr;
    NodeId scope = kNoNode;
};
// Finds the target, or fills `refusal` and returns false.
bool locateTarget(Graph& graph, const SlotRef& ref, Target& target, EditResult& refusal);
// The source slot of a wire read in `scope`: an output of a node of the scope, or (from
// inside) an input of the group `scope`. Null when there is none.
Slot* locateSource(Graph& graph, const SlotRef& ref, NodeId scope);

// Every input (and group output, from inside) in `scope` that reads a slot of `node`.
std::vector<Slot*> readersOf(Graph& graph, NodeId scope, NodeId node);

op::RestoreScope snapshotScope(const Document& document, NodeId scope);
std::string uniqueSlotName(const Node& node, const std::string& base);
// How deep a node sits (0 at the top level), and how deep its own groups go.
int depthOf(const Graph& graph, NodeId id);
int groupHeight(const Node& node);
// A Transform the editor inserted between two spaces (its "Inserted" setting).
bool isInsertedTransform(const Node& node);

EditResult mutate(Document& document, const NodeLibrary& library, const Operation& operation);

// node_operations.cpp
EditResult mutateAddNode(Document& document, const NodeLibrary& library, const op::AddNode& add);
EditResult mutateRemoveNodes(Document& document, const op::RemoveNodes& remove);
EditResult mutateSetValue(Document& document, const op::SetValue& set);
EditResult mutateSetSetting(Document& document, const NodeLibrary& library,
                            const op::SetSetting& set);
EditResult mutateReplaceNode(Document& document, const op::ReplaceNode& replace);
EditResult mutateRename(Document& document, const op::Rename& rename);
EditResult mutateSetStage(Document& document, const op::SetStage& set);
EditResult mutateSetLayout(Document& document, const op::SetLayout& set);
EditResult mutateMove(Document& document, const op::Move& move);

// wire_operations.cpp
EditResult mutateConnect(Document& document, const NodeLibrary& library,
                         const op::Connect& connect);
EditResult mutateSetConnection(Document& document, const op::SetConnection& set);
EditResult mutateDisconnect(Document& document, const op::Disconnect& disconnect);

// group_operations.cpp
EditResult mutateGroup(Document& document, const op::Group& operation);
EditResult mutateUngroup(Document& document, const op::Ungroup& operation);
EditResult mutatePublish(Document& document, const op::Publish& operation);
EditResult mutateUnpublish(Document& document, const op::Unpublish& operation);
EditResult mutateRestoreScope(Document& document, const op::RestoreScope& operation);

}  // namespace loom::sg::detail
