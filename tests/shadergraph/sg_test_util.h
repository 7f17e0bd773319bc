#pragma once
// Helpers for the shader graph tests: a document with a library, and one-line edits.
#include <gtest/gtest.h>

#include <string>

#include "../test_support.h"
#include "shadergraph/compile_graph.h"
#include "shadergraph/library.h"
#include "shadergraph/model.h"
#include "shadergraph/operations.h"

namespace loom::sg::test {

inline const NodeLibrary& library() {
    static const NodeLibrary lib = NodeLibrary::builtIn();
    return lib;
}

// describe(problems): every problem a line (../test_support.h).
using ::loom::test::describe;

// A text picture of a document, for failure messages.
inline void dumpNode(const Node& node, int depth, std::string& out) {
    out += std::string(depth * 2, ' ') + std::to_string(node.id) + " " + node.type + " '" +
           node.name + "'" +
           (node.stage == Stage::Either ? "" : " stage " + std::string(stageName(node.stage))) +
           "\n";
    for (const auto* list : {&node.inputs, &node.outputs}) {
        for (const auto& slot : *list) {
            out += std::string(depth * 2 + 4, ' ') + slot.name + " " +
                   std::string(typeName(slot.type)) + "/" + std::string(spaceName(slot.space)) +
                   " v=" + formatValue(slot.value);
            if (slot.connection) {
                out += " <- " + std::to_string(slot.connection->source.node) + "." +
                       slot.connection->source.slot + (slot.connection->forced ? " forced" : "");
            }
            if (slot.published) out += " published '" + slot.displayName + "'";
            out += "\n";
        }
    }
    for (const auto& [name, value] : node.settings) {
        out += std::string(depth * 2 + 4, ' ') + "[" + name + "] " + formatValue(value) + "\n";
    }
    for (const auto& child : node.children) dumpNode(child, depth + 1, out);
}

inline std::string dump(const Document& doc) {
    std::string out = "nextId " + std::to_string(doc.graph.nextId) + "\n";
    for (const auto& node : doc.graph.nodes) dumpNode(node, 0, out);
    for (const auto& [id, layout] : doc.layout.nodes) {
        out += "layout " + std::to_string(id) + " " + std::to_string(layout.position.x) + "," +
               std::to_string(layout.position.y) + " " + std::string(windowModeName(layout.mode)) +
               (layout.hidden ? " hidden" : "") + "\n";
    }
    return out;
}

struct Editor {
    Document doc;
    const NodeLibrary& lib = library();

    EditResult apply(const Operation& operation) { return sg::apply(doc, lib, operation); }

    // Adds a node and returns its id (fails the test if it cannot).
    NodeId add(const std::string& type, NodeId parent = kNoNode, Vec2 at = {}) {
        EditResult result = apply(makeAddNode(lib, type, parent, at));
        EXPECT_TRUE(result.applied) << type << "\n" << describe(result.diagnostics);
        return result.created.empty() ? kNoNode : result.created.front();
    }

    EditResult connect(NodeId from, const std::string& out, NodeId to, const std::string& in,
                       bool forced = false) {
        return apply(op::Connect{{from, out}, {to, in}, forced});
    }

    // Connects and expects it to work.
    EditResult wire(NodeId from, const std::string& out, NodeId to, const std::string& in) {
        EditResult result = connect(from, out, to, in);
        EXPECT_TRUE(result.applied) << from << "." << out << " -> " << to << "." << in << "\n"
                                    << describe(result.diagnostics);
        return result;
    }

    EditResult set(NodeId node, const std::string& setting, Value value) {
        return apply(op::SetSetting{node, setting, std::move(value)});
    }

    const Node& node(NodeId id) const {
        const Node* found = findNode(doc.graph, id);
        EXPECT_NE(found, nullptr) << "node " << id;
        static const Node none;
        return found ? *found : none;
    }

    const Slot& slot(NodeId id, const std::string& name) const {
        const Slot* found = node(id).findSlot(name);
        EXPECT_NE(found, nullptr) << "slot " << id << "." << name;
        static const Slot none;
        return found ? *found : none;
    }

    SlotType type(NodeId id, const std::string& name) const { return slot(id, name).type; }
    Space space(NodeId id, const std::string& name) const { return slot(id, name).space; }

    int count(const std::string& type) const {
        int n = 0;
        forEachNode(doc.graph, [&](const Node& node) { n += node.type == type; });
        return n;
    }
};

}  // namespace loom::sg::test
