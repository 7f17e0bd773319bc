// The compile graph: groups expanded, conversions materialised as nodes, unused nodes
// pruned, sources before readers; the user's graph untouched. And material properties.
#include <gtest/gtest.h>

#include "sg_test_util.h"

using namespace loom::sg;
using loom::sg::test::Editor;
using loom::test::describe;

namespace {

const CompileInput& inputOf(const CompileNode& node, const std::string& name) {
    for (const auto& in : node.inputs) {
        if (in.name == name) return in;
    }
    static const CompileInput none;
    ADD_FAILURE() << node.type << " has no input " << name;
    return none;
}

struct Lit : Editor {
    NodeId tex = add("Texture 2D"), normalMap = add("Normal Map"), blinn = add("Blinn-Phong"),
           unused = add("Sin"), output = add("Output");
    Lit() {
        wire(tex, "Color", blinn, "Diffuse");
        wire(normalMap, "Normal", blinn, "Normal");
        wire(blinn, "Color", output, "Color");
    }
};

TEST(CompileGraph, KeepsOnlyWhatReachesTheOutputSourcesFirst) {
    Lit e;
    CompileGraph compiled = buildCompileGraph(e.doc.graph, e.lib);
    EXPECT_FALSE(hasErrors(compiled.diagnostics)) << describe(compiled.diagnostics);
    EXPECT_EQ(compiled.find(e.unused), nullptr);
    ASSERT_GE(compiled.root, 0);
    EXPECT_EQ(compiled.nodes[compiled.root].id, e.output);
    EXPECT_EQ(compiled.root, static_cast<int>(compiled.nodes.size()) - 1);
    for (size_t i = 0; i < compiled.nodes.size(); ++i) {
        for (const auto& in : compiled.nodes[i].inputs) EXPECT_LT(in.source, static_cast<int>(i));
    }
}

TEST(CompileGraph, NeverChangesTheUsersGraph) {
    Lit e;
    NodeId group = e.apply(op::Group{{e.tex, e.blinn}, "G"}).created.at(0);
    Document before = e.doc;
    CompileGraph compiled = buildCompileGraph(e.doc.graph, e.lib);
    EXPECT_EQ(e.doc, before);
    for (const auto& node : compiled.nodes) EXPECT_NE(node.type, "Group");
    EXPECT_EQ(compiled.find(e.blinn)->groups, (std::vector<NodeId>{group}));
}

// Blinn-Phong lights in the space of its normal (thesis §8.1): with a tangent-space normal,
// its default light and view directions are converted to tangent space.
TEST(CompileGraph, BuiltInDefaultsAreConvertedToTheNodesSpace) {
    Lit e;
    CompileGraph compiled = buildCompileGraph(e.doc.graph, e.lib);
    const CompileNode* blinn = compiled.find(e.blinn);
    ASSERT_NE(blinn, nullptr);
    // The light and view directions exist in tangent space as built-ins: rotated per vertex
    // and normalised per fragment (thesis §8.1), so no Transform node is needed.
    EXPECT_EQ(inputOf(*blinn, "Light Direction").binding, "$tangentLightDirection");
    EXPECT_EQ(inputOf(*blinn, "View Direction").binding, "$tangentViewDirection");
    for (const char* name : {"Light Direction", "View Direction"}) {
        EXPECT_EQ(inputOf(*blinn, name).source, -1) << name;
        EXPECT_EQ(inputOf(*blinn, name).space, Space::Tangent) << name;
    }
    for (const auto& node : compiled.nodes) EXPECT_NE(node.origin, NodeOrigin::Transform);
    EXPECT_EQ(inputOf(*blinn, "Attenuation").binding, "$lightAttenuation");
}

TEST(CompileGraph, WithNothingConnectedDefaultsStayInTheirOwnSpace) {
    Editor e;
    NodeId blinn = e.add("Blinn-Phong"), output = e.add("Output");
    e.wire(blinn, "Color", output, "Color");
    CompileGraph compiled = buildCompileGraph(e.doc.graph, e.lib);
    const CompileNode* node = compiled.find(blinn);
    for (const char* name : {"Normal", "Light Direction", "View Direction"}) {
        EXPECT_EQ(inputOf(*node, name).source, -1) << name;
        EXPECT_EQ(inputOf(*node, name).space, Space::World) << name;
    }
    EXPECT_EQ(compiled.nodes.size(), 2u);
}

TEST(CompileGraph, AUnitVectorIsNormalisedWhereItIsWanted) {
    Editor e;
    NodeId position = e.add("Position"), reflect = e.add("Reflect"), cube = e.add("Cube Map"),
           output = e.add("Output");
    e.wire(position, "Position", reflect, "Normal");  // a position is not unit length
    e.wire(reflect, "Out", cube, "Direction");
    e.wire(cube, "Color", output, "Emission");
    CompileGraph compiled = buildCompileGraph(e.doc.graph, e.lib);
    const CompileInput& normal = inputOf(*compiled.find(reflect), "Normal");
    ASSERT_GE(normal.source, 0);
    EXPECT_EQ(compiled.nodes[normal.source].origin, NodeOrigin::Normalize);
    EXPECT_EQ(compiled.nodes[compiled.nodes[normal.source].inputs[0].source].id, position);
}

TEST(CompileGraph, FloatsBroadcastAndUnresolvedGenericsAreFloats) {
    Editor e;
    NodeId value = e.add("Value"), multiply = e.add("Multiply"), add = e.add("Add"),
           output = e.add("Output");
    e.wire(value, "Out", multiply, "A");
    e.wire(multiply, "Out", output, "Color");
    e.wire(add, "Out", output, "Alpha");
    CompileGraph compiled = buildCompileGraph(e.doc.graph, e.lib);
    const CompileInput& a = inputOf(*compiled.find(multiply), "A");
    EXPECT_EQ(a.type, SlotType::Color);
    EXPECT_TRUE(a.broadcast);
    EXPECT_EQ(inputOf(*compiled.find(multiply), "B").value, Value(1.0));
    EXPECT_EQ(inputOf(*compiled.find(add), "A").type, SlotType::Float);
}

TEST(CompileGraph, PublishedInputsNameTheirProperty) {
    Editor e;
    NodeId color = e.add("Color"), output = e.add("Output");
    e.wire(color, "Out", output, "Color");
    ASSERT_TRUE(e.apply(op::Publish{{color, "Color"}, "Main Color", {}}).applied);
    CompileGraph compiled = buildCompileGraph(e.doc.graph, e.lib);
    const CompileInput& in = inputOf(*compiled.find(color), "Color");
    EXPECT_TRUE(in.published);
    EXPECT_EQ(in.property, "_MainColor");
}

TEST(CompileGraph, PreviewsAnyNodesSubgraph) {
    Lit e;
    CompileGraph preview = buildCompileGraph(e.doc.graph, e.lib, {e.tex});
    // The node's subgraph, and the Output node for what its Vertex Position reads (nothing
    // here): none of what feeds its Color.
    ASSERT_EQ(preview.nodes.size(), 2u);
    EXPECT_EQ(preview.nodes[preview.root].id, e.tex);
    ASSERT_GE(preview.output, 0);
    EXPECT_EQ(preview.nodes[preview.output].type, "Output");
}

TEST(CompileGraph, NeedsOneOutput) {
    Editor e;
    e.add("Sin");
    EXPECT_TRUE(hasCode(buildCompileGraph(e.doc.graph, e.lib).diagnostics, Code::NoOutput));
    NodeId first = e.add("Output");
    e.add("Output");
    CompileGraph compiled = buildCompileGraph(e.doc.graph, e.lib);
    EXPECT_TRUE(hasCode(compiled.diagnostics, Code::SeveralOutputs));
    EXPECT_EQ(compiled.nodes[compiled.root].id, first);
}

TEST(CompileGraph, CustomCodeNamingNoPortIsReportedOnTheNode) {
    Editor e;
    NodeId custom = e.add("Custom GLSL"), output = e.add("Output");
    ASSERT_TRUE(e.set(custom, "Code", std::string("{Out} = {Missing};")).applied);
    ASSERT_TRUE(e.set(custom, "Outputs", std::string("Out: color")).applied);
    e.wire(custom, "Out", output, "Color");
    CompileGraph compiled = buildCompileGraph(e.doc.graph, e.lib);
    ASSERT_TRUE(hasCode(compiled.diagnostics, Code::LibraryBadPlaceholder));
    EXPECT_EQ(compiled.diagnostics.back().node, custom);
}

TEST(CompileGraph, CustomStageSettingIsTheNodesStage) {
    Editor e;
    NodeId custom = e.add("Custom GLSL"), output = e.add("Output");
    ASSERT_TRUE(e.set(custom, "Stage", std::string("fragment")).applied);
    ASSERT_TRUE(e.set(custom, "Outputs", std::string("Out: color")).applied);
    e.wire(custom, "Out", output, "Color");
    EXPECT_EQ(buildCompileGraph(e.doc.graph, e.lib).find(custom)->stage, Stage::Fragment);
}

TEST(CompileGraph, ValuesFitTheResolvedType) {
    Editor e;
    NodeId add = e.add("Add"), uv = e.add("UV"), tex = e.add("Texture 2D"),
           output = e.add("Output");
    ASSERT_TRUE(e.apply(op::SetValue{{add, "B"}, std::vector<double>{1, 2, 3}}).applied);
    e.wire(uv, "UV", add, "A");
    e.wire(add, "Out", tex, "UV");
    e.wire(tex, "Color", output, "Color");
    CompileGraph compiled = buildCompileGraph(e.doc.graph, e.lib);
    EXPECT_EQ(inputOf(*compiled.find(add), "B").value, Value(std::vector<double>{1, 2}));
}

// [SECTION] Material properties (thesis §5.3: published top-level slots)
TEST(Properties, EveryKindWithDisplayNamesAndRanges) {
    Editor e;
    NodeId value = e.add("Value"), range = e.add("Value"), color = e.add("Color"),
           vector = e.add("Vector 3"), tex = e.add("Texture 2D"), cube = e.add("Cube Map"),
           add = e.add("Add"), v2 = e.add("Vector 2");
    e.wire(v2, "Out", add, "A");
    auto publish = [&](NodeId node, const char* slot, const char* name,
                       std::optional<Range> r = {}) {
        EditResult result = e.apply(op::Publish{{node, slot}, name, r});
        EXPECT_TRUE(result.applied) << name << describe(result.diagnostics);
    };
    publish(value, "Value", "Strength");
    publish(range, "Value", "Parallax", Range{0, 0.06});
    publish(color, "Color", "Main Color");
    publish(vector, "X", "Offset X");
    publish(tex, "Texture", "Base (RGB)");
    publish(cube, "Cube", "Environment");
    publish(add, "B", "Bias");
    auto properties = materialProperties(e.doc.graph);
    ASSERT_EQ(properties.size(), 7u);
    std::vector<std::pair<std::string, PropertyKind>> got;
    for (const auto& p : properties) got.push_back({p.name, p.kind});
    using P = std::pair<std::string, PropertyKind>;
    EXPECT_EQ(got, (std::vector<P>{{"_Strength", PropertyKind::Float},
                                   {"_Parallax", PropertyKind::Range},
                                   {"_MainColor", PropertyKind::Color},
                                   {"_OffsetX", PropertyKind::Float},
                                   {"_BaseRGB", PropertyKind::Texture},
                                   {"_Environment", PropertyKind::Cube},
                                   {"_Bias", PropertyKind::Vector}}));
    EXPECT_EQ(properties[1].range, (Range{0, 0.06}));
    EXPECT_EQ(properties[4].displayName, "Base (RGB)");
    EXPECT_EQ(properties[4].value, Value(std::string("white")));
    EXPECT_EQ(properties[6].value, Value(std::vector<double>{0, 0}));  // fitted to a vec2
}

TEST(Properties, NamesAreUnique) {
    Editor e;
    NodeId a = e.add("Value"), b = e.add("Value");
    ASSERT_TRUE(e.apply(op::Publish{{a, "Value"}, "Gloss", {}}).applied);
    ASSERT_TRUE(e.apply(op::Publish{{b, "Value"}, "Gloss", {}}).applied);
    auto properties = materialProperties(e.doc.graph);
    ASSERT_EQ(properties.size(), 2u);
    EXPECT_EQ(properties[0].name, "_Gloss");
    EXPECT_EQ(properties[1].name, "_Gloss2");
}

}  // namespace
