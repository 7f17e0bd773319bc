#pragma once
// The flat view of a user's graph: its real (non-group) nodes, and for each of their inputs
// the real output it reads, found by following wires through group slots (thesis fig. 6.5).
// Type and space resolution, cycle detection and the compile graph all work on it, so they
// see through groups as if the graph were flat.
#include <map>
#include <unordered_map>
#include <vector>

#include "shadergraph/diagnostics.h"
#include "shadergraph/model.h"

namespace loom::sg {

struct FlatNode {
    Node* node = nullptr;
    std::vector<NodeId> groups;  // outermost first
};

// One per real input slot.
struct FlatWire {
    size_t readerNode = 0;  // index into FlatView::nodes
    Slot* reader = nullptr;
    size_t sourceNode = 0;
    Slot* source = nullptr;     // the real output read, or null when unconnected
    Slot* valueSlot = nullptr;  // unconnected: the slot whose value counts (maybe a group's)
    bool forced = false;        // any segment on the way is forced
    std::vector<Slot*> path;    // the group slots it passes through, reader side first
};

// Where an endpoint of the user's wire leads on the flat view.
struct FlatEnd {
    Node* node = nullptr;  // a real node, or null when the path ends unconnected
    Slot* slot = nullptr;
    Slot* valueSlot = nullptr;
    bool forced = false;
    bool dangling = false;
};

struct FlatView {
    Graph* graph = nullptr;
    std::vector<FlatNode> nodes;
    std::vector<FlatWire> wires;
    std::unordered_map<const Slot*, std::vector<size_t>> readers;  // real output -> wires
    std::unordered_map<NodeId, size_t> nodeIndex;
    std::unordered_map<NodeId, Node*> groups;
    std::unordered_map<NodeId, NodeId> groupScope;  // group -> the scope it sits in
    // The first real wire that reads through each group input slot.
    std::unordered_map<const Slot*, size_t> groupInputReader;
    Diagnostics problems;  // dangling references, wires that loop through group slots

    // Follows a connection read in `scope` to the real output it ends at.
    FlatEnd follow(const Connection& connection, NodeId scope) const;
    // The wires that pass through a user's input slot (a real input: its own wire; a group
    // input from outside, or a group output from inside: every wire through it).
    std::vector<size_t> wiresThrough(const Slot* slot) const;
    std::vector<Node>* siblings(NodeId scope) const;
};

FlatView buildFlatView(Graph& graph);

// Resolved types and spaces for every real slot, and the rules broken on the way.
struct Resolution {
    std::unordered_map<const Slot*, SlotType> types;
    std::unordered_map<const Slot*, Space> spaces;
    Diagnostics problems;
};
Resolution resolveFlat(const FlatView& flat);

// Thesis algorithm 1 on the flat view: one diagnostic per wire that closes a cycle.
Diagnostics findCycles(const FlatView& flat);

}  // namespace loom::sg
