// Group nodes (thesis §5.2, §6.2.1, fig. 6.5, 8.5): boundary wires become group slots,
// ungroup restores the flat graph exactly, groups nest, inner slots publish onto their group,
// and every algorithm sees through groups.
#include <gtest/gtest.h>

#include "sg_test_util.h"

using namespace loom::sg;
using loom::sg::test::Editor;
using loom::test::describe;

namespace {

// The thesis's textured Blinn-Phong (fig. 8.1) with a published color: Texture 2D and a
// tint feed Blinn-Phong, which feeds the Output.
struct Glossy : Editor {
    NodeId uv = add("UV");
    NodeId tex = add("Texture 2D", kNoNode, {100, 0});
    NodeId tint = add("Color", kNoNode, {100, 150});
    NodeId multiply = add("Multiply", kNoNode, {250, 50});
    NodeId blinn = add("Blinn-Phong", kNoNode, {400, 50});
    NodeId output = add("Output", kNoNode, {600, 50});
    Glossy() {
        wire(uv, "UV", tex, "UV");
        wire(tex, "Color", multiply, "A");
        wire(tint, "Out", multiply, "B");
        wire(multiply, "Out", blinn, "Diffuse");
        wire(tex, "Alpha", blinn, "Gloss");
        wire(blinn, "Color", output, "Color");
        EXPECT_TRUE(apply(op::Publish{{tint, "Color"}, "Main Color", {}}).applied);
        EXPECT_TRUE(apply(op::Publish{{blinn, "Shininess"}, "Shininess", Range{0.01, 1}}).applied);
    }
    NodeId group(std::vector<NodeId> nodes, const std::string& name = "Glossy") {
        EditResult result = apply(op::Group{std::move(nodes), name});
        EXPECT_TRUE(result.applied) << describe(result.diagnostics);
        return result.created.empty() ? kNoNode : result.created[0];
    }
};

// What the compiler sees, without the group path: node ids, types, and where inputs read.
std::vector<std::string> flatSummary(const Graph& graph) {
    CompileGraph compiled = buildCompileGraph(graph, test::library());
    std::vector<std::string> lines;
    for (const auto& node : compiled.nodes) {
        std::string line = std::to_string(node.id) + " " + node.type;
        for (const auto& in : node.inputs) {
            line +=
                " " + in.name + "=" +
                (in.source >= 0 ? std::to_string(compiled.nodes[in.source].id) + "." + in.sourceSlot
                                : formatValue(in.value) + in.binding + in.property) +
                ":" + std::string(typeName(in.type)) + "/" + std::string(spaceName(in.space));
        }
        lines.push_back(line);
    }
    return lines;
}

TEST(Groups, GroupThenUngroupRestoresTheFlatGraphExactly) {
    Glossy e;
    Graph flat = e.doc.graph;
    NodeId group = e.group({e.tex, e.tint, e.multiply, e.blinn});
    EXPECT_EQ(e.doc.graph.nodes.size(), 3u);  // UV, the group, Output
    ASSERT_TRUE(e.apply(op::Ungroup{group}).applied);
    EXPECT_EQ(e.doc.graph.nodes, flat.nodes);
    EXPECT_TRUE(invariantViolations(e.doc).empty());
}

TEST(Groups, PublishedSlotsStayMaterialPropertiesThroughAGroup) {
    Glossy e;
    auto before = materialProperties(e.doc.graph);
    ASSERT_EQ(before.size(), 2u);
    NodeId group = e.group({e.tint, e.multiply, e.blinn});
    auto grouped = materialProperties(e.doc.graph);
    ASSERT_EQ(grouped.size(), 2u);
    for (size_t i = 0; i < 2; ++i) {
        EXPECT_EQ(grouped[i].name, before[i].name);
        EXPECT_EQ(grouped[i].kind, before[i].kind);
        EXPECT_EQ(grouped[i].value, before[i].value);
        EXPECT_EQ(grouped[i].range, before[i].range);
        EXPECT_EQ(grouped[i].slot.node, group);  // now a slot of the group
    }
    EXPECT_EQ(grouped[0].name, "_MainColor");
    EXPECT_EQ(grouped[1].kind, PropertyKind::Range);
    ASSERT_TRUE(e.apply(op::Ungroup{group}).applied);
    auto after = materialProperties(e.doc.graph);
    ASSERT_EQ(after.size(), 2u);
    EXPECT_EQ(after[0].slot, before[0].slot);
    EXPECT_EQ(after[1].slot, before[1].slot);
}

TEST(Groups, EditsToAGroupSlotSurviveUngrouping) {
    Glossy e;
    NodeId group = e.group({e.tint, e.multiply});
    const Node& g = e.node(group);
    std::string colorSlot;
    for (const auto& slot : g.inputs) {
        if (slot.published) colorSlot = slot.name;
    }
    ASSERT_EQ(colorSlot, "Main Color");
    ASSERT_TRUE(e.apply(op::SetValue{{group, colorSlot}, std::vector<double>{1, 0, 0}}).applied);
    ASSERT_TRUE(e.apply(op::Ungroup{group}).applied);
    EXPECT_EQ(e.slot(e.tint, "Color").value, Value(std::vector<double>{1, 0, 0}));
    EXPECT_TRUE(e.slot(e.tint, "Color").published);
}

TEST(Groups, EveryAlgorithmSeesThroughGroups) {
    Glossy e;
    std::vector<std::string> flat = flatSummary(e.doc.graph);
    NodeId inner = e.group({e.tex, e.multiply});
    EXPECT_EQ(flatSummary(e.doc.graph), flat);
    e.group({inner, e.blinn}, "Outer");  // nested
    EXPECT_EQ(flatSummary(e.doc.graph), flat);
    EXPECT_TRUE(validateGraph(e.doc.graph).empty()) << describe(validateGraph(e.doc.graph));
}

TEST(Groups, BoundaryWiresBecomeSlotsOfTheGroup) {
    Glossy e;
    NodeId group = e.group({e.tex, e.multiply});
    const Node& g = e.node(group);
    // In: the UV from outside, the tint from outside. Out: what Blinn-Phong reads.
    std::vector<std::string> inputs, outputs;
    for (const auto& slot : g.inputs) inputs.push_back(slot.name);
    for (const auto& slot : g.outputs) outputs.push_back(slot.name);
    EXPECT_EQ(inputs, (std::vector<std::string>{"UV", "B"}));
    EXPECT_EQ(outputs, (std::vector<std::string>{"Alpha", "Out"}));
    EXPECT_EQ(g.findSlot("UV")->connection->source, (SlotRef{e.uv, "UV"}));
    EXPECT_EQ(e.slot(e.tex, "UV").connection->source, (SlotRef{group, "UV"}));
    EXPECT_EQ(g.findSlot("Out")->connection->source, (SlotRef{e.multiply, "Out"}));
    EXPECT_EQ(e.slot(e.blinn, "Diffuse").connection->source, (SlotRef{group, "Out"}));
    EXPECT_EQ(g.findSlot("Out")->type, SlotType::Color);  // resolved through the group
    EXPECT_EQ(g.findSlot("UV")->type, SlotType::Vec2);
}

TEST(Groups, OneSourceReadTwiceMakesOneGroupInput) {
    Editor e;
    NodeId value = e.add("Value"), a = e.add("Sin"), b = e.add("Cos");
    e.wire(value, "Out", a, "In");
    e.wire(value, "Out", b, "In");
    EditResult grouped = e.apply(op::Group{{a, b}, "Waves"});
    ASSERT_TRUE(grouped.applied);
    EXPECT_EQ(e.node(grouped.created[0]).inputs.size(), 1u);
}

TEST(Groups, NestAndUngroupBackToTheFlatGraph) {
    Glossy e;
    Graph flat = e.doc.graph;
    NodeId inner = e.group({e.tex, e.multiply}, "Inner");
    NodeId outer = e.group({inner, e.blinn, e.tint}, "Outer");
    EXPECT_EQ(scopeOf(e.doc.graph, e.tex), inner);
    EXPECT_EQ(scopeOf(e.doc.graph, inner), outer);
    ASSERT_TRUE(e.apply(op::Ungroup{outer}).applied);
    ASSERT_TRUE(e.apply(op::Ungroup{inner}).applied);
    EXPECT_EQ(e.doc.graph.nodes, flat.nodes);
}

TEST(Groups, UngroupingAnInnerGroupFirstAlsoRestores) {
    Glossy e;
    Graph flat = e.doc.graph;
    NodeId inner = e.group({e.tex, e.multiply}, "Inner");
    NodeId outer = e.group({inner, e.blinn, e.tint}, "Outer");
    ASSERT_TRUE(e.apply(op::Ungroup{inner}).applied);
    ASSERT_TRUE(e.apply(op::Ungroup{outer}).applied);
    EXPECT_EQ(e.doc.graph.nodes, flat.nodes);
}

TEST(Groups, PublishAnInnerSlotOntoItsGroup) {
    Glossy e;
    NodeId group = e.group({e.tex, e.multiply, e.blinn});
    ASSERT_TRUE(e.apply(op::Publish{{e.blinn, "Specular"}, "Highlight", {}}).applied);
    const Slot* outer = e.node(group).findSlot("Highlight");
    ASSERT_NE(outer, nullptr);
    EXPECT_EQ(outer->type, SlotType::Color);
    EXPECT_EQ(e.slot(e.blinn, "Specular").connection->source, (SlotRef{group, "Highlight"}));
    // Wire into it from outside: the inner slot reads it.
    NodeId red = e.add("Color");
    e.wire(red, "Out", group, "Highlight");
    CompileGraph compiled = buildCompileGraph(e.doc.graph, e.lib);
    const CompileNode* blinn = compiled.find(e.blinn);
    ASSERT_NE(blinn, nullptr);
    for (const auto& in : blinn->inputs) {
        if (in.name == "Specular") {
            EXPECT_EQ(compiled.nodes[in.source].id, red);
        }
    }
    EXPECT_EQ(blinn->groups, (std::vector<NodeId>{group}));
    // The group slot is wired: unpublishing is refused until it is free.
    EXPECT_FALSE(e.apply(op::Unpublish{{e.blinn, "Specular"}}).applied);
    ASSERT_TRUE(e.apply(op::Disconnect{{group, "Highlight"}}).applied);
    ASSERT_TRUE(e.apply(op::Unpublish{{e.blinn, "Specular"}}).applied);
    EXPECT_EQ(e.node(group).findSlot("Highlight"), nullptr);
}

TEST(Groups, PublishAnInnerOutputOntoItsGroup) {
    Glossy e;
    NodeId group = e.group({e.tex, e.multiply, e.blinn});
    ASSERT_TRUE(e.apply(op::Publish{{e.tex, "Alpha"}, "Gloss Map", {}}).applied);
    const Slot* outer = e.node(group).findSlot("Gloss Map");
    ASSERT_NE(outer, nullptr);
    EXPECT_EQ(outer->direction, Direction::Output);
    EXPECT_EQ(outer->type, SlotType::Float);
    e.wire(group, "Gloss Map", e.output, "Alpha");
}

TEST(Groups, AGroupSlotThatIsAPropertyPublishesAtTheTop) {
    Glossy e;
    NodeId group = e.group({e.tex, e.multiply, e.blinn});
    ASSERT_TRUE(e.apply(op::Publish{{e.blinn, "Specular"}, "Highlight", {}}).applied);
    ASSERT_TRUE(e.apply(op::Publish{{group, "Highlight"}, "Highlight Color", {}}).applied);
    bool found = false;
    for (const auto& p : materialProperties(e.doc.graph)) {
        found = found || (p.name == "_HighlightColor" && p.kind == PropertyKind::Color);
    }
    EXPECT_TRUE(found);
}

TEST(Groups, InsertedTransformsBetweenSelectedNodesGoInTheGroup) {
    Editor e;
    NodeId normalMap = e.add("Normal Map"), cube = e.add("Cube Map"), output = e.add("Output");
    NodeId transform = e.wire(normalMap, "Normal", cube, "Direction").created.at(0);
    e.wire(cube, "Color", output, "Emission");
    EditResult grouped = e.apply(op::Group{{normalMap, cube}, "Env"});
    ASSERT_TRUE(grouped.applied);
    EXPECT_EQ(scopeOf(e.doc.graph, transform), grouped.created[0]);
}

TEST(Groups, AWireIntoAGroupAcrossSpacesGetsItsTransformOutside) {
    Editor e;
    NodeId cube = e.add("Cube Map"), normalMap = e.add("Normal Map");
    NodeId group = e.apply(op::Group{{cube}, "Env"}).created.at(0);
    ASSERT_TRUE(e.apply(op::Publish{{cube, "Direction"}, "Direction", {}}).applied);
    EditResult wired = e.wire(normalMap, "Normal", group, "Direction");
    ASSERT_EQ(wired.created.size(), 1u);
    EXPECT_EQ(scopeOf(e.doc.graph, wired.created[0]), kNoNode);
    EXPECT_EQ(*e.node(wired.created[0]).setting("From"), Value(std::string("tangent")));
    EXPECT_EQ(*e.node(wired.created[0]).setting("To"), Value(std::string("world")));
}

TEST(Groups, GenericTypesFloodThroughGroupSlots) {
    Editor e;
    NodeId vector = e.add("Vector 2"), add = e.add("Add"), negate = e.add("Negate");
    e.wire(add, "Out", negate, "In");
    NodeId group = e.apply(op::Group{{add}, "G"}).created.at(0);
    ASSERT_TRUE(e.apply(op::Publish{{add, "A"}, "A", {}}).applied);
    e.wire(vector, "Out", group, "A");
    EXPECT_EQ(e.type(negate, "Out"), SlotType::Vec2);
    EXPECT_EQ(e.type(add, "B"), SlotType::Vec2);
}

TEST(Groups, SelectionsMustBeOneLevel) {
    Glossy e;
    NodeId group = e.group({e.tex, e.multiply});
    EditResult result = e.apply(op::Group{{e.tex, e.blinn}, "Mixed"});
    EXPECT_FALSE(result.applied);
    EXPECT_TRUE(hasCode(result.diagnostics, Code::GroupScope));
    (void)group;
}

}  // namespace
