// The rules of the graph model (thesis §5.3, algorithms 1 and 2), each with the thesis's own
// examples: type compatibility, generic flood fill (fig. 5.4), spaces and inserted
// transforms (fig. 5.3, 8.4), cycles, swizzles.
#include <gtest/gtest.h>

#include "sg_test_util.h"

using namespace loom::sg;
using loom::sg::test::Editor;
using loom::test::describe;

namespace {

// [SECTION] The type compatibility table
TEST(TypeRules, EqualTypesConnect) {
    for (SlotType t :
         {SlotType::Float, SlotType::Vec2, SlotType::Vec3, SlotType::Vec4, SlotType::Mat3,
          SlotType::Mat4, SlotType::Color, SlotType::Int, SlotType::Texture2D, SlotType::Cube}) {
        Compatibility c = compatibility(t, t);
        EXPECT_TRUE(c.allowed) << typeName(t);
        EXPECT_FALSE(c.broadcast) << typeName(t);
    }
}

TEST(TypeRules, FloatBroadcastsIntoEveryVectorAndColor) {
    for (SlotType t : {SlotType::Vec2, SlotType::Vec3, SlotType::Vec4, SlotType::Color}) {
        Compatibility c = compatibility(SlotType::Float, t);
        EXPECT_TRUE(c.allowed && c.broadcast) << typeName(t);
    }
    for (SlotType t :
         {SlotType::Mat3, SlotType::Mat4, SlotType::Int, SlotType::Texture2D, SlotType::Cube}) {
        EXPECT_FALSE(compatibility(SlotType::Float, t).allowed) << typeName(t);
    }
}

TEST(TypeRules, EverythingElseIsRefusedWithAReason) {
    struct Case {
        SlotType from, to;
        const char* mentions;
    };
    for (const Case& c : {Case{SlotType::Vec2, SlotType::Vec3, "Swizzle"},
                          Case{SlotType::Vec4, SlotType::Vec3, "Swizzle"},
                          Case{SlotType::Vec3, SlotType::Float, "Length"},
                          Case{SlotType::Vec3, SlotType::Color, "rgb"},
                          Case{SlotType::Color, SlotType::Vec3, "xyz"},
                          Case{SlotType::Color, SlotType::Vec4, "Combine"},
                          Case{SlotType::Mat3, SlotType::Mat4, "matrices"},
                          Case{SlotType::Int, SlotType::Float, "int"},
                          Case{SlotType::Texture2D, SlotType::Cube, "texture"},
                          Case{SlotType::Float, SlotType::Texture2D, "texture"}}) {
        Compatibility result = compatibility(c.from, c.to);
        EXPECT_FALSE(result.allowed) << typeName(c.from) << " -> " << typeName(c.to);
        EXPECT_NE(std::string(result.reason).find(c.mentions), std::string::npos) << result.reason;
    }
}

TEST(TypeRules, RefusedConnectionSaysWhyAndChangesNothing) {
    Editor e;
    NodeId uv = e.add("UV"), normal = e.add("Normal"), add = e.add("Add");
    e.wire(normal, "Normal", add, "A");
    Document before = e.doc;
    EditResult result = e.connect(uv, "UV", add, "B");
    EXPECT_FALSE(result.applied);
    ASSERT_FALSE(result.diagnostics.empty());
    EXPECT_EQ(result.diagnostics[0].code, Code::TypeMismatch);
    EXPECT_EQ(result.diagnostics[0].node, add);
    EXPECT_EQ(result.diagnostics[0].slot, "B");
    EXPECT_NE(result.diagnostics[0].message.find("vec2"), std::string::npos);
    EXPECT_NE(result.diagnostics[0].message.find("Swizzle"), std::string::npos);
    EXPECT_EQ(e.doc, before);
}

TEST(TypeRules, ConcreteInputsRefuseOtherTypes) {
    Editor e;
    NodeId color = e.add("Color"), uv = e.add("UV"), tex = e.add("Texture 2D");
    EXPECT_FALSE(e.connect(color, "Out", tex, "UV").applied);
    EXPECT_FALSE(e.connect(color, "Out", tex, "Texture").applied);
    EXPECT_TRUE(e.connect(uv, "UV", tex, "UV").applied);
}

// [SECTION] Generic types: flood fill in both directions (thesis algorithm 2, fig. 5.4)
TEST(GenericTypes, Fig54MultiplyTurnsVec3AcrossAChainAndBackOnDisconnect) {
    Editor e;
    NodeId vector = e.add("Vector 3"), multiply = e.add("Multiply"), add = e.add("Add"),
           negate = e.add("Negate"), lerp = e.add("Lerp");
    e.wire(multiply, "Out", add, "A");
    e.wire(add, "Out", negate, "In");
    e.wire(negate, "Out", lerp, "B");
    for (NodeId id : {multiply, add, negate, lerp}) {
        for (const auto& slot : e.node(id).inputs) EXPECT_EQ(slot.type, SlotType::Generic);
    }
    e.wire(vector, "Out", multiply, "A");
    for (NodeId id : {multiply, add, negate, lerp}) {
        for (const auto* list : {&e.node(id).inputs, &e.node(id).outputs}) {
            for (const auto& slot : *list) {
                EXPECT_EQ(slot.type, SlotType::Vec3) << e.node(id).type << "." << slot.name;
            }
        }
    }
    ASSERT_TRUE(e.apply(op::Disconnect{{multiply, "A"}}).applied);
    for (NodeId id : {multiply, add, negate, lerp}) {
        EXPECT_EQ(e.type(id, "Out"), SlotType::Generic) << e.node(id).type;
    }
}

TEST(GenericTypes, AConnectionInTheMiddleFloodsUpstreamAndDownstream) {
    Editor e;
    NodeId color = e.add("Color"), multiply = e.add("Multiply"), add = e.add("Add"),
           negate = e.add("Negate");
    e.wire(multiply, "Out", add, "A");
    e.wire(add, "Out", negate, "In");
    e.wire(color, "Out", add, "B");
    EXPECT_EQ(e.type(multiply, "A"), SlotType::Color);  // upstream, against the wires
    EXPECT_EQ(e.type(negate, "Out"), SlotType::Color);  // downstream
}

TEST(GenericTypes, OnlyGenericSlotsChange) {
    Editor e;
    NodeId normal = e.add("Normal"), dot = e.add("Dot");
    e.wire(normal, "Normal", dot, "A");
    EXPECT_EQ(e.type(dot, "B"), SlotType::Vec3);
    EXPECT_EQ(e.type(dot, "Out"), SlotType::Float);  // declared float: never flooded
}

TEST(GenericTypes, StayResolvedUntilTheLastConcreteConnectionGoes) {
    Editor e;
    NodeId a = e.add("Vector 2"), b = e.add("Vector 2"), add = e.add("Add"), neg = e.add("Negate");
    e.wire(a, "Out", add, "A");
    e.wire(b, "Out", add, "B");
    e.wire(add, "Out", neg, "In");
    ASSERT_TRUE(e.apply(op::Disconnect{{add, "A"}}).applied);
    EXPECT_EQ(e.type(neg, "Out"), SlotType::Vec2);
    ASSERT_TRUE(e.apply(op::Disconnect{{add, "B"}}).applied);
    EXPECT_EQ(e.type(neg, "Out"), SlotType::Generic);
}

TEST(GenericTypes, AFloatBroadcastsAndAVectorWins) {
    Editor e;
    NodeId value = e.add("Value"), vector = e.add("Vector 4"), multiply = e.add("Multiply");
    e.wire(value, "Out", multiply, "A");
    EXPECT_EQ(e.type(multiply, "Out"), SlotType::Float);
    e.wire(vector, "Out", multiply, "B");  // the float spreads over the vec4
    EXPECT_EQ(e.type(multiply, "A"), SlotType::Vec4);
    EXPECT_EQ(e.type(multiply, "Out"), SlotType::Vec4);
}

TEST(GenericTypes, AResolvedChainRefusesAnotherVectorSizeAnywhere) {
    Editor e;
    NodeId v3 = e.add("Vector 3"), v2 = e.add("Vector 2"), add = e.add("Add"),
           neg = e.add("Negate"), length = e.add("Length");
    e.wire(add, "Out", neg, "In");
    e.wire(v3, "Out", add, "A");
    EditResult refused = e.connect(neg, "Out", length, "In");
    EXPECT_TRUE(refused.applied);  // Length is generic too: it becomes vec3
    EXPECT_EQ(e.type(length, "In"), SlotType::Vec3);
    Document before = e.doc;
    EditResult result = e.connect(v2, "Out", add, "B");  // a vec2 into the vec3 chain
    EXPECT_FALSE(result.applied);
    EXPECT_TRUE(hasCode(result.diagnostics, Code::TypeMismatch));
    EXPECT_EQ(e.doc, before);
}

TEST(GenericTypes, AGenericNodeIntoAFloatInputStaysFloat) {
    Editor e;
    NodeId add = e.add("Add"), fresnel = e.add("Fresnel"), v3 = e.add("Vector 3");
    e.wire(add, "Out", fresnel, "Power");
    EXPECT_EQ(e.type(add, "A"), SlotType::Float);
    EditResult result = e.connect(v3, "Out", add, "A");
    EXPECT_FALSE(result.applied);
    EXPECT_TRUE(hasCode(result.diagnostics, Code::TypeMismatch)) << describe(result.diagnostics);
}

TEST(GenericTypes, GenericSlotsRefuseTypesTheyDoNotTake) {
    Editor e;
    NodeId matrix = e.add("Custom GLSL"), normalize = e.add("Normalize"),
           multiply = e.add("Multiply"), tex = e.add("Texture 2D"), negate = e.add("Negate");
    ASSERT_TRUE(e.set(matrix, "Outputs", std::string("M: mat3")).applied);
    ASSERT_TRUE(e.set(matrix, "Code", std::string("{M} = mat3(1.0);")).applied);
    EditResult refused = e.connect(matrix, "M", normalize, "In");
    EXPECT_FALSE(refused.applied);
    EXPECT_TRUE(hasCode(refused.diagnostics, Code::TypeMismatch));
    EXPECT_TRUE(e.connect(matrix, "M", multiply, "A").applied);  // a matrix product
    EXPECT_TRUE(e.connect(tex, "Color", negate, "In").applied);  // colors are vectors
}

// [SECTION] Spaces (thesis §5.3.2, fig. 5.3)
TEST(Spaces, GenericSpacesFloodFillLikeTypes) {
    Editor e;
    NodeId normal = e.add("Normal"), negate = e.add("Negate"), normalize = e.add("Normalize");
    e.wire(negate, "Out", normalize, "In");
    e.wire(normal, "Normal", negate, "In");
    EXPECT_EQ(e.space(negate, "Out"), Space::World);
    EXPECT_EQ(e.space(normalize, "Out"), Space::World);
    ASSERT_TRUE(e.apply(op::Disconnect{{negate, "In"}}).applied);
    EXPECT_EQ(e.space(normalize, "Out"), Space::Generic);
}

TEST(Spaces, ColorsAndScalarsHaveNoSpace) {
    Editor e;
    NodeId normal = e.add("Normal"), dot = e.add("Dot"), add = e.add("Add");
    e.wire(normal, "Normal", dot, "A");
    e.wire(dot, "Out", add, "A");
    EXPECT_EQ(e.space(dot, "B"), Space::World);
    EXPECT_EQ(e.space(add, "Out"), Space::Generic);
}

TEST(Spaces, TwoDifferentSpacesGetATransformBetweenThem) {
    Editor e;
    NodeId position = e.add("Position"), cube = e.add("Cube Map");
    ASSERT_TRUE(e.set(position, "Space", std::string("object")).applied);
    EditResult result = e.wire(position, "Position", cube, "Direction");
    ASSERT_EQ(result.created.size(), 1u);
    const Node& transform = e.node(result.created[0]);
    EXPECT_EQ(transform.type, "Transform");
    EXPECT_EQ(*transform.setting("From"), Value(std::string("object")));
    EXPECT_EQ(*transform.setting("To"), Value(std::string("world")));
    EXPECT_EQ(*transform.setting("Kind"), Value(std::string("point")));  // a position moves
    EXPECT_EQ(e.slot(cube, "Direction").connection->source, (SlotRef{transform.id, "Out"}));
    EXPECT_EQ(transform.findSlot("In")->connection->source, (SlotRef{position, "Position"}));
}

TEST(Spaces, AGenericNodeTakesTheFirstSpaceAndLaterOnesGetTransforms) {
    Editor e;
    NodeId normal = e.add("Normal"), view = e.add("View Direction"), cross = e.add("Cross");
    ASSERT_TRUE(e.set(view, "Space", std::string("view")).applied);
    e.wire(normal, "Normal", cross, "A");
    EXPECT_EQ(e.space(cross, "B"), Space::World);
    EditResult second = e.wire(view, "Direction", cross, "B");
    ASSERT_EQ(second.created.size(), 1u);
    EXPECT_EQ(*e.node(second.created[0]).setting("From"), Value(std::string("view")));
    EXPECT_EQ(*e.node(second.created[0]).setting("To"), Value(std::string("world")));
}

TEST(Spaces, TheSameSpaceConnectsDirectly) {
    Editor e;
    NodeId normal = e.add("Normal"), cube = e.add("Cube Map");
    EditResult result = e.wire(normal, "Normal", cube, "Direction");
    EXPECT_TRUE(result.created.empty());
    EXPECT_EQ(e.count("Transform"), 0);
}

// The thesis's parallax graph (fig. 8.4): view direction in object space, the reflection
// node made tangent by the normal map connected first, the environment map wanting world.
TEST(Spaces, Fig84ParallaxGraphGetsExactlyTwoTransforms) {
    Editor e;
    NodeId heightMap = e.add("Normal Map"), parallax = e.add("Parallax Offset"),
           normalMap = e.add("Normal Map"), texture = e.add("Texture 2D"),
           blinn = e.add("Blinn-Phong"), view = e.add("View Direction"), invert = e.add("Negate"),
           reflect = e.add("Reflect"), env = e.add("Cube Map"), scale = e.add("Color"),
           envScale = e.add("Multiply"), output = e.add("Output");
    ASSERT_TRUE(e.set(view, "Space", std::string("object")).applied);
    e.wire(heightMap, "Alpha", parallax, "Height");
    e.wire(parallax, "Parallax UV", normalMap, "UV");
    e.wire(parallax, "Parallax UV", texture, "UV");
    e.wire(texture, "Color", blinn, "Diffuse");
    e.wire(texture, "Alpha", blinn, "Gloss");
    e.wire(normalMap, "Normal", blinn, "Normal");  // lighting in tangent space: no transform
    e.wire(normalMap, "Normal", reflect, "Normal");
    e.wire(view, "Direction", invert, "In");
    e.wire(invert, "Out", reflect, "In");      // object -> tangent
    e.wire(reflect, "Out", env, "Direction");  // tangent -> world
    e.wire(env, "Color", envScale, "A");
    e.wire(scale, "Out", envScale, "B");
    e.wire(envScale, "Out", output, "Emission");
    e.wire(blinn, "Color", output, "Color");

    std::vector<std::pair<std::string, std::string>> transforms;
    forEachNode(e.doc.graph, [&](const Node& n) {
        if (n.type == "Transform") {
            transforms.push_back({std::get<std::string>(*n.setting("From")),
                                  std::get<std::string>(*n.setting("To"))});
        }
    });
    using Pair = std::pair<std::string, std::string>;
    EXPECT_EQ(transforms, (std::vector<Pair>{{"object", "tangent"}, {"tangent", "world"}}));
    EXPECT_EQ(e.space(reflect, "Out"), Space::Tangent);
    EXPECT_EQ(e.space(invert, "Out"), Space::Object);
    EXPECT_EQ(e.space(blinn, "Light Direction"), Space::Tangent);
    EXPECT_TRUE(validateGraph(e.doc.graph).empty()) << describe(validateGraph(e.doc.graph));
}

TEST(Spaces, DeletingAShownTransformKeepsAForcedDirectConnection) {
    Editor e;
    NodeId normalMap = e.add("Normal Map"), cube = e.add("Cube Map");
    EditResult wired = e.wire(normalMap, "Normal", cube, "Direction");
    ASSERT_EQ(wired.created.size(), 1u);
    NodeId transform = wired.created[0];
    EXPECT_FALSE(e.doc.layout.nodes.at(transform).hidden);  // shown, as in fig. 8.4
    ASSERT_TRUE(e.apply(op::RemoveNodes{{transform}}).applied);
    const Slot& direction = e.slot(cube, "Direction");
    ASSERT_TRUE(direction.connection);
    EXPECT_EQ(direction.connection->source, (SlotRef{normalMap, "Normal"}));
    EXPECT_TRUE(direction.connection->forced);
    EXPECT_EQ(e.count("Transform"), 0);
    EXPECT_TRUE(validateGraph(e.doc.graph).empty());
}

TEST(Spaces, HiddenTransformsAreStillInTheModel) {
    Editor e;
    NodeId normalMap = e.add("Normal Map"), cube = e.add("Cube Map");
    NodeId transform = e.wire(normalMap, "Normal", cube, "Direction").created.at(0);
    NodeLayout hidden = e.doc.layout.nodes.at(transform);
    hidden.hidden = true;
    ASSERT_TRUE(e.apply(op::SetLayout{transform, hidden}).applied);
    CompileGraph compiled = buildCompileGraph(e.doc.graph, e.lib, {cube});
    ASSERT_NE(compiled.find(transform), nullptr);  // the compiler sees it, shown or not
}

TEST(Spaces, AForcedConnectionCarriesNoSpace) {
    Editor e;
    NodeId normalMap = e.add("Normal Map"), negate = e.add("Negate"), cube = e.add("Cube Map");
    EditResult forced = e.connect(normalMap, "Normal", negate, "In", true);
    ASSERT_TRUE(forced.applied);
    EXPECT_EQ(e.space(negate, "Out"), Space::Generic);
    EXPECT_TRUE(e.wire(negate, "Out", cube, "Direction").created.empty());
    EXPECT_EQ(e.space(negate, "In"), Space::World);
}

TEST(Spaces, ATableSaysWhatHappensBetweenTwoSpaces) {
    EXPECT_EQ(spaceRule(Space::World, Space::World), SpaceRule::Same);
    EXPECT_EQ(spaceRule(Space::Generic, Space::Tangent), SpaceRule::TakeTarget);
    EXPECT_EQ(spaceRule(Space::Object, Space::Generic), SpaceRule::TakeSource);
    EXPECT_EQ(spaceRule(Space::Object, Space::Tangent), SpaceRule::InsertTransform);
    EXPECT_EQ(spaceRule(Space::View, Space::World), SpaceRule::InsertTransform);
}

TEST(Spaces, EveryPairOfSpacesHasAConversion) {
    for (Space from : {Space::Object, Space::World, Space::Tangent, Space::View}) {
        for (Space to : {Space::Object, Space::World, Space::Tangent, Space::View}) {
            for (VectorKind kind : {VectorKind::Direction, VectorKind::Point, VectorKind::Normal}) {
                SpaceConversion c = spaceConversion(from, to, kind);
                EXPECT_NE(c.glsl.find("{In}"), std::string::npos);
                EXPECT_EQ(from == to, c.glsl == "{In}") << spaceName(from) << spaceName(to);
            }
        }
    }
}

// [SECTION] Cycles (thesis algorithm 1)
TEST(Cycles, AConnectionThatClosesACycleIsRefused) {
    Editor e;
    NodeId a = e.add("Add"), b = e.add("Multiply"), c = e.add("Negate");
    e.wire(a, "Out", b, "A");
    e.wire(b, "Out", c, "In");
    Document before = e.doc;
    EditResult result = e.connect(c, "Out", a, "B");
    EXPECT_FALSE(result.applied);
    EXPECT_TRUE(hasCode(result.diagnostics, Code::Cycle)) << describe(result.diagnostics);
    EXPECT_EQ(e.doc, before);
}

TEST(Cycles, ANodeCannotReadItself) {
    Editor e;
    NodeId a = e.add("Add");
    EditResult result = e.connect(a, "Out", a, "A");
    EXPECT_FALSE(result.applied);
    EXPECT_TRUE(hasCode(result.diagnostics, Code::Cycle));
}

TEST(Cycles, ACycleThroughAGroupIsSeen) {
    Editor e;
    NodeId a = e.add("Add"), b = e.add("Negate"), c = e.add("Normalize");
    e.wire(a, "Out", b, "In");
    e.wire(b, "Out", c, "In");
    EditResult grouped = e.apply(op::Group{{a, b}, "Pair"});
    ASSERT_TRUE(grouped.applied);
    NodeId group = grouped.created[0];
    // Wire c back into a (inside the group) through a new group input: publish a's B.
    ASSERT_TRUE(e.apply(op::Publish{{a, "B"}, "B", {}}).applied);
    EditResult closing = e.connect(c, "Out", group, "B");
    EXPECT_FALSE(closing.applied);
    EXPECT_TRUE(hasCode(closing.diagnostics, Code::Cycle)) << describe(closing.diagnostics);
}

TEST(Cycles, ParallelPathsAreNotCycles) {
    Editor e;
    NodeId v = e.add("Value"), a = e.add("Add"), b = e.add("Multiply"), c = e.add("Add");
    e.wire(v, "Out", a, "A");
    e.wire(v, "Out", b, "A");
    e.wire(a, "Out", c, "A");
    e.wire(b, "Out", c, "B");
    EXPECT_TRUE(validateGraph(e.doc.graph).empty());
}

// [SECTION] Swizzles change dimension explicitly (thesis §4.3)
TEST(Swizzle, TheMaskSetsTheOutputType) {
    Editor e;
    NodeId s = e.add("Swizzle");
    struct Case {
        const char* mask;
        SlotType type;
    };
    for (const Case& c : {Case{"x", SlotType::Float}, Case{"xy", SlotType::Vec2},
                          Case{"zyx", SlotType::Vec3}, Case{"rgb", SlotType::Color},
                          Case{"xxxx", SlotType::Vec4}, Case{"rgba", SlotType::Vec4}}) {
        ASSERT_TRUE(e.set(s, "Mask", std::string(c.mask)).applied) << c.mask;
        EXPECT_EQ(e.type(s, "Out"), c.type) << c.mask;
    }
    for (const char* bad : {"", "xyzwx", "xq", "xr"}) {
        EditResult result = e.set(s, "Mask", std::string(bad));
        EXPECT_FALSE(result.applied) << bad;
        EXPECT_TRUE(hasCode(result.diagnostics, Code::SettingBadValue)) << bad;
    }
}

TEST(Swizzle, ChangesAVec3IntoAVec2ForAUv) {
    Editor e;
    NodeId position = e.add("Position"), swizzle = e.add("Swizzle"), tex = e.add("Texture 2D");
    ASSERT_TRUE(e.set(swizzle, "Mask", std::string("xz")).applied);
    e.wire(position, "Position", swizzle, "In");
    EXPECT_TRUE(e.connect(swizzle, "Out", tex, "UV").applied);
    EXPECT_FALSE(e.connect(position, "Position", tex, "UV").applied);
}

TEST(Swizzle, AMaskPastTheInputsSizeIsRefused) {
    Editor e;
    NodeId uv = e.add("UV"), swizzle = e.add("Swizzle");
    ASSERT_TRUE(e.set(swizzle, "Mask", std::string("xyz")).applied);
    EditResult result = e.connect(uv, "UV", swizzle, "In");
    EXPECT_FALSE(result.applied);
    EXPECT_TRUE(hasCode(result.diagnostics, Code::SwizzleMask)) << describe(result.diagnostics);
    ASSERT_TRUE(e.set(swizzle, "Mask", std::string("yx")).applied);
    EXPECT_TRUE(e.connect(uv, "UV", swizzle, "In").applied);
    EXPECT_FALSE(e.set(swizzle, "Mask", std::string("xyz")).applied);  // now it would break
}

TEST(Swizzle, ChangingTheMaskRefusesWhenAReaderWouldBreak) {
    Editor e;
    NodeId normal = e.add("Normal"), swizzle = e.add("Swizzle"), cube = e.add("Cube Map");
    e.wire(normal, "Normal", swizzle, "In");
    e.wire(swizzle, "Out", cube, "Direction");
    Document before = e.doc;
    EditResult result = e.set(swizzle, "Mask", std::string("xy"));
    EXPECT_FALSE(result.applied);
    EXPECT_TRUE(hasCode(result.diagnostics, Code::TypeMismatch));
    EXPECT_EQ(e.doc, before);
}

TEST(Swizzle, DoesNotCarryASpace) {
    Editor e;
    NodeId normalMap = e.add("Normal Map"), swizzle = e.add("Swizzle"), cube = e.add("Cube Map");
    ASSERT_TRUE(e.set(swizzle, "Mask", std::string("zyx")).applied);
    e.wire(normalMap, "Normal", swizzle, "In");
    EXPECT_TRUE(e.wire(swizzle, "Out", cube, "Direction").created.empty());
}

}  // namespace
