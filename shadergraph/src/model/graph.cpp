// Finding things in the model, and the model's invariants.
#include <algorithm>
#include <set>

#include "shadergraph/model.h"

namespace loom::sg {
namespace {

template <typename NodeT>
auto findSlotIn(NodeT& node, std::string_view name) -> decltype(&node.inputs[0]) {
    for (auto& slot : node.inputs) {
        if (slot.name == name) return &slot;
    }
    for (auto& slot : node.outputs) {
        if (slot.name == name) return &slot;
    }
    return nullptr;
}

bool findPlaceIn(std::vector<Node>& siblings, Node* parent, NodeId id, NodePlace& place) {
    for (auto& node : siblings) {
        if (node.id == id) {
            place = {&siblings, parent, &node};
            return true;
        }
        if (node.isGroup() && findPlaceIn(node.children, &node, id, place)) return true;
    }
    return false;
}

// [SECTION] Invariants
struct InvariantChecker {
    const Document& document;
    std::vector<std::string> problems;
    std::set<NodeId> ids;

    void fail(const std::string& what) { problems.push_back(what); }

    void checkScope(const std::vector<Node>& siblings, const Node* owner) {
        for (size_t i = 1; i < siblings.size(); ++i) {
            if (siblings[i - 1].id >= siblings[i].id) fail("siblings not sorted by id");
        }
        for (const auto& node : siblings) checkNode(node, siblings, owner);
    }

    void checkNode(const Node& node, const std::vector<Node>& siblings, const Node* owner) {
        std::string where = "node " + std::to_string(node.id);
        if (node.id <= kNoNode || node.id >= document.graph.nextId) fail(where + ": bad id");
        if (!ids.insert(node.id).second) fail(where + ": duplicate id");
        if (!document.layout.nodes.count(node.id)) fail(where + ": no layout");
        std::set<std::string> names;
        for (const auto* list : {&node.inputs, &node.outputs}) {
            for (const auto& slot : *list) {
                if (!names.insert(slot.name).second) fail(where + ": duplicate slot " + slot.name);
            }
        }
        for (const auto& slot : node.inputs) {
            if (slot.direction != Direction::Input) fail(where + ": input marked output");
            if (slot.connection) checkSource(where, slot.connection->source, siblings, owner);
        }
        for (const auto& slot : node.outputs) {
            if (slot.direction != Direction::Output) fail(where + ": output marked input");
            if (slot.connection && !node.isGroup()) fail(where + ": output with a connection");
            if (slot.connection) checkSource(where, slot.connection->source, node.children, &node);
        }
        if (!node.isGroup() && !node.children.empty()) fail(where + ": children of a non-group");
        if (node.isGroup() && node.stage != Stage::Either) fail(where + ": a group with a stage");
        if (node.isGroup()) checkScope(node.children, &node);
    }

    // A source is an output of a sibling, or an input of the scope's owner group.
    void checkSource(const std::string& where, const SlotRef& source,
                     const std::vector<Node>& siblings, const Node* owner) {
        if (owner && source.node == owner->id) {
            for (const auto& slot : owner->inputs) {
                if (slot.name == source.slot) return;
            }
            fail(where + ": reads a missing group input " + source.slot);
            return;
        }
        for (const auto& sibling : siblings) {
            if (sibling.id != source.node) continue;
            for (const auto& slot : sibling.outputs) {
                if (slot.name == source.slot) return;
            }
        }
        fail(where + ": dangling source " + std::to_string(source.node) + "." + source.slot);
    }
};

}  // namespace

const Slot* Node::findSlot(std::string_view slotName) const {
    return findSlotIn(*this, slotName);
}
Slot* Node::findSlot(std::string_view slotName) {
    return findSlotIn(*this, slotName);
}

const Value* Node::setting(std::string_view settingName) const {
    auto it = settings.find(std::string(settingName));
    return it == settings.end() ? nullptr : &it->second;
}

NodePlace findPlace(Graph& graph, NodeId id) {
    NodePlace place;
    if (id != kNoNode) findPlaceIn(graph.nodes, nullptr, id, place);
    return place;
}

Node* findNode(Graph& graph, NodeId id) {
    return findPlace(graph, id).node;
}

const Node* findNode(const Graph& graph, NodeId id) {
    return findNode(const_cast<Graph&>(graph), id);
}

std::vector<Node>* scopeNodes(Graph& graph, NodeId scope) {
    if (scope == kNoNode) return &graph.nodes;
    Node* owner = findNode(graph, scope);
    return owner && owner->isGroup() ? &owner->children : nullptr;
}

const std::vector<Node>* scopeNodes(const Graph& graph, NodeId scope) {
    return scopeNodes(const_cast<Graph&>(graph), scope);
}

NodeId scopeOf(const Graph& graph, NodeId id) {
    NodePlace place = findPlace(const_cast<Graph&>(graph), id);
    return place.parent ? place.parent->id : kNoNode;
}

std::vector<NodeId> subtreeIds(const Node& node) {
    std::vector<NodeId> ids;
    forEachNodeIn(node, [&](const Node& n) { ids.push_back(n.id); });
    return ids;
}

void insertSorted(std::vector<Node>& siblings, Node node) {
    auto at = std::lower_bound(siblings.begin(), siblings.end(), node.id,
                               [](const Node& n, NodeId id) { return n.id < id; });
    siblings.insert(at, std::move(node));
}

std::vector<std::string> invariantViolations(const Document& document) {
    InvariantChecker checker{document, {}, {}};
    checker.checkScope(document.graph.nodes, nullptr);
    for (const auto& [id, layout] : document.layout.nodes) {
        if (!checker.ids.count(id)) checker.fail("layout for missing node " + std::to_string(id));
    }
    return checker.problems;
}

}  // namespace loom::sg
