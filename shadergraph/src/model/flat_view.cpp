// The flat view, the flood fill of types and spaces over it (thesis algorithm 2), and cycle
// detection (thesis algorithm 1).
#include "model/flat_view.h"

#include <algorithm>
#include <deque>

namespace loom::sg {
namespace {

std::string slotLabel(const Node& node, const Slot& slot) {
    return "'" + slot.name + "' of " + node.title() + " #" + std::to_string(node.id);
}

Node* findSibling(std::vector<Node>& siblings, NodeId id) {
    auto it = std::lower_bound(siblings.begin(), siblings.end(), id,
                               [](const Node& n, NodeId want) { return n.id < want; });
    if (it != siblings.end() && it->id == id) return &*it;
    for (auto& node : siblings) {  // siblings out of order: still find it
        if (node.id == id) return &node;
    }
    return nullptr;
}

// [SECTION] Building the view
struct Builder {
    FlatView& flat;
    size_t slotCount = 0;

    void walk(std::vector<Node>& siblings, NodeId scope, std::vector<NodeId>& groups) {
        for (auto& node : siblings) {
            slotCount += node.inputs.size() + node.outputs.size();
            if (node.isGroup()) {
                flat.groups[node.id] = &node;
                flat.groupScope[node.id] = scope;
                groups.push_back(node.id);
                walk(node.children, node.id, groups);
                groups.pop_back();
                continue;
            }
            flat.nodeIndex[node.id] = flat.nodes.size();
            flat.nodes.push_back({&node, groups});
        }
    }

    void addWires() {
        for (size_t i = 0; i < flat.nodes.size(); ++i) {
            Node& node = *flat.nodes[i].node;
            NodeId scope = flat.nodes[i].groups.empty() ? kNoNode : flat.nodes[i].groups.back();
            for (auto& slot : node.inputs) addWire(i, node, slot, scope);
        }
    }

    void addWire(size_t index, Node& node, Slot& slot, NodeId scope) {
        FlatWire wire{index, &slot, 0, nullptr, &slot, false};
        if (slot.connection) {
            std::vector<Slot*>& path = wire.path;
            FlatEnd end = followPath(*slot.connection, scope, &path);
            if (end.dangling) {
                flat.problems.push_back({Code::ConnectionDangling, Severity::Error, node.id,
                                         slot.name,
                                         slotLabel(node, slot) + " reads a slot that does not "
                                                                 "exist (or loops through "
                                                                 "group slots)"});
            } else {
                wire.forced = end.forced;
                if (end.node) {
                    wire.sourceNode = flat.nodeIndex.at(end.node->id);
                    wire.source = end.slot;
                } else if (end.valueSlot) {
                    wire.valueSlot = end.valueSlot;
                }
                for (Slot* groupSlot : path) {
                    if (groupSlot->direction == Direction::Input) {
                        flat.groupInputReader.emplace(groupSlot, flat.wires.size());
                    }
                }
            }
        }
        if (wire.source) flat.readers[wire.source].push_back(flat.wires.size());
        flat.wires.push_back(wire);
    }

    FlatEnd followPath(const Connection& connection, NodeId scope, std::vector<Slot*>* path) const;
};

}  // namespace

std::vector<Node>* FlatView::siblings(NodeId scope) const {
    if (scope == kNoNode) return &graph->nodes;
    auto it = groups.find(scope);
    return it == groups.end() ? nullptr : &it->second->children;
}

FlatEnd Builder::followPath(const Connection& connection, NodeId scope,
                            std::vector<Slot*>* path) const {
    FlatEnd end;
    end.forced = connection.forced;
    SlotRef ref = connection.source;
    for (size_t step = 0; step <= slotCount + 1; ++step) {
        if (scope != kNoNode && ref.node == scope) {  // the owner group's input, from inside
            Node* owner = flat.groups.at(scope);
            Slot* slot = owner->findSlot(ref.slot);
            if (!slot || slot->direction != Direction::Input) break;
            if (path) path->push_back(slot);
            if (!slot->connection) {
                end.valueSlot = slot;
                return end;
            }
            end.forced = end.forced || slot->connection->forced;
            ref = slot->connection->source;
            scope = flat.groupScope.at(scope);
            continue;
        }
        std::vector<Node>* siblings = flat.siblings(scope);
        Node* node = siblings ? findSibling(*siblings, ref.node) : nullptr;
        Slot* slot = node ? node->findSlot(ref.slot) : nullptr;
        if (!slot || slot->direction != Direction::Output) break;
        if (!node->isGroup()) {
            end.node = node;
            end.slot = slot;
            return end;
        }
        if (path) path->push_back(slot);
        if (!slot->connection) return end;  // a group output with nothing inside
        end.forced = end.forced || slot->connection->forced;
        ref = slot->connection->source;
        scope = node->id;
    }
    end.dangling = true;
    return end;
}

FlatEnd FlatView::follow(const Connection& connection, NodeId scope) const {
    Builder builder{const_cast<FlatView&>(*this), 0};
    for (const auto& [id, group] : groups) {
        builder.slotCount += group->inputs.size() + group->outputs.size();
    }
    builder.slotCount += wires.size() + nodes.size();
    return builder.followPath(connection, scope, nullptr);
}

std::vector<size_t> FlatView::wiresThrough(const Slot* slot) const {
    std::vector<size_t> found;
    for (size_t w = 0; w < wires.size(); ++w) {
        bool through = wires[w].reader == slot;
        for (const Slot* step : wires[w].path) through = through || step == slot;
        if (through) found.push_back(w);
    }
    return found;
}

FlatView buildFlatView(Graph& graph) {
    FlatView flat;
    flat.graph = &graph;
    Builder builder{flat, 0};
    std::vector<NodeId> groups;
    builder.walk(graph.nodes, kNoNode, groups);
    builder.addWires();
    return flat;
}

// [SECTION] Flood fill (thesis algorithm 2), for types and for spaces
namespace {

// One flood fill over the real slots. The two uses differ only in which slots are
// flood-filled ("members"), which wires carry the value, and what a concrete slot offers.
struct Flood {
    const FlatView& flat;
    std::vector<std::pair<size_t, Slot*>> slots;  // (node index, slot)
    std::unordered_map<const Slot*, size_t> index;
    std::vector<size_t> wireOfInput;  // slot index -> wire index (inputs)

    explicit Flood(const FlatView& view) : flat(view) {
        for (size_t n = 0; n < flat.nodes.size(); ++n) {
            for (auto* list : {&flat.nodes[n].node->inputs, &flat.nodes[n].node->outputs}) {
                for (auto& slot : *list) {
                    index[&slot] = slots.size();
                    slots.push_back({n, &slot});
                }
            }
        }
        wireOfInput.assign(slots.size(), SIZE_MAX);
        for (size_t w = 0; w < flat.wires.size(); ++w) {
            wireOfInput[index.at(flat.wires[w].reader)] = w;
        }
    }

    const Node& nodeOf(size_t s) const { return *flat.nodes[slots[s].first].node; }

    // A wire next to a flooded region: the concrete slot on its other end.
    struct Edge {
        size_t concrete;
        bool concreteIsSource;
        size_t wire;
    };

    template <typename IsMember, typename Carries, typename SameGroup, typename Visit>
    void fill(IsMember isMember, Carries carries, SameGroup sameGroup, Visit visit) const {
        std::vector<char> seen(slots.size(), 0);
        for (size_t start = 0; start < slots.size(); ++start) {
            if (seen[start] || !isMember(start)) continue;
            std::vector<size_t> region;
            std::vector<Edge> edges;
            std::deque<size_t> queue{start};
            seen[start] = 1;
            while (!queue.empty()) {
                size_t s = queue.front();
                queue.pop_front();
                region.push_back(s);
                auto reach = [&](size_t other, bool otherIsSource, size_t wire) {
                    if (isMember(other)) {
                        if (!seen[other]) queue.push_back(other), seen[other] = 1;
                    } else {
                        edges.push_back({other, otherIsSource, wire});
                    }
                };
                const Node& node = nodeOf(s);
                for (auto* list : {&node.inputs, &node.outputs}) {
                    for (const auto& other : *list) {
                        size_t o = index.at(&other);
                        if (o != s && isMember(o) && sameGroup(*slots[s].second, other) &&
                            !seen[o]) {
                            queue.push_back(o), seen[o] = 1;
                        }
                    }
                }
                if (slots[s].second->direction == Direction::Input) {
                    size_t w = wireOfInput[s];
                    if (w != SIZE_MAX && flat.wires[w].source && carries(flat.wires[w])) {
                        reach(index.at(flat.wires[w].source), true, w);
                    }
                } else if (auto it = flat.readers.find(slots[s].second); it != flat.readers.end()) {
                    for (size_t w : it->second) {
                        if (carries(flat.wires[w])) reach(index.at(flat.wires[w].reader), false, w);
                    }
                }
            }
            visit(region, edges);
        }
    }
};

struct TypeResolver {
    const Flood& flood;
    Resolution& out;

    bool member(size_t s) const { return flood.slots[s].second->declaredType == SlotType::Generic; }

    void run() {
        auto sameGroup = [](const Slot& a, const Slot& b) {
            return a.typeGroup >= 0 && a.typeGroup == b.typeGroup;
        };
        flood.fill([&](size_t s) { return member(s); }, [](const FlatWire&) { return true; },
                   sameGroup, [&](auto& region, auto& edges) { resolveRegion(region, edges); });
        for (const auto& [slot, s] : flood.index) {
            if (!member(s)) out.types[slot] = slot->declaredType;
        }
        checkConcreteWires();
    }

    void resolveRegion(const std::vector<size_t>& region, const std::vector<Flood::Edge>& edges) {
        SlotType chosen = SlotType::Generic;
        const Flood::Edge* from = nullptr;  // the wire the type comes in by
        for (const auto& edge : edges) {
            SlotType t = flood.slots[edge.concrete].second->declaredType;
            if (t != SlotType::Float) {
                chosen = t;
                from = &edge;
                break;
            }
            if (!from) from = &edge;
            chosen = SlotType::Float;
        }
        for (size_t s : region) out.types[flood.slots[s].second] = chosen;
        if (chosen == SlotType::Generic) return;
        for (const auto& edge : edges) checkEdge(edge, chosen, region);
        for (size_t s : region) {
            if (checkAccepts(s, chosen, *from)) break;
        }
    }

    void checkEdge(const Flood::Edge& edge, SlotType chosen, const std::vector<size_t>& region) {
        const Slot& concrete = *flood.slots[edge.concrete].second;
        SlotType from = edge.concreteIsSource ? concrete.declaredType : chosen;
        SlotType to = edge.concreteIsSource ? chosen : concrete.declaredType;
        Compatibility c = compatibility(from, to);
        if (c.allowed) return;
        const FlatWire& wire = flood.flat.wires[edge.wire];
        const Node& reader = *flood.flat.nodes[wire.readerNode].node;
        const Node& generic = flood.nodeOf(region.front());
        out.problems.push_back({Code::TypeMismatch, Severity::Error, reader.id, wire.reader->name,
                                slotLabel(reader, *wire.reader) + ": " + generic.title() + " #" +
                                    std::to_string(generic.id) + " is " +
                                    std::string(typeName(chosen)) + " here, so a " +
                                    std::string(typeName(from)) + " cannot connect into a " +
                                    std::string(typeName(to)) + ": " + std::string(c.reason)});
    }

    // Reported on the wire that brings the type in, so cutting that wire mends it.
    bool checkAccepts(size_t s, SlotType chosen, const Flood::Edge& from) {
        const Slot& slot = *flood.slots[s].second;
        if (slot.accepts & typeBit(chosen)) return false;
        const Node& node = flood.nodeOf(s);
        const FlatWire& wire = flood.flat.wires[from.wire];
        const Node& reader = *flood.flat.nodes[wire.readerNode].node;
        out.problems.push_back(
            {Code::TypeMismatch, Severity::Error, reader.id, wire.reader->name,
             slotLabel(node, slot) + " cannot be a " + std::string(typeName(chosen))});
        return true;
    }

    void checkConcreteWires() {
        for (const auto& wire : flood.flat.wires) {
            if (!wire.source || member(flood.index.at(wire.source)) ||
                member(flood.index.at(wire.reader))) {
                continue;
            }
            Compatibility c = compatibility(wire.source->declaredType, wire.reader->declaredType);
            if (c.allowed) continue;
            const Node& reader = *flood.flat.nodes[wire.readerNode].node;
            const Node& source = *flood.flat.nodes[wire.sourceNode].node;
            out.problems.push_back(
                {Code::TypeMismatch, Severity::Error, reader.id, wire.reader->name,
                 "a " + std::string(typeName(wire.source->declaredType)) + " (" +
                     slotLabel(source, *wire.source) + ") cannot connect into the " +
                     std::string(typeName(wire.reader->declaredType)) + " " +
                     slotLabel(reader, *wire.reader) + ": " + std::string(c.reason)});
        }
    }
};

struct SpaceResolver {
    const Flood& flood;
    Resolution& out;

    SlotType typeOf(size_t s) const { return out.types.at(flood.slots[s].second); }
    bool spatial(size_t s) const { return isSpatial(typeOf(s)); }
    bool member(size_t s) const {
        return flood.slots[s].second->declaredSpace == Space::Generic && spatial(s);
    }
    bool carries(const FlatWire& wire) const {
        return !wire.forced && spatial(flood.index.at(wire.source)) &&
               spatial(flood.index.at(wire.reader));
    }

    void run() {
        auto sameGroup = [](const Slot& a, const Slot& b) {
            return a.spaceGroup >= 0 && a.spaceGroup == b.spaceGroup;
        };
        flood.fill([&](size_t s) { return member(s); },
                   [&](const FlatWire& w) { return carries(w); }, sameGroup,
                   [&](auto& region, auto& edges) { resolveRegion(region, edges); });
        for (const auto& [slot, s] : flood.index) {
            if (!member(s)) out.spaces[slot] = spatial(s) ? slot->declaredSpace : Space::Generic;
        }
        checkConcreteWires();
    }

    void resolveRegion(const std::vector<size_t>& region, const std::vector<Flood::Edge>& edges) {
        Space chosen = edges.empty() ? Space::Generic
                                     : flood.slots[edges.front().concrete].second->declaredSpace;
        for (size_t s : region) out.spaces[flood.slots[s].second] = chosen;
        for (const auto& edge : edges) {
            Space other = flood.slots[edge.concrete].second->declaredSpace;
            if (other != chosen) report(flood.flat.wires[edge.wire], chosen, other);
        }
    }

    void checkConcreteWires() {
        for (const auto& wire : flood.flat.wires) {
            if (!wire.source || !carries(wire)) continue;
            if (member(flood.index.at(wire.source)) || member(flood.index.at(wire.reader))) {
                continue;
            }
            if (wire.source->declaredSpace != wire.reader->declaredSpace) {
                report(wire, wire.source->declaredSpace, wire.reader->declaredSpace);
            }
        }
    }

    void report(const FlatWire& wire, Space a, Space b) {
        const Node& reader = *flood.flat.nodes[wire.readerNode].node;
        out.problems.push_back(
            {Code::SpaceConflict, Severity::Error, reader.id, wire.reader->name,
             slotLabel(reader, *wire.reader) + " joins " + std::string(spaceName(a)) + " and " +
                 std::string(spaceName(b)) + " space without a Transform between them"});
    }
};

}  // namespace

Resolution resolveFlat(const FlatView& flat) {
    Resolution out;
    Flood flood(flat);
    TypeResolver{flood, out}.run();
    SpaceResolver{flood, out}.run();
    return out;
}

// [SECTION] Cycles (thesis algorithm 1, without recursion so deep graphs cannot overflow)
Diagnostics findCycles(const FlatView& flat) {
    Diagnostics problems;
    std::vector<std::vector<size_t>> inputs(flat.nodes.size());  // node -> wires it reads
    for (size_t w = 0; w < flat.wires.size(); ++w) {
        if (flat.wires[w].source) inputs[flat.wires[w].readerNode].push_back(w);
    }
    enum : char { kUnvisited, kOnPath, kChecked };
    std::vector<char> state(flat.nodes.size(), kUnvisited);
    std::vector<std::pair<size_t, size_t>> path;  // (node, next input to look at)
    for (size_t start = 0; start < flat.nodes.size(); ++start) {
        if (state[start] != kUnvisited) continue;
        path.push_back({start, 0});
        state[start] = kOnPath;
        while (!path.empty()) {
            auto& [node, next] = path.back();
            if (next == inputs[node].size()) {
                state[node] = kChecked;
                path.pop_back();
                continue;
            }
            const FlatWire& wire = flat.wires[inputs[node][next++]];
            size_t source = wire.sourceNode;
            if (state[source] == kUnvisited) {
                state[source] = kOnPath;
                path.push_back({source, 0});
            } else if (state[source] == kOnPath) {
                std::string loop;
                bool inLoop = false;
                for (const auto& step : path) {
                    inLoop = inLoop || step.first == source;
                    if (inLoop) {
                        loop += flat.nodes[step.first].node->title() + " #" +
                                std::to_string(flat.nodes[step.first].node->id) + " <- ";
                    }
                }
                const Node& reader = *flat.nodes[wire.readerNode].node;
                problems.push_back({Code::Cycle, Severity::Error, reader.id, wire.reader->name,
                                    "this connection closes a cycle: " + loop +
                                        flat.nodes[source].node->title() + " #" +
                                        std::to_string(flat.nodes[source].node->id)});
            }
        }
    }
    return problems;
}

}  // namespace loom::sg
