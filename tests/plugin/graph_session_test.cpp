// The graph editor's document and widget: undo / redo give back identical documents, changes
// are classified for the host (recompile, set a uniform, nothing), the clipboard round-trips
// between sessions as one undo step; and the ImGui widget, driven headless with synthetic
// mouse and keyboard input, turns drags, clicks and keys into the right operations.
#include <gtest/gtest.h>

#include <imgui.h>
#include <imgui_internal.h>  // the open popups, to click a menu item

#include <plugin/graph_editor.h>
#include <plugin/graph_session.h>

#include "../shadergraph/sg_test_util.h"

namespace loom::plugin {
namespace {

using sg::test::dump;
using sg::test::library;
using Change = GraphSession::Change;

sg::MaterialAsset emptyAsset() {
    return {};
}

// Adds a node through the session and returns its id.
sg::NodeId add(GraphSession& session, const std::string& type, sg::Vec2 at = {},
               sg::NodeId parent = sg::kNoNode) {
    sg::EditResult result = session.apply(sg::makeAddNode(library(), type, parent, at));
    EXPECT_TRUE(result.applied) << type << "\n" << sg::test::describe(result.diagnostics);
    return result.created.empty() ? sg::kNoNode : result.created.front();
}

void wire(GraphSession& session, sg::NodeId from, const std::string& out, sg::NodeId to,
          const std::string& in) {
    sg::EditResult result = session.apply(sg::op::Connect{{from, out}, {to, in}});
    EXPECT_TRUE(result.applied) << sg::test::describe(result.diagnostics);
}

const sg::Slot& slotOf(const GraphSession& session, sg::NodeId node, const std::string& name) {
    const sg::Node* found = sg::findNode(session.document().graph, node);
    static const sg::Slot none;
    const sg::Slot* slot = found ? found->findSlot(name) : nullptr;
    EXPECT_NE(slot, nullptr) << node << "." << name;
    return slot ? *slot : none;
}

std::optional<sg::SlotRef> sourceOf(const GraphSession& session, sg::NodeId node,
                                    const std::string& input) {
    const sg::Slot& slot = slotOf(session, node, input);
    if (!slot.connection) return std::nullopt;
    return slot.connection->source;
}

// [SECTION] Undo and redo
TEST(GraphSession, UndoAndRedoGiveIdenticalDocuments) {
    GraphSession session(library(), emptyAsset());
    std::vector<sg::Document> states{session.document()};
    auto record = [&] { states.push_back(session.document()); };
    sg::NodeId color = add(session, "Color", {0, 0});
    record();
    sg::NodeId multiply = add(session, "Multiply", {200, 0});
    record();
    sg::NodeId output = add(session, "Output", {400, 0});
    record();
    wire(session, color, "Out", multiply, "A");
    record();
    wire(session, multiply, "Out", output, "Color");
    record();
    ASSERT_TRUE(session.apply(sg::op::SetValue{{multiply, "B"}, 0.5}).applied);
    record();
    ASSERT_TRUE(session.apply(sg::op::Publish{{color, "Color"}, "Tint", std::nullopt}).applied);
    record();
    ASSERT_TRUE(session.apply(sg::op::Group{{color, multiply}, "Tinted"}).applied);
    record();
    ASSERT_TRUE(session.apply(sg::op::Move{output, {420, 30}}).applied);
    record();

    for (size_t i = states.size() - 1; i > 0; --i) {
        ASSERT_TRUE(session.undo()) << i;
        EXPECT_EQ(session.document(), states[i - 1]) << "undo to state " << i - 1 << "\n"
                                                     << dump(session.document());
    }
    EXPECT_FALSE(session.undo());
    for (size_t i = 1; i < states.size(); ++i) {
        ASSERT_TRUE(session.redo()) << i;
        EXPECT_EQ(session.document(), states[i]) << "redo to state " << i;
    }
    EXPECT_FALSE(session.redo());
}

TEST(GraphSession, ANewEditClearsRedo) {
    GraphSession session(library(), emptyAsset());
    add(session, "Color");
    session.undo();
    EXPECT_TRUE(session.canRedo());
    add(session, "Value");
    EXPECT_FALSE(session.canRedo());
    EXPECT_EQ(session.undoText(), "Add Value");
}

TEST(GraphSession, ARefusedEditChangesNothing) {
    GraphSession session(library(), emptyAsset());
    sg::NodeId uv = add(session, "UV");
    sg::NodeId output = add(session, "Output");
    sg::Document before = session.document();
    uint64_t revision = session.revision();
    sg::EditResult refused = session.apply(sg::op::Connect{{uv, "UV"}, {output, "Color"}});
    EXPECT_FALSE(refused.applied);
    EXPECT_TRUE(sg::hasCode(refused.diagnostics, sg::Code::TypeMismatch));
    EXPECT_EQ(session.document(), before);
    EXPECT_EQ(session.revision(), revision);
    EXPECT_EQ(session.undoText(), "Add Output");
}

TEST(GraphSession, CoalescedEditsAreOneUndoStep) {
    GraphSession session(library(), emptyAsset());
    sg::NodeId value = add(session, "Value");
    sg::Document before = session.document();
    for (double v : {0.1, 0.2, 0.3}) {
        ASSERT_TRUE(session.apply(sg::op::SetValue{{value, "Value"}, v}, "drag 1").applied);
    }
    ASSERT_TRUE(session.apply(sg::op::SetValue{{value, "Value"}, 0.9}, "drag 2").applied);
    session.undo();
    EXPECT_EQ(slotOf(session, value, "Value").value, sg::Value(0.3));
    session.undo();
    EXPECT_EQ(session.document(), before);
}

// [SECTION] What a change touched
TEST(GraphSession, LastChangeTellsTheHostWhatToRedo) {
    GraphSession session(library(), emptyAsset());
    EXPECT_EQ(session.lastChange(), Change::None);
    sg::NodeId color = add(session, "Color");
    sg::NodeId output = add(session, "Output", {300, 0});
    EXPECT_EQ(session.lastChange(), Change::Structure);
    uint64_t revision = session.revision();

    session.apply(sg::op::Move{color, {10, 20}});
    EXPECT_EQ(session.lastChange(), Change::Layout);
    sg::NodeLayout maximized{{10, 20}, sg::WindowMode::Maximized, false};
    session.apply(sg::op::SetLayout{color, maximized});
    EXPECT_EQ(session.lastChange(), Change::Layout);
    session.apply(sg::op::Rename{color, "Tint"});
    EXPECT_EQ(session.lastChange(), Change::Layout);
    session.apply(sg::op::Batch{{sg::op::Move{color, {0, 0}}, sg::op::Move{output, {200, 0}}}});
    EXPECT_EQ(session.lastChange(), Change::Layout);

    session.apply(sg::op::SetValue{{color, "Color"}, std::vector<double>{1, 0, 0}});
    EXPECT_EQ(session.lastChange(), Change::Structure) << "an unpublished value is a constant";
    session.apply(sg::op::Publish{{color, "Color"}, "Tint", std::nullopt});
    EXPECT_EQ(session.lastChange(), Change::Structure);
    session.apply(sg::op::SetValue{{color, "Color"}, std::vector<double>{0, 1, 0}});
    EXPECT_EQ(session.lastChange(), Change::PublishedValue);
    ASSERT_EQ(session.lastValueSlots().size(), 1u);
    EXPECT_EQ(session.lastValueSlots().front(), (sg::SlotRef{color, "Color"}));
    session.undo();
    EXPECT_EQ(session.lastChange(), Change::PublishedValue) << "undoing a property edit";
    session.apply(sg::op::Batch{{sg::op::SetValue{{color, "Color"}, std::vector<double>{0, 0, 1}},
                                 sg::op::Move{color, {5, 5}}}});
    EXPECT_EQ(session.lastChange(), Change::PublishedValue);
    wire(session, color, "Out", output, "Color");
    EXPECT_EQ(session.lastChange(), Change::Structure);
    EXPECT_TRUE(session.lastValueSlots().empty());
    EXPECT_EQ(session.revision(), revision + 10);
    EXPECT_TRUE(session.modified());
    session.markSaved();
    EXPECT_FALSE(session.modified());
}

// [SECTION] The clipboard
TEST(GraphClipboard, PastesBetweenSessionsWithFreshIdsInnerWiresAndOneUndoStep) {
    GraphSession from(library(), emptyAsset());
    sg::NodeId color = add(from, "Color", {0, 0});
    sg::NodeId multiply = add(from, "Multiply", {200, 0});
    sg::NodeId output = add(from, "Output", {400, 0});
    wire(from, color, "Out", multiply, "A");
    wire(from, multiply, "Out", output, "Color");
    ASSERT_TRUE(from.apply(sg::op::SetValue{{multiply, "B"}, 0.25}).applied);
    std::string text = copyNodes(from.document(), {color, multiply});

    GraphSession to(library(), emptyAsset());
    for (int i = 0; i < 5; ++i) add(to, "Value", {0, 100.0 * i});
    sg::Document before = to.document();
    sg::EditResult pasted = to.paste(text, sg::kNoNode, sg::Vec2{1000, 500});
    ASSERT_TRUE(pasted.applied) << sg::test::describe(pasted.diagnostics);
    ASSERT_EQ(pasted.created.size(), 2u);
    sg::NodeId newColor = pasted.created[0], newMultiply = pasted.created[1];
    EXPECT_GE(newColor, before.graph.nextId);
    EXPECT_NE(newColor, newMultiply);
    EXPECT_EQ(sg::findNode(to.document().graph, newColor)->type, "Color");
    EXPECT_EQ(sourceOf(to, newMultiply, "A"), (sg::SlotRef{newColor, "Out"})) << "the inner wire";
    EXPECT_EQ(slotOf(to, newMultiply, "B").value, sg::Value(0.25));
    EXPECT_EQ(to.document().layout.nodes.at(newColor).position, (sg::Vec2{1000, 500}));
    EXPECT_EQ(to.document().layout.nodes.at(newMultiply).position, (sg::Vec2{1200, 500}));
    EXPECT_TRUE(sg::invariantViolations(to.document()).empty());

    ASSERT_TRUE(to.undo());
    EXPECT_EQ(to.document(), before) << "one undo removes the whole paste";
    ASSERT_TRUE(to.redo());
    EXPECT_EQ(sourceOf(to, newMultiply, "A"), (sg::SlotRef{newColor, "Out"}));
}

TEST(GraphClipboard, PastingTwiceGivesNewNodesEachTime) {
    GraphSession session(library(), emptyAsset());
    sg::NodeId value = add(session, "Value");
    std::string text = copyNodes(session.document(), {value});
    sg::EditResult first = session.paste(text, sg::kNoNode);
    sg::EditResult second = session.paste(text, sg::kNoNode);
    ASSERT_TRUE(first.applied && second.applied);
    EXPECT_NE(first.created, second.created);
    EXPECT_EQ(session.document().graph.nodes.size(), 3u);
    EXPECT_EQ(session.document().layout.nodes.at(first.created[0]).position, (sg::Vec2{40, 40}));
}

TEST(GraphClipboard, AnInsertedTransformBetweenCopiedNodesComesAlong) {
    GraphSession from(library(), emptyAsset());
    sg::NodeId normal = add(from, "Normal");
    sg::NodeId output = add(from, "Output", {300, 0});
    wire(from, normal, "Normal", output, "Vertex Position");  // world -> object
    sg::SlotRef source = *sourceOf(from, output, "Vertex Position");
    ASSERT_EQ(sg::findNode(from.document().graph, source.node)->type, "Transform");

    GraphSession to(library(), emptyAsset());
    sg::EditResult pasted = to.paste(copyNodes(from.document(), {normal, output}), sg::kNoNode);
    ASSERT_TRUE(pasted.applied) << sg::test::describe(pasted.diagnostics);
    EXPECT_EQ(pasted.created.size(), 3u);
    sg::NodeId newOutput = pasted.created[1];
    auto viaTransform = sourceOf(to, newOutput, "Vertex Position");
    ASSERT_TRUE(viaTransform);
    EXPECT_EQ(sg::findNode(to.document().graph, viaTransform->node)->type, "Transform");
}

TEST(GraphClipboard, PastingIntoAGroupAndOutOfOne) {
    GraphSession session(library(), emptyAsset());
    sg::NodeId color = add(session, "Color");
    sg::NodeId multiply = add(session, "Multiply", {200, 0});
    wire(session, color, "Out", multiply, "A");
    sg::EditResult grouped = session.apply(sg::op::Group{{color, multiply}, "G"});
    ASSERT_TRUE(grouped.applied);
    sg::NodeId group = grouped.created.front();
    // Out of the group: the wire from the group's input is not copied.
    sg::EditResult top = session.paste(copyNodes(session.document(), {multiply}), sg::kNoNode);
    ASSERT_TRUE(top.applied) << sg::test::describe(top.diagnostics);
    EXPECT_FALSE(sourceOf(session, top.created[0], "A"));
    // Into it.
    sg::NodeId value = add(session, "Value", {0, 300});
    sg::EditResult inside = session.paste(copyNodes(session.document(), {value}), group);
    ASSERT_TRUE(inside.applied) << sg::test::describe(inside.diagnostics);
    EXPECT_EQ(sg::scopeOf(session.document().graph, inside.created[0]), group);
    EXPECT_TRUE(sg::invariantViolations(session.document()).empty());
}

TEST(GraphClipboard, PublishedSlotsStayPropertiesOnlyUnderAFreeName) {
    GraphSession from(library(), emptyAsset());
    sg::NodeId color = add(from, "Color");
    ASSERT_TRUE(from.apply(sg::op::Publish{{color, "Color"}, "Tint", std::nullopt}).applied);
    std::string text = copyNodes(from.document(), {color});

    GraphSession other(library(), emptyAsset());
    sg::EditResult pasted = other.paste(text, sg::kNoNode);
    ASSERT_TRUE(pasted.applied);
    EXPECT_TRUE(slotOf(other, pasted.created[0], "Color").published) << "a new material";
    sg::EditResult again = from.paste(text, sg::kNoNode);
    ASSERT_TRUE(again.applied);
    EXPECT_FALSE(slotOf(from, again.created[0], "Color").published) << "'Tint' is taken";
}

TEST(GraphClipboard, TexturePathsFollowTheMaterial) {
    GraphSession from(library(), emptyAsset(), "content/materials/a.mat");
    sg::NodeId texture = add(from, "Texture 2D");
    ASSERT_TRUE(
        from.apply(sg::op::SetValue{{texture, "Texture"}, "../textures/brick.png"}).applied);
    std::string text = copyNodes(from.document(), {texture}, from.file());
    GraphSession to(library(), emptyAsset(), "content/materials/more/b.mat");
    sg::EditResult pasted = to.paste(text, sg::kNoNode);
    ASSERT_TRUE(pasted.applied);
    EXPECT_EQ(slotOf(to, pasted.created[0], "Texture").value,
              sg::Value("../../textures/brick.png"));
}

TEST(GraphClipboard, TextThatIsNoClipboardIsRefused) {
    GraphSession session(library(), emptyAsset());
    sg::EditResult garbage = session.paste("hello", sg::kNoNode);
    EXPECT_FALSE(garbage.applied);
    EXPECT_TRUE(sg::hasCode(garbage.diagnostics, sg::Code::JsonSyntax));
    sg::EditResult other = session.paste(R"({"shader": "x"})", sg::kNoNode);
    EXPECT_TRUE(sg::hasCode(other.diagnostics, sg::Code::JsonShape));
    EXPECT_EQ(session.revision(), 0u);
}

// [SECTION] The widget, driven headless
// An ImGui context without a renderer: frames are built and "rendered" into draw lists only.
class GraphWidget : public ::testing::Test {
protected:
    void SetUp() override {
        ImGui::CreateContext();
        ImGuiIO& io = ImGui::GetIO();
        io.IniFilename = nullptr;
        io.DisplaySize = {1280.0f, 800.0f};
        io.DeltaTime = 1.0f / 60.0f;
        unsigned char* pixels = nullptr;
        int width = 0, height = 0;
        io.Fonts->GetTexDataAsRGBA32(&pixels, &width, &height);
        // The key codes the GLFW backend uses: letters are their ASCII capitals.
        const std::pair<ImGuiKey, int> keys[] = {
            {ImGuiKey_Tab, 258},  {ImGuiKey_Delete, 261}, {ImGuiKey_Backspace, 259},
            {ImGuiKey_Home, 268}, {ImGuiKey_Enter, 257},  {ImGuiKey_Escape, 256},
            {ImGuiKey_Space, 32}, {ImGuiKey_A, 'A'},      {ImGuiKey_C, 'C'},
            {ImGuiKey_V, 'V'},    {ImGuiKey_X, 'X'},      {ImGuiKey_Y, 'Y'},
            {ImGuiKey_Z, 'Z'}};
        for (const auto& [key, code] : keys) io.KeyMap[key] = code;
        frame();
        frame();
    }
    void TearDown() override { ImGui::DestroyContext(); }

    void frame() {
        ImGui::NewFrame();
        ImGui::SetNextWindowPos({0.0f, 0.0f});
        ImGui::SetNextWindowSize(ImGui::GetIO().DisplaySize);
        ImGui::Begin(
            "Graph", nullptr,
            ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoTitleBar);
        editor.draw(session, view);
        ImGui::End();
        ImGui::Render();
        ImGui::GetIO().DeltaTime = 1.0f / 60.0f;
    }

    void mouse(ImVec2 at, bool down, int button = 0) {
        ImGuiIO& io = ImGui::GetIO();
        io.MousePos = at;
        for (int b = 0; b < 3; ++b) io.MouseDown[b] = b == button && down;
        frame();
    }

    // Press at `from`, move to `to` in steps, release there.
    void drag(ImVec2 from, ImVec2 to, int button = 0) {
        mouse(from, false, button);
        mouse(from, true, button);
        for (int i = 1; i <= 6; ++i) {
            float t = float(i) / 6.0f;
            mouse({from.x + (to.x - from.x) * t, from.y + (to.y - from.y) * t}, true, button);
        }
        mouse(to, false, button);
        frame();
    }

    void click(ImVec2 at, int button = 0) {
        mouse(at, false, button);
        mouse(at, true, button);
        mouse(at, false, button);
        frame();
    }

    void key(int code, bool ctrl = false, bool shift = false) {
        ImGuiIO& io = ImGui::GetIO();
        io.KeyCtrl = ctrl;
        io.KeyShift = shift;
        io.KeysDown[code] = true;
        frame();
        io.KeysDown[code] = false;
        io.KeyCtrl = io.KeyShift = false;
        frame();
    }

    void type(const char* text) {
        ImGui::GetIO().AddInputCharactersUTF8(text);
        frame();
    }

    ImVec2 slot(sg::NodeId node, const std::string& name, bool output) {
        auto at = editor.slotScreenPosition(node, name, output);
        EXPECT_TRUE(at) << node << "." << name;
        return at.value_or(ImVec2{0.0f, 0.0f});
    }

    sg::NodeId addNode(const std::string& type, sg::Vec2 at) {
        sg::NodeId id = add(session, type, at);
        frame();
        return id;
    }

    GraphSession session{library(), emptyAsset()};
    GraphView view;
    GraphEditor editor;
};

TEST_F(GraphWidget, DraggingFromAnOutputToAnInputConnectsAndCtrlZUndoesIt) {
    sg::NodeId color = addNode("Color", {50, 50});
    sg::NodeId output = addNode("Output", {400, 50});
    ImVec2 from = slot(color, "Out", true);
    ImVec2 to = slot(output, "Color", false);
    drag(from, {to.x + 8.0f, to.y + 6.0f});  // released near the slot: it snaps
    EXPECT_EQ(sourceOf(session, output, "Color"), (sg::SlotRef{color, "Out"}));
    EXPECT_EQ(session.undoText(),
              "Connect " + std::to_string(color) + ".Out -> " + std::to_string(output) + ".Color");
    key('Z', true);
    EXPECT_FALSE(sourceOf(session, output, "Color"));
    key('Z', true, true);
    EXPECT_TRUE(sourceOf(session, output, "Color")) << "Ctrl+Shift+Z redoes";
}

TEST_F(GraphWidget, ARefusedConnectionSaysWhy) {
    sg::NodeId uv = addNode("UV", {50, 50});
    sg::NodeId output = addNode("Output", {400, 50});
    drag(slot(uv, "UV", true), slot(output, "Color", false));
    EXPECT_FALSE(sourceOf(session, output, "Color"));
    EXPECT_NE(editor.toast().find("vec2"), std::string::npos) << editor.toast();
}

TEST_F(GraphWidget, AWirePickedUpAtItsInputMovesOrDrops) {
    sg::NodeId color = addNode("Color", {50, 50});
    sg::NodeId output = addNode("Output", {400, 50});
    wire(session, color, "Out", output, "Color");
    frame();
    drag(slot(output, "Color", false), slot(output, "Emission", false));
    EXPECT_FALSE(sourceOf(session, output, "Color"));
    EXPECT_EQ(sourceOf(session, output, "Emission"), (sg::SlotRef{color, "Out"}));
    session.undo();
    EXPECT_EQ(sourceOf(session, output, "Color"), (sg::SlotRef{color, "Out"})) << "one step";
    frame();
    drag(slot(output, "Color", false), {700.0f, 600.0f});  // dropped on empty space
    EXPECT_FALSE(sourceOf(session, output, "Color"));
}

TEST_F(GraphWidget, DraggingATitleBarMovesTheNodeInOneUndoStep) {
    sg::NodeId color = addNode("Color", {50, 50});
    size_t steps = 0;
    for (GraphSession copy = session; copy.undo();) ++steps;
    ImVec2 title = *editor.titleBarScreenPosition(color);
    drag(title, {title.x + 120.0f, title.y + 60.0f});
    sg::Vec2 moved = session.document().layout.nodes.at(color).position;
    EXPECT_NEAR(moved.x, 50.0 + 120.0 / editor.zoom(), 0.01);
    EXPECT_NEAR(moved.y, 50.0 + 60.0 / editor.zoom(), 0.01);
    session.undo();
    EXPECT_EQ(session.document().layout.nodes.at(color).position, (sg::Vec2{50, 50}));
    size_t after = 0;
    for (GraphSession copy = session; copy.undo();) ++after;
    EXPECT_EQ(after, steps);
}

TEST_F(GraphWidget, TheTitleBarButtonCyclesTheWindowMode) {
    sg::NodeId color = addNode("Color", {50, 50});
    auto mode = [&] { return session.document().layout.nodes.at(color).mode; };
    EXPECT_EQ(mode(), sg::WindowMode::Normal);
    click(*editor.modeButtonScreenPosition(color));
    EXPECT_EQ(mode(), sg::WindowMode::Maximized);
    ScreenRect maximized = *editor.nodeScreenRect(color);
    click(*editor.modeButtonScreenPosition(color));
    EXPECT_EQ(mode(), sg::WindowMode::Minimized);
    ScreenRect minimized = *editor.nodeScreenRect(color);
    EXPECT_LT(minimized.max.y - minimized.min.y, maximized.max.y - maximized.min.y);
    EXPECT_FALSE(editor.slotScreenPosition(color, "Out", true).has_value() &&
                 editor.slotScreenPosition(color, "Out", true)->y > minimized.max.y)
        << "wires meet the title bar";
}

TEST_F(GraphWidget, RectangleSelectionThenDeleteRemovesTheNodes) {
    sg::NodeId a = addNode("Value", {50, 50});
    sg::NodeId b = addNode("Value", {50, 200});
    sg::NodeId c = addNode("Value", {600, 50});
    ScreenRect ra = *editor.nodeScreenRect(a), rb = *editor.nodeScreenRect(b);
    drag({ra.min.x - 20.0f, ra.min.y - 20.0f}, {rb.max.x + 10.0f, rb.max.y + 10.0f});
    EXPECT_EQ(editor.selection(), (std::set<sg::NodeId>{a, b}));
    key(261);  // Delete
    EXPECT_FALSE(sg::findNode(session.document().graph, a));
    EXPECT_FALSE(sg::findNode(session.document().graph, b));
    EXPECT_TRUE(sg::findNode(session.document().graph, c));
    key('Z', true);
    EXPECT_TRUE(sg::findNode(session.document().graph, a));
}

TEST_F(GraphWidget, RightClickSearchAndEnterAddsTheFirstMatchAtTheMouse) {
    ImVec2 at{500.0f, 400.0f};
    click(at, 1);
    ASSERT_TRUE(editor.addNodePopupOpen());
    type("multip");
    key(257);  // Enter
    EXPECT_FALSE(editor.addNodePopupOpen());
    ASSERT_EQ(session.document().graph.nodes.size(), 1u);
    const sg::Node& added = session.document().graph.nodes.front();
    EXPECT_EQ(added.type, "Multiply");
    sg::Vec2 expected = editor.screenToGraph(at);
    EXPECT_NEAR(session.document().layout.nodes.at(added.id).position.x, expected.x, 1.0);
    EXPECT_EQ(editor.selection(), (std::set<sg::NodeId>{added.id}));
}

TEST_F(GraphWidget, CopyPasteAndDuplicateByKeys) {
    sg::NodeId color = addNode("Color", {50, 50});
    sg::NodeId multiply = addNode("Multiply", {300, 50});
    wire(session, color, "Out", multiply, "A");
    editor.select({color, multiply});
    frame();
    mouse({600.0f, 500.0f}, false);
    key('C', true);
    key('V', true);
    EXPECT_EQ(session.document().graph.nodes.size(), 4u);
    ASSERT_EQ(editor.selection().size(), 2u) << "the pasted nodes are selected";
    sg::NodeId pastedColor = *editor.selection().begin();
    sg::NodeId pastedMultiply = *editor.selection().rbegin();
    EXPECT_EQ(sourceOf(session, pastedMultiply, "A"), (sg::SlotRef{pastedColor, "Out"}));
    key('D', true);
    EXPECT_EQ(session.document().graph.nodes.size(), 6u);
    key('Z', true);
    key('Z', true);
    EXPECT_EQ(session.document().graph.nodes.size(), 2u);
}

TEST_F(GraphWidget, GroupEnterAndLeaveByThePath) {
    sg::NodeId color = addNode("Color", {50, 50});
    sg::NodeId output = addNode("Output", {400, 50});
    wire(session, color, "Out", output, "Color");
    editor.select({color});
    frame();
    key('G', true);
    ASSERT_EQ(editor.selection().size(), 1u);
    sg::NodeId group = *editor.selection().begin();
    EXPECT_TRUE(sg::findNode(session.document().graph, group)->isGroup());
    frame();
    ImVec2 title = *editor.titleBarScreenPosition(group);
    mouse(title, false);
    mouse(title, true);
    mouse(title, false);
    mouse(title, true);  // the second click of a double-click
    mouse(title, false);
    EXPECT_EQ(editor.scope(), group);
    EXPECT_TRUE(editor.nodeScreenRect(color)) << "the group's nodes are drawn";
    EXPECT_TRUE(editor.slotScreenPosition(group, "Out", false)) << "the group's output edge";
    editor.leaveTo(0);
    frame();
    EXPECT_EQ(editor.scope(), sg::kNoNode);
    key('G', true, true);  // nothing selected: nothing happens
    editor.select({group});
    frame();
    key('G', true, true);
    EXPECT_EQ(sourceOf(session, output, "Color"), (sg::SlotRef{color, "Out"})) << "ungrouped";
}

TEST_F(GraphWidget, DiagnosticsAndPreviewsComeFromTheHost) {
    sg::NodeId color = addNode("Color", {50, 50});
    view.diagnostics.push_back({sg::Code::GlslError, sg::Severity::Error, color, {}, "bad"});
    view.previews[color] = {reinterpret_cast<ImTextureID>(intptr_t(7)), true};
    session.apply(sg::op::SetLayout{color, {{50, 50}, sg::WindowMode::Maximized, false}});
    frame();
    frame();  // drawn without a GL backend: only the draw lists
    EXPECT_TRUE(editor.nodeScreenRect(color));
}

TEST_F(GraphWidget, SpaceOverThePanelOpensTheSearchAndEscapeClosesIt) {
    mouse({600.0f, 400.0f}, false);
    key(32);  // Space
    EXPECT_TRUE(editor.addNodePopupOpen());
    key(256);  // Escape
    EXPECT_FALSE(editor.addNodePopupOpen());
    EXPECT_TRUE(session.document().graph.nodes.empty());
}

TEST_F(GraphWidget, HiddenTransformsLeaveTheirWireAndGoWithItWhenItIsDropped) {
    sg::NodeId normal = addNode("Normal", {50, 50});
    sg::NodeId output = addNode("Output", {500, 50});
    wire(session, normal, "Normal", output, "Vertex Position");  // inserts a Transform
    sg::NodeId transform = sourceOf(session, output, "Vertex Position")->node;
    frame();
    EXPECT_TRUE(editor.nodeScreenRect(transform)) << "shown as a thin box";
    editor.setShowTransforms(false);
    frame();
    EXPECT_FALSE(editor.nodeScreenRect(transform)) << "hidden: only a mark on the wire";
    sg::Document before = session.document();
    drag(slot(output, "Vertex Position", false), {900.0f, 650.0f});
    EXPECT_FALSE(sourceOf(session, output, "Vertex Position"));
    EXPECT_FALSE(sg::findNode(session.document().graph, transform)) << "went with its wire";
    session.undo();
    EXPECT_EQ(session.document(), before);
}

TEST_F(GraphWidget, RightClicksOpenMenusThatChangeNothingUntilChosen) {
    sg::NodeId color = addNode("Color", {50, 50});
    sg::NodeId output = addNode("Output", {400, 50});
    wire(session, color, "Out", output, "Color");
    frame();
    sg::Document before = session.document();
    click(editor.nodeScreenRect(output)->center(), 1);
    EXPECT_EQ(editor.selection(), (std::set<sg::NodeId>{output})) << "right-click selects";
    click({900.0f, 700.0f});  // closes it
    click(slot(color, "Color", false), 1);
    click({900.0f, 700.0f});
    click(slot(output, "Color", false), 1);
    click({900.0f, 700.0f});
    EXPECT_EQ(session.document(), before);
    EXPECT_FALSE(editor.addNodePopupOpen());
}

TEST_F(GraphWidget, PublishingASlotFromItsMenu) {
    sg::NodeId color = addNode("Color", {50, 50});
    click(slot(color, "Color", false), 1);
    frame();
    ImGuiContext& g = *ImGui::GetCurrentContext();
    ASSERT_EQ(g.OpenPopupStack.Size, 1);
    ImGuiWindow* menu = g.OpenPopupStack.back().Window;
    ASSERT_NE(menu, nullptr);
    // The first item below the menu's title and separator: "Publish as material property...".
    float line = ImGui::GetTextLineHeightWithSpacing();
    click({menu->Pos.x + 40.0f, menu->Pos.y + g.Style.WindowPadding.y + line * 1.5f + 6.0f});
    ASSERT_EQ(g.OpenPopupStack.Size, 1)
        << "the publish form " << menu->Pos.x << "," << menu->Pos.y << " " << menu->Size.x << "x"
        << menu->Size.y << " line " << line << " " << menu->Name << " content "
        << menu->ContentSize.y;
    type("Tint");  // the proposed name is selected: typing replaces it
    key(257);      // Enter
    const sg::Slot& published = slotOf(session, color, "Color");
    EXPECT_TRUE(published.published);
    EXPECT_EQ(published.displayName, "Tint");
    EXPECT_EQ(session.lastChange(), Change::Structure);
}

TEST_F(GraphWidget, DraggingAValueIsOneUndoStep) {
    sg::NodeId value = addNode("Value", {50, 50});
    sg::Document before = session.document();
    uint64_t revision = session.revision();
    ImVec2 row = slot(value, "Value", false);
    float x = editor.nodeScreenRect(value)->max.x - 50.0f;  // on the inline drag field
    drag({x, row.y}, {x + 60.0f, row.y});
    const sg::Value& dragged = slotOf(session, value, "Value").value;
    ASSERT_TRUE(std::holds_alternative<double>(dragged));
    EXPECT_GT(std::get<double>(dragged), 0.1);
    EXPECT_GT(session.revision(), revision + 1) << "applied frame by frame while dragging";
    session.undo();
    EXPECT_EQ(session.document(), before);
}

// [SECTION] Keys while a widget is active
TEST_F(GraphWidget, ShortcutsWorkWhileTheCanvasIsTheActiveItem) {
    sg::NodeId value = addNode("Value", {50, 50});
    ImVec2 empty{900.0f, 650.0f};
    mouse(empty, false);
    mouse(empty, true);  // held on empty canvas: a rectangle, the canvas the active item
    ASSERT_TRUE(ImGui::IsAnyItemActive());
    key('Z', true);  // pressed for one frame
    EXPECT_FALSE(sg::findNode(session.document().graph, value)) << "Ctrl+Z undoes the Add";
    key('Z', true, true);
    EXPECT_TRUE(sg::findNode(session.document().graph, value)) << "Ctrl+Shift+Z redoes it";
    editor.select({value});
    key(261);  // Delete
    EXPECT_FALSE(sg::findNode(session.document().graph, value));
    ASSERT_TRUE(ImGui::IsAnyItemActive()) << "the mouse was held all along";
    mouse(empty, false);
}

TEST_F(GraphWidget, CtrlZInAFocusedTextFieldIsTheFieldsOwn) {
    sg::NodeId texture = addNode("Texture 2D", {50, 50});
    uint64_t revision = session.revision();
    float x = editor.nodeScreenRect(texture)->max.x - 30.0f;  // on the inline path field
    click({x, slot(texture, "Texture", false).y});
    ASSERT_TRUE(ImGui::GetIO().WantTextInput) << "the path field has the keyboard";
    type("z");
    key('Z', true);
    EXPECT_EQ(session.revision(), revision) << "the graph is not undone";
    EXPECT_TRUE(sg::findNode(session.document().graph, texture));
    click({900.0f, 650.0f});  // away: the field lets the keyboard go
    ASSERT_FALSE(ImGui::GetIO().WantTextInput);
    revision = session.revision();
    key('Z', true);
    EXPECT_GT(session.revision(), revision) << "Ctrl+Z undoes the graph again";
}

// [SECTION] The code editor of a Custom GLSL node
std::string settingText(const GraphSession& session, sg::NodeId node, const char* setting) {
    const sg::Node* found = sg::findNode(session.document().graph, node);
    const sg::Value* value = found ? found->setting(setting) : nullptr;
    const auto* text = value ? std::get_if<std::string>(value) : nullptr;
    return text ? *text : "(none)";
}

TEST_F(GraphWidget, CustomGlslCodeIsTypedOnSeveralLinesAndCommittedAsOneUndoStep) {
    sg::NodeId custom = addNode("Custom GLSL", {50, 50});
    view.diagnostics.push_back({sg::Code::GlslError, sg::Severity::Error, custom, {}, "bad"});
    frame();
    sg::Document before = session.document();
    ASSERT_EQ(settingText(session, custom, "Code"), "{Out} = {In};");
    auto code = editor.settingScreenRect(custom, "Code");
    auto inputs = editor.settingScreenRect(custom, "Inputs");
    ASSERT_TRUE(code && inputs);
    EXPECT_GT(code->max.y - code->min.y, 1.5f * (inputs->max.y - inputs->min.y)) << "two lines";
    click({code->min.x + 30.0f, code->min.y + 8.0f});
    ASSERT_TRUE(ImGui::GetIO().WantTextInput);
    key('A', true);  // selects the field's text, not the graph's nodes
    EXPECT_TRUE(editor.selection().empty());
    type("float k = 2.0;");
    key(257);  // Enter: a new line
    key(258);  // Tab: spaces
    type("{Out} = {In} * k;");
    EXPECT_EQ(session.document(), before) << "nothing is applied while typing";
    click({900.0f, 650.0f});  // away: committed
    EXPECT_EQ(settingText(session, custom, "Code"), "float k = 2.0;\n    {Out} = {In} * k;");
    key('Z', true);
    EXPECT_EQ(settingText(session, custom, "Code"), "{Out} = {In};");
    EXPECT_EQ(session.document(), before) << "one undo step";
    mouse(editor.settingScreenRect(custom, "Code")->center(), false);
    frame();
    ImGuiWindow* tooltip = ImGui::FindWindowByName("##Tooltip_00");
    EXPECT_TRUE(tooltip && tooltip->Active) << "the node's problems, over its code";
}

// A node lying over another's code field is above it for the mouse too: a click there
// selects that node and types nothing into the code below.
TEST_F(GraphWidget, ANodeOverACodeFieldTakesTheClick) {
    sg::NodeId custom = addNode("Custom GLSL", {50, 50});
    ScreenRect code = *editor.settingScreenRect(custom, "Code");
    ScreenRect customBox = *editor.nodeScreenRect(custom);
    // Another node whose top left corner is in the middle of the code field.
    sg::NodeId above = addNode("Multiply", {50 + (code.center().x - customBox.min.x),
                                            50 + (code.center().y - customBox.min.y)});
    ScreenRect aboveBox = *editor.nodeScreenRect(above);
    ImVec2 at{aboveBox.min.x + 20.0f, std::min(aboveBox.min.y + 8.0f, code.max.y - 4.0f)};
    ASSERT_LT(at.x, code.max.x);
    ASSERT_LT(at.y, code.max.y);
    click(at);
    EXPECT_FALSE(ImGui::GetIO().WantTextInput) << "the code field below took the click";
    EXPECT_EQ(editor.selection(), (std::set<sg::NodeId>{above}));
    type("oops");
    click({900.0f, 650.0f});
    EXPECT_EQ(settingText(session, custom, "Code"), "{Out} = {In};");
}

TEST_F(GraphWidget, CtrlEnterCommitsTheCodeAndEscapeGivesTheOldTextBack) {
    sg::NodeId custom = addNode("Custom GLSL", {50, 50});
    ScreenRect code = *editor.settingScreenRect(custom, "Code");
    click({code.min.x + 30.0f, code.min.y + 8.0f});
    key('A', true);
    type("{Out} = {In} * 2.0;");
    key(257, true);  // Ctrl+Enter: nothing else lets the field go
    EXPECT_EQ(settingText(session, custom, "Code"), "{Out} = {In} * 2.0;");
    uint64_t revision = session.revision();
    click({code.min.x + 30.0f, code.min.y + 8.0f});
    type(" // more");
    key(256);  // Escape
    frame();
    EXPECT_EQ(settingText(session, custom, "Code"), "{Out} = {In} * 2.0;");
    EXPECT_EQ(session.revision(), revision);
}

TEST_F(GraphWidget, TheCodeEditorGrowsWithItsLinesUpToALimit) {
    sg::NodeId custom = addNode("Custom GLSL", {50, 50});
    auto height = [&] {
        auto rect = editor.settingScreenRect(custom, "Code");
        return rect ? rect->max.y - rect->min.y : 0.0f;
    };
    auto setCode = [&](int lines) {
        std::string code;
        for (int i = 0; i < lines; ++i) code += "{Out} = {In};\n";
        ASSERT_TRUE(session.apply(sg::op::SetSetting{custom, "Code", code}).applied);
        frame();
    };
    float two = height();
    setCode(5);  // six lines: the last one empty
    float six = height();
    EXPECT_NEAR(six - two, 4.0f * ImGui::GetFontSize(), 1.0f);
    setCode(100);
    float most = height();
    setCode(200);
    EXPECT_GT(most, six);
    EXPECT_EQ(height(), most) << "clamped";
    EXPECT_TRUE(editor.settingScreenRect(custom, "Inputs")) << "one-line fields stay";
}

// [SECTION] Wires onto group edges
TEST_F(GraphWidget, WiresDroppedOnGroupEdgesAddGroupSlots) {
    sg::NodeId color = addNode("Color", {50, 50});
    sg::NodeId multiply = addNode("Multiply", {300, 50});
    wire(session, color, "Out", multiply, "A");
    sg::EditResult grouped = session.apply(sg::op::Group{{color, multiply}, "Tint"});
    ASSERT_TRUE(grouped.applied);
    sg::NodeId group = grouped.created.front();
    sg::NodeId value = addNode("Value", {50, 300});
    auto groupNode = [&] { return sg::findNode(session.document().graph, group); };
    ASSERT_TRUE(groupNode()->inputs.empty() && groupNode()->outputs.empty());
    editor.enterGroup(group);
    frame();
    frame();

    // Inside: onto the group outputs' empty slot, a new group output.
    sg::Document before = session.document();
    drag(slot(multiply, "Out", true), slot(group, "", false));
    ASSERT_EQ(groupNode()->outputs.size(), 1u) << editor.toast();
    ASSERT_TRUE(groupNode()->outputs[0].connection);
    EXPECT_EQ(groupNode()->outputs[0].connection->source, (sg::SlotRef{multiply, "Out"}));
    session.undo();
    EXPECT_EQ(session.document(), before) << "one undo step";
    frame();
    // Onto the edge itself, away from its slots: the same.
    ImVec2 edge = slot(group, "", false);
    drag(slot(multiply, "Out", true), {edge.x + 50.0f, edge.y});
    ASSERT_EQ(groupNode()->outputs.size(), 1u) << editor.toast();
    std::string output = groupNode()->outputs[0].name;
    frame();
    // From the group inputs' empty slot into an input: a new group input feeding it.
    drag(slot(group, "", true), slot(multiply, "B", false));
    ASSERT_EQ(groupNode()->inputs.size(), 1u) << editor.toast();
    std::string input = groupNode()->inputs[0].name;
    EXPECT_EQ(sourceOf(session, multiply, "B"), (sg::SlotRef{group, input}));
    EXPECT_TRUE(sg::invariantViolations(session.document()).empty());

    // Outside: onto the group node's body, a new input wired from the wire's source.
    editor.leaveTo(0);
    frame();
    frame();
    before = session.document();
    drag(slot(value, "Out", true), *editor.titleBarScreenPosition(group));
    ASSERT_EQ(groupNode()->inputs.size(), 2u) << editor.toast();
    const sg::Slot& added = groupNode()->inputs[1];
    EXPECT_NE(added.name, input);
    EXPECT_NE(added.name, output) << "slot names of a group are unique";
    EXPECT_EQ(sourceOf(session, group, added.name), (sg::SlotRef{value, "Out"}));
    EXPECT_EQ(added.type, sg::SlotType::Float) << "typed by its wire";
    EXPECT_TRUE(sg::invariantViolations(session.document()).empty());
    session.undo();
    EXPECT_EQ(session.document(), before) << "one undo step";
}

TEST_F(GraphWidget, AWireDroppedOnItsOwnGroupOrAPassThroughAddsNothing) {
    sg::NodeId color = addNode("Color", {50, 50});
    sg::NodeId multiply = addNode("Multiply", {300, 50});
    wire(session, color, "Out", multiply, "A");
    sg::NodeId output = addNode("Output", {600, 50});
    wire(session, multiply, "Out", output, "Color");
    sg::EditResult grouped = session.apply(sg::op::Group{{multiply}, "Tint"});
    ASSERT_TRUE(grouped.applied);
    sg::NodeId group = grouped.created.front();
    frame();
    sg::Document before = session.document();
    // From the group's own output onto its body.
    drag(slot(group, "Out", true), *editor.titleBarScreenPosition(group));
    EXPECT_EQ(session.document(), before);
    // Inside, from a group input straight to the group outputs' empty slot.
    editor.enterGroup(group);
    frame();
    frame();
    std::string in = sg::findNode(session.document().graph, group)->inputs.at(0).name;
    drag(slot(group, in, true), slot(group, "", false));
    EXPECT_EQ(session.document(), before);
}

TEST_F(GraphWidget, WheelZoomsAroundTheMouse) {
    sg::NodeId color = addNode("Color", {50, 50});
    ImVec2 at = *editor.titleBarScreenPosition(color);
    mouse(at, false);
    sg::Vec2 before = editor.screenToGraph(at);
    ImGui::GetIO().MouseWheel = 2.0f;
    frame();
    ImGui::GetIO().MouseWheel = 0.0f;
    frame();
    EXPECT_GT(editor.zoom(), 1.2f);
    sg::Vec2 after = editor.screenToGraph(at);
    EXPECT_NEAR(before.x, after.x, 0.01);
    EXPECT_NEAR(before.y, after.y, 0.01);
}

}  // namespace
}  // namespace loom::plugin
