#pragma once
// The graph editor: a Dear ImGui widget that draws one material's graph and turns mouse and
// keyboard input into sg operations applied through a GraphSession (docs/graph-editor.md,
// thesis §5.1, §6.1, fig. 5.1). It holds only view state (where each scope is panned and zoomed,
// the selection, the group being looked into, what is being dragged); the document and its
// undo history live in the session, and everything the compiler knows — cost, diagnostics,
// previews, the generated code — comes from the host through a GraphView.
//
//     GraphEditor editor;                        // one per open graph
//     void drawPanel(EditorContext&) override {  // inside an ImGui window
//         GraphView view{.name = "silver", .cost = GraphView::Cost::Low,
//                        .diagnostics = lastCompile.diagnostics, .code = lastCompile.text};
//         editor.draw(session, view);
//         if (session.revision() != compiled) recompile(session);
//     }
//
// What it does with input (docs/editor.md has the user's list):
//   left drag from an output slot   a wire; released on an input (or within 15 px of a
//                                   compatible one) it connects; refused ones say why
//   left drag from a wired input    picks the wire up: drop it on another input, or on
//                                   empty space to disconnect
//   left drag on a title bar        moves the node (all selected nodes): one undo step
//   left drag on empty space        rectangle selection; Shift / Ctrl add to the selection
//   title bar button                cycles minimized / normal / maximized (saved in the layout)
//   double-click a group            enters it; the path at the top left goes back up
//   wire onto a group edge          inside: dropped on the Group outputs edge adds a group
//                                   output; dragged from the Group inputs edge's empty slot
//                                   to an input adds a group input; outside, dropped on a
//                                   group node's body adds an input wired from its source
//   right-click, Space, Tab         the add-node search (Enter adds the first match); on a
//                                   node or slot, its menu (stage, publish, hide, ...)
//   middle drag, right drag         pan; wheel zooms around the mouse; F frames the
//                                   selection, Home frames everything
//   Delete, Ctrl+D, Ctrl+C, Ctrl+V  delete, duplicate, copy, paste (JSON on the clipboard)
//   Ctrl+G, Ctrl+Shift+G            group, ungroup
//   Ctrl+A, Escape                  select everything; drop the selection (or a dragged wire)
//   Ctrl+Z, Ctrl+Shift+Z, Ctrl+Y    undo, redo
//   P, Shift+P                      Preview on object (lit, unlit) of the node under the
//                                   mouse, or the one selected; again: back (the host does
//                                   it: takeOnObjectRequest)
// Shortcuts work while the mouse is over the panel (or it has focus) and no text field is
// being typed in (io.WantTextInput), also while the canvas or a drag field is active. D, G,
// F and P read io.KeysDown['D'] (GLFW's key codes for letters are their ASCII capitals); A, C,
// V, Y, Z, Delete, Backspace, Home, Space, Tab, Enter and Escape go through io.KeyMap (ImGui
// 1.86's input API). A Custom GLSL node's code settings get a multi-line field: Tab indents
// with spaces, a click away (or Ctrl+Enter) commits it as one edit.
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <imgui.h>

#include "plugin/graph_session.h"

namespace loom::plugin {

// A rendering of a node's subgraph, made by the host (the thesis's maximized-node preview).
struct NodePreview {
    ImTextureID texture = nullptr;
    bool valid = false;  // false: the last good image is stale (or there is none yet)
    ImVec2 uv0{0.0f, 1.0f}, uv1{1.0f, 0.0f};  // GL textures are upside down for ImGui
    std::string message;  // why it is not valid ("Output has no output to preview")
};

// "Preview on object" (P, or the node menu): the node whose output the selected object draws
// in the scene view instead of its material, until Escape or P again. The editor asks; the
// host does it and says what it does in GraphView::onObject.
struct OnObjectRequest {
    sg::NodeId node = sg::kNoNode;  // kNoNode: stop
    bool lit = true;                // the colour lit by the scene's lights and shadows
};

// What the host knows about the graph it hands the editor each frame.
struct GraphView {
    // How the shader it generates runs (thesis §5.1): Low: fast on all hardware (green);
    // Medium: on all hardware, maybe slowly (yellow); High: not on all hardware (red).
    enum class Cost { Unknown, Low, Medium, High };

    std::string name = "Graph";  // the first element of the path at the top left
    Cost cost = Cost::Unknown;
    sg::Diagnostics diagnostics;  // drawn on their nodes (and slots); inner ones on the group
    std::map<sg::NodeId, NodePreview> previews;  // for maximized nodes
    // Preview on object: the node the selected object draws (kNoNode: none) and how, and the
    // object a request would draw on (empty: none is selected; the menu entry is disabled).
    OnObjectRequest onObject;
    std::string onObjectTarget;
    std::string code;      // the generated effect file ("Code" window)
    std::string variants;  // the variant list ("Variants" window)
};

// A rectangle on the screen (ImGui's ImRect lives in imgui_internal.h).
struct ScreenRect {
    ImVec2 min, max;
    ImVec2 center() const { return {(min.x + max.x) * 0.5f, (min.y + max.y) * 0.5f}; }
};

namespace ui {
struct GraphEditorState;  // src/graph_editor_internal.h
}

class GraphEditor {
public:
    GraphEditor();
    ~GraphEditor();
    GraphEditor(const GraphEditor&) = delete;
    GraphEditor& operator=(const GraphEditor&) = delete;

    // Draws into the current ImGui window (fills the rest of it) and applies the edits the
    // input asks for through `session`, at the end of the call.
    void draw(GraphSession& session, const GraphView& view);
    // Forgets the view state (for another graph): each scope frames its nodes when first drawn.
    void reset();

    // [SECTION] Navigation and selection
    sg::NodeId scope() const;                     // the group looked into; kNoNode: the top
    const std::vector<sg::NodeId>& path() const;  // entered groups, outermost first
    void enterGroup(sg::NodeId group);            // a group of the current scope
    void leaveTo(size_t depth);                   // 0: the top level
    const std::set<sg::NodeId>& selection() const;
    void select(std::set<sg::NodeId> nodes);
    bool showTransforms() const;
    void setShowTransforms(bool show);
    float zoom() const;
    // The message the editor shows for a refused edit (empty once it has faded).
    std::string toast() const;
    bool addNodePopupOpen() const;

    // [SECTION] Previews (view state, not saved: as pan and zoom)
    // The output a node's preview shows (its menu's "Preview output"); "": its first colour
    // output, else its first (a group: its first).
    std::string previewOutput(sg::NodeId node) const;
    const std::map<sg::NodeId, std::string>& previewOutputs() const;
    void setPreviewOutput(sg::NodeId node, std::string output);
    // A Preview on object asked for in the last frame (P, the node menu, the header's Stop),
    // once.
    std::optional<OnObjectRequest> takeOnObjectRequest();

    // [SECTION] Where things were drawn in the last frame (for tests and tools); none when
    // the node is not in the current scope or not drawn. Inside a group, `node` = the group
    // itself names its slots as the scope's edges: `output` true for a group input (a source
    // inside), false for a group output (a target inside); "" names each edge's empty slot.
    std::optional<ImVec2> slotScreenPosition(sg::NodeId node, const std::string& slot,
                                             bool output) const;
    std::optional<ScreenRect> nodeScreenRect(sg::NodeId node) const;
    // The row of a setting's editor (a Custom GLSL node's code editor spans its lines).
    std::optional<ScreenRect> settingScreenRect(sg::NodeId node, const std::string& setting) const;
    // The value editor of an unconnected input (a drag field, a colour swatch, a path).
    std::optional<ScreenRect> valueScreenRect(sg::NodeId node, const std::string& input) const;
    std::optional<ImVec2> titleBarScreenPosition(sg::NodeId node) const;  // a place to grab
    std::optional<ImVec2> modeButtonScreenPosition(sg::NodeId node) const;
    // The centre of an item of the open context menu, by its label ("Preview on object").
    std::optional<ImVec2> menuItemScreenPosition(const std::string& label) const;
    ImVec2 graphToScreen(sg::Vec2 position) const;
    sg::Vec2 screenToGraph(ImVec2 position) const;
    ScreenRect canvasRect() const;

private:
    std::unique_ptr<ui::GraphEditorState> mState;
};

}  // namespace loom::plugin
