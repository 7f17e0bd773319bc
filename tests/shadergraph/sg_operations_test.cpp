// Every edit is an operation with an inverse: apply then inverse gives an identical document,
// and the inverse's inverse redoes the edit. A refused operation changes nothing.
#include <gtest/gtest.h>

#include <cmath>

#include "sg_test_util.h"

using namespace loom::sg;
using loom::sg::test::Editor;
using loom::test::describe;

namespace {

// Applies `operation`, undoes it, redoes it, and checks the document at each step. Leaves the
// document as the operation made it.
void roundTrip(Editor& e, const Operation& operation) {
    Document before = e.doc;
    EditResult done = e.apply(operation);
    ASSERT_TRUE(done.applied) << describe(operation) << "\n" << describe(done.diagnostics);
    Document after = e.doc;
    EXPECT_TRUE(invariantViolations(after).empty());
    EditResult undone = e.apply(done.inverse);
    ASSERT_TRUE(undone.applied) << describe(done.inverse) << "\n" << describe(undone.diagnostics);
    EXPECT_EQ(e.doc, before) << "undo of " << describe(operation);
    EditResult redone = e.apply(undone.inverse);
    ASSERT_TRUE(redone.applied) << describe(redone.diagnostics);
    EXPECT_EQ(e.doc, after) << "redo of " << describe(operation);
}

void refused(Editor& e, const Operation& operation, Code code) {
    Document before = e.doc;
    EditResult result = e.apply(operation);
    EXPECT_FALSE(result.applied) << describe(operation);
    EXPECT_TRUE(hasCode(result.diagnostics, code))
        << describe(operation) << " wanted " << codeName(code) << "\n"
        << describe(result.diagnostics);
    EXPECT_EQ(e.doc, before) << describe(operation);
}

// A small graph to edit: Texture 2D -> Multiply <- Color, Multiply -> Output.
struct Sample : Editor {
    NodeId tex = add("Texture 2D", kNoNode, {0, 0});
    NodeId color = add("Color", kNoNode, {0, 100});
    NodeId multiply = add("Multiply", kNoNode, {200, 50});
    NodeId output = add("Output", kNoNode, {400, 50});
    Sample() {
        wire(tex, "Color", multiply, "A");
        wire(color, "Out", multiply, "B");
        wire(multiply, "Out", output, "Color");
    }
};

TEST(Operations, AddNodeAndItsInverse) {
    Sample e;
    NodeId next = e.doc.graph.nextId;
    roundTrip(e, makeAddNode(e.lib, "Fresnel", kNoNode, {10, 20}));
    EXPECT_EQ(e.doc.graph.nextId, next + 1);
    EditResult again = e.apply(makeAddNode(e.lib, "Fresnel"));
    EXPECT_EQ(again.created.at(0), next + 1);  // ids are never reused while editing
}

TEST(Operations, UndoingAnAddGivesTheIdBack) {
    Sample e;
    Document before = e.doc;
    EditResult added = e.apply(makeAddNode(e.lib, "Sin"));
    ASSERT_TRUE(e.apply(added.inverse).applied);
    EXPECT_EQ(e.doc.graph.nextId, before.graph.nextId);
}

TEST(Operations, RemoveNodesAndItsInverseRestoreEveryWire) {
    Sample one, two, all;
    roundTrip(one, op::RemoveNodes{{one.multiply}});
    roundTrip(two, op::RemoveNodes{{two.tex, two.multiply}});
    roundTrip(all, op::RemoveNodes{{all.tex, all.color, all.multiply, all.output}});
    EXPECT_TRUE(all.doc.graph.nodes.empty());
}

TEST(Operations, RemovingANodeDisconnectsItsReaders) {
    Sample e;
    ASSERT_TRUE(e.apply(op::RemoveNodes{{e.multiply}}).applied);
    EXPECT_FALSE(e.slot(e.output, "Color").connection);
}

TEST(Operations, ConnectDisconnectAndTheirInverses) {
    Sample e;
    NodeId value = e.add("Value");
    roundTrip(e, op::Connect{{value, "Out"}, {e.multiply, "B"}});  // replaces the Color
    roundTrip(e, op::Disconnect{{e.multiply, "A"}});
    roundTrip(e, op::Connect{{e.tex, "Alpha"}, {e.output, "Alpha"}});
}

TEST(Operations, ConnectThatInsertsATransformAndItsInverse) {
    Editor e;
    NodeId normalMap = e.add("Normal Map"), cube = e.add("Cube Map");
    roundTrip(e, op::Connect{{normalMap, "Normal"}, {cube, "Direction"}});
    EXPECT_EQ(e.count("Transform"), 1);
}

TEST(Operations, SetValueAndItsInverse) {
    Sample e;
    roundTrip(e, op::SetValue{{e.color, "Color"}, std::vector<double>{0.2, 0.4, 0.6}});
    roundTrip(e, op::SetValue{{e.tex, "Texture"}, std::string("../textures/brick.png")});
    roundTrip(e, op::SetValue{{e.output, "Alpha"}, 0.5});
}

TEST(Operations, SetSettingAndItsInverseRestoreDroppedSlots) {
    Editor e;
    NodeId custom = e.add("Custom GLSL");
    ASSERT_TRUE(e.set(custom, "Inputs", std::string("In: vec3, Scale: float = 2")).applied);
    ASSERT_TRUE(e.apply(op::SetValue{{custom, "Scale"}, 7.0}).applied);
    roundTrip(e, op::SetSetting{custom, "Inputs", std::string("In: vec3")});
    EXPECT_EQ(e.node(custom).findSlot("Scale"), nullptr);
    NodeId view = e.add("View Direction");
    roundTrip(e, op::SetSetting{view, "Space", std::string("tangent")});
}

TEST(Operations, EditorOnlyEditsAndTheirInverses) {
    Sample e;
    roundTrip(e, op::Move{e.tex, {-50, 75}});
    roundTrip(e, op::SetLayout{e.multiply, {{1, 2}, WindowMode::Maximized, false}});
    roundTrip(e, op::Rename{e.multiply, "Tint"});
}

// Any node can be forced to a stage (per-vertex or per-pixel lighting), and given back.
TEST(Operations, SetStageAndItsInverse) {
    Sample e;
    roundTrip(e, op::SetStage{e.multiply, Stage::Vertex});
    EXPECT_EQ(e.node(e.multiply).stage, Stage::Vertex);
    roundTrip(e, op::SetStage{e.multiply, Stage::Fragment});
    roundTrip(e, op::SetStage{e.multiply, Stage::Either});
    EXPECT_EQ(e.node(e.multiply).stage, Stage::Either);
}

TEST(Operations, SetStageRefusesMissingNodesAndGroups) {
    Sample e;
    NodeId group = e.apply(op::Group{{e.color, e.multiply}, "G"}).created.at(0);
    refused(e, op::SetStage{999, Stage::Vertex}, Code::NodeNotFound);
    refused(e, op::SetStage{group, Stage::Fragment}, Code::NodeBadStage);
    ASSERT_TRUE(e.apply(op::SetStage{e.multiply, Stage::Fragment}).applied);  // inside a group
}

// Grouping moves nodes whole, so an override survives a group and ungroup, and a copy of a
// node (undoing its removal) has it too.
TEST(Operations, StagesSurviveGroupingAndRemoval) {
    Sample e;
    ASSERT_TRUE(e.apply(op::SetStage{e.color, Stage::Vertex}).applied);
    NodeId group = e.apply(op::Group{{e.color, e.multiply}, "G"}).created.at(0);
    EXPECT_EQ(e.node(e.color).stage, Stage::Vertex);
    EXPECT_EQ(e.node(group).stage, Stage::Either);
    ASSERT_TRUE(e.apply(op::Ungroup{group}).applied);
    EXPECT_EQ(e.node(e.color).stage, Stage::Vertex);
    EditResult removed = e.apply(op::RemoveNodes{{e.color}});
    ASSERT_TRUE(removed.applied);
    ASSERT_TRUE(e.apply(removed.inverse).applied);
    EXPECT_EQ(e.node(e.color).stage, Stage::Vertex);
}

TEST(Operations, GroupUngroupPublishAndTheirInverses) {
    Sample e;
    roundTrip(e, op::Publish{{e.color, "Color"}, "Tint Color", {}});
    roundTrip(e, op::Group{{e.tex, e.color, e.multiply}, "Tinted"});
    NodeId group = e.doc.graph.nextId - 1;
    ASSERT_TRUE(e.node(group).isGroup());
    roundTrip(e, op::Publish{{e.tex, "Texture"}, "Main Texture", {}});  // onto the group
    roundTrip(e, op::Unpublish{{e.tex, "Texture"}});
    roundTrip(e, op::Ungroup{group});
    roundTrip(e, op::Unpublish{{e.color, "Color"}});
}

TEST(Operations, ABatchIsOneStepAndAllOrNothing) {
    Sample e;
    NodeId value = e.add("Value");
    roundTrip(e, op::Batch{{op::Connect{{value, "Out"}, {e.output, "Alpha"}},
                            op::SetValue{{value, "Value"}, 0.25}, op::Move{value, {9, 9}}}});
    refused(e,
            op::Batch{{op::SetValue{{value, "Value"}, 0.75},
                       op::Connect{{e.output, "Color"}, {value, "Value"}}}},
            Code::ConnectionDirection);
}

TEST(Operations, RefusedOperationsChangeNothing) {
    Sample e;
    NodeId nan = e.add("Value");
    refused(e, op::RemoveNodes{{999}}, Code::NodeNotFound);
    refused(e, op::Connect{{e.tex, "Nope"}, {e.output, "Color"}}, Code::SlotNotFound);
    refused(e, op::Connect{{e.tex, "Color"}, {e.output, "Nope"}}, Code::SlotNotFound);
    refused(e, op::Connect{{e.output, "Color"}, {e.tex, "UV"}}, Code::ConnectionDirection);
    refused(e, op::Connect{{e.tex, "Color"}, {e.multiply, "Out"}}, Code::ConnectionDirection);
    refused(e, op::SetValue{{e.color, "Color"}, std::vector<double>{1, 2}}, Code::ValueBadShape);
    refused(e, op::SetValue{{nan, "Value"}, std::nan("")}, Code::ValueOutOfRange);
    refused(e, op::SetValue{{nan, "Value"}, 1e300}, Code::ValueOutOfRange);
    refused(e, op::SetValue{{e.tex, "Texture"}, 1.0}, Code::ValueBadShape);
    refused(e, op::SetValue{{e.tex, "Texture"}, std::string("/etc/passwd")}, Code::PathAbsolute);
    refused(e, op::SetValue{{e.tex, "Color"}, 1.0}, Code::SlotNotFound);
    refused(e, op::SetSetting{e.tex, "Nope", std::string("x")}, Code::SettingUnknown);
    refused(e, op::SetSetting{e.output, "Blend", std::string("sideways")}, Code::SettingBadValue);
    refused(e, op::SetSetting{e.output, "Depth Write", std::string("yes")}, Code::SettingBadValue);
    refused(e, op::Publish{{e.multiply, "A"}, "A", {}}, Code::PublishConnected);
    refused(e, op::Publish{{e.multiply, "Out"}, "Out", {}}, Code::PublishOutput);
    refused(e, op::Publish{{e.color, "Color"}, "C", Range{1, 0}}, Code::ValueOutOfRange);
    refused(e, op::Unpublish{{e.color, "Color"}}, Code::PublishNot);
    refused(e, op::Group{{}, "G"}, Code::GroupEmpty);
    refused(e, op::Group{{e.tex, 999}, "G"}, Code::NodeNotFound);
    refused(e, op::Ungroup{e.tex}, Code::NotAGroup);
    refused(e, op::AddNode{kNoNode, makeNode(e.lib, "No Such Node"), {}, {}},
            Code::NodeUnknownType);
    refused(e, op::AddNode{e.tex, makeNode(e.lib, "Sin"), {}, {}}, Code::NotAGroup);
    refused(e, op::Move{e.tex, {INFINITY, 0}}, Code::ValueOutOfRange);
    refused(e, op::Move{999, {0, 0}}, Code::NodeNotFound);
    Node duplicate = makeNode(e.lib, "Sin");
    duplicate.id = e.tex;
    refused(e, op::AddNode{kNoNode, duplicate, {}, {}}, Code::NodeDuplicateId);
}

TEST(Operations, PublishedInputsRefuseWires) {
    Sample e;
    NodeId value = e.add("Value");
    ASSERT_TRUE(e.apply(op::Publish{{value, "Value"}, "Strength", Range{0, 2}}).applied);
    NodeId sin = e.add("Sin");
    refused(e, op::Connect{{sin, "Out"}, {value, "Value"}}, Code::PublishConnected);
}

TEST(Operations, PublishingAGenericSlotNeedsATypeFirst) {
    Editor e;
    NodeId add = e.add("Add");
    refused(e, op::Publish{{add, "A"}, "A", {}}, Code::PublishType);
}

TEST(Operations, GroupsNestAtMost32Deep) {
    Editor e;
    NodeId inner = e.add("Sin");
    for (int i = 0; i < 32; ++i) {
        EditResult grouped = e.apply(op::Group{{inner}, "G"});
        ASSERT_TRUE(grouped.applied) << i;
        inner = grouped.created.at(0);
    }
    refused(e, op::Group{{inner}, "G"}, Code::LimitDepth);
}

TEST(Operations, DescribeNamesTheEdit) {
    EXPECT_EQ(describe(op::Connect{{3, "Out"}, {5, "A"}}), "Connect 3.Out -> 5.A");
    EXPECT_EQ(describe(op::SetValue{{2, "Value"}, 0.5}), "Set 2.Value to 0.5");
    EXPECT_EQ(describe(op::SetStage{4, Stage::Vertex}), "Set stage of 4 to vertex");
}

}  // namespace
