#pragma once
// The graph editor's private parts, shared by its source files:
//   graph_editor.cpp           the frame: header line, canvas, applying the queued edits
//   graph_editor_geometry.cpp  where every node, slot and wire goes (graph units), hit tests
//   graph_editor_draw.cpp      drawing nodes, wires and the inline value editors
//   graph_editor_input.cpp     mouse gestures and keyboard shortcuts -> queued edits
//   graph_editor_menus.cpp     the add-node search, context menus, code and variant windows
// Nothing here changes the document directly: edits are queued (Edit) and applied through the
// session at the end of the frame, so every pointer into the document stays valid while the
// frame is drawn, and every edit undoes.
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <imgui.h>

#include "plugin/graph_editor.h"

namespace loom::plugin::ui {

// [SECTION] Sizes (graph units: pixels at zoom 1) and distances (screen pixels)
inline constexpr float kTitleHeight = 22.0f;
inline constexpr float kRowHeight = 20.0f;
inline constexpr float kPadding = 6.0f;
inline constexpr float kSlotRadius = 4.5f;
inline constexpr float kMinNodeWidth = 140.0f;
inline constexpr float kPreviewSize = 128.0f;
inline constexpr float kModeButtonSize = 14.0f;
inline constexpr float kLabelInset = 10.0f;  // slot names start this far from the edge
inline constexpr float kGridStep = 32.0f;
inline constexpr float kSlotHitRadius = 8.0f;  // screen px around a slot that grab it
inline constexpr float kSnapDistance = 15.0f;  // screen px: a wire snaps to inputs this close
inline constexpr float kMarkerRadius = 5.0f;   // a hidden Transform on its wire
inline constexpr float kMinZoom = 0.25f, kMaxZoom = 2.5f;
inline constexpr float kReadableTitlePixels = 10.0f;  // a graph opens no smaller
inline constexpr float kMinEditorZoom = 0.5f;         // below it values show as text, not widgets
inline constexpr double kToastSeconds = 4.0;
inline constexpr int kCodeMinLines = 2, kCodeMaxLines = 16;  // a code editor's height
inline constexpr float kCodeMinWidth = 220.0f, kCodeMaxWidth = 440.0f;
inline constexpr float kCodeRowMargin = 4.0f;  // a code setting's row around its editor
inline constexpr int kTabSpaces = 4;           // Tab in a code editor

// [SECTION] Color tables (graph_editor_draw.cpp)
ImU32 slotTypeColor(sg::SlotType type);
ImU32 categoryColor(const std::string& category);
ImU32 costColor(GraphView::Cost cost);

// [SECTION] Inline value editors: which widget an unconnected input gets
enum class EditorShape { None, Binding, Number, Integer, Vector, Color, Texture, Text };
struct ValueEditor {
    EditorShape shape = EditorShape::None;
    int components = 1;  // Vector: 2 to 4
};
ValueEditor valueEditorFor(const sg::Slot& slot);
float editorWidth(const ValueEditor& editor);      // graph units
bool isHiddenSetting(const std::string& setting);  // "Inserted": not the user's to change
// A setting that holds GLSL (a Custom GLSL node's Code and Functions): the definition's snippet
// or its helper functions are that setting alone. It gets a multi-line editor.
bool isCodeSetting(const sg::NodeDefinition& definition, const sg::SettingDefinition& setting);
ImVec2 codeEditorSize(const std::string& code);  // graph units: grows with the lines, clamped

// [SECTION] Geometry of one scope, in graph units
struct ViewTransform {
    ImVec2 pan{40.0f, 40.0f};  // screen offset of the graph origin inside the canvas
    float zoom = 1.0f;
};

enum class BoxKind { Node, GroupInputs, GroupOutputs };

struct SlotBox {
    std::string name;
    std::string label;  // the name, or a published slot's display name
    bool output = false;
    sg::SlotRef ref;  // what operations name
    sg::SlotType type = sg::SlotType::Generic;
    sg::TypeSet accepts = sg::kVectorTypes;
    bool connected = false;
    bool published = false;
    bool edge = false;     // a slot of the scope's own group (GroupInputs / GroupOutputs)
    bool newSlot = false;  // an edge's empty slot (no name): a wire to or from it adds one
    bool shown = true;     // false on minimized nodes: wires meet the title bar
    float rowY = 0.0f;     // top of its row, from the node's top
    ImVec2 anchor;         // where wires meet it (absolute)
};

struct SettingRow {
    std::string name;
    float y = 0.0f;  // top of its row, from the node's top
    float height = kRowHeight;
    bool code = false;  // a multi-line code editor, height - kCodeRowMargin tall
};

struct NodeBox {
    sg::NodeId id = sg::kNoNode;  // the node (for GroupInputs/Outputs: the scope's group)
    BoxKind kind = BoxKind::Node;
    const sg::Node* node = nullptr;  // the node, or the scope's group for the edges
    const sg::NodeDefinition* definition = nullptr;
    std::string title, category;
    sg::WindowMode mode = sg::WindowMode::Normal;
    ImVec2 position, size;             // top-left corner, absolute
    std::vector<SettingRow> settings;  // the shown settings
    std::vector<SlotBox> inputs, outputs;
    float previewY = -1.0f;  // maximized: top of the preview
    float editorX = 0.0f;    // where inline editors start, from the node's left
    bool selected = false;
    bool thin = false;  // an inserted Transform: one bar, "world -> tangent" (thesis fig. 8.4)

    bool isGroup() const { return kind == BoxKind::Node && node && node->isGroup(); }
    ImVec2 max() const { return {position.x + size.x, position.y + size.y}; }
};

struct WireShape {
    ImVec2 from, to;
    sg::SlotType type = sg::SlotType::Generic;  // of the source: the wire's color
    sg::SlotRef source, target;                 // the source as drawn: through hidden Transforms
    std::vector<sg::NodeId> via;  // hidden inserted Transforms on it, source side last
    bool highlighted = false;     // touches a selected node
};

struct ScopeGeometry {
    sg::NodeId scope = sg::kNoNode;
    std::vector<NodeBox> boxes;            // in drawing order (selected nodes last, on top)
    std::map<sg::NodeId, size_t> nodeBox;  // Node boxes by id
    int groupInputs = -1, groupOutputs = -1;
    std::vector<WireShape> wires;
    std::set<sg::NodeId> hiddenTransforms;

    const NodeBox* find(sg::NodeId id) const;
    const SlotBox* findSlot(const sg::SlotRef& ref, bool output) const;
};

struct LayoutInputs {
    sg::NodeId scope = sg::kNoNode;
    bool showTransforms = true;
    const std::set<sg::NodeId>* selection = nullptr;
    ImVec2 dragOffset{0.0f, 0.0f};  // added to the selected nodes while they are dragged
    // A code setting being typed in ({node, setting}): its editor grows with the typed text.
    sg::SlotRef typing;
    const std::string* typed = nullptr;
};
ScopeGeometry layoutScope(const sg::Document& document, const sg::NodeLibrary& library,
                          const LayoutInputs& inputs);
bool isInsertedTransform(const sg::Node& node);

// Screen <-> graph.
ImVec2 toScreen(const ViewTransform& view, ImVec2 canvasOrigin, ImVec2 graph);
ImVec2 toGraph(const ViewTransform& view, ImVec2 canvasOrigin, ImVec2 screen);

enum class HitKind { None, Slot, ModeButton, Title, Body, HiddenTransform };
struct Hit {
    HitKind kind = HitKind::None;
    int box = -1;   // index into ScopeGeometry::boxes
    int wire = -1;  // HiddenTransform: index into ScopeGeometry::wires
    sg::SlotRef slot;
    bool output = false;
    sg::NodeId node() const { return slot.node; }
};
Hit hitTest(const ScopeGeometry& geometry, const ViewTransform& view, ImVec2 origin, ImVec2 mouse);
// A wire from `source` may go into `target` as far as the editor can tell (sg decides).
bool mayConnect(const SlotBox& source, const SlotBox& target);
// The nearest compatible input within kSnapDistance of `mouse`, for a wire from `source`.
const SlotBox* snapTarget(const ScopeGeometry& geometry, const ViewTransform& view, ImVec2 origin,
                          const SlotBox& source, ImVec2 mouse);
float textWidth(const std::string& text);  // graph units

// [SECTION] Editor state
struct Edit {
    enum class Kind { Apply, Undo, Redo, Paste };
    Kind kind = Kind::Apply;
    std::optional<sg::Operation> operation;
    std::string coalesce;   // GraphSession::apply's key
    std::string clipboard;  // Paste
    std::optional<sg::Vec2> at;
    bool selectCreated = false;
};

enum class GestureKind { None, MoveNodes, Wire, Rectangle, Pan, RightPress };
struct Gesture {
    GestureKind kind = GestureKind::None;
    ImGuiMouseButton button = ImGuiMouseButton_Left;
    ImVec2 start;  // screen
    Hit hit;       // what was under the press
    // MoveNodes
    ImVec2 offset{0.0f, 0.0f};       // graph units
    bool collapseSelection = false;  // a click on a selected node selects only it on release
    // Wire
    sg::SlotRef source;
    std::optional<sg::SlotRef> pickedFrom;  // the input the wire was picked up from
    std::optional<sg::NodeId> pickedVia;    // a hidden Transform that goes with it
    std::optional<sg::SlotRef> snapped;     // the input it would connect to now
    std::string refusal;                    // why the input under the mouse would refuse it
    bool additive = false;                  // Rectangle: keeps the selection
};

enum class MenuKind { None, Node, Slot, HiddenTransform };
struct ContextMenu {
    MenuKind kind = MenuKind::None;
    sg::NodeId node = sg::kNoNode;
    sg::SlotRef slot;
    bool output = false;
};

struct PublishForm {
    sg::SlotRef slot;
    std::string name;
    bool useRange = false;
    float min = 0.0f, max = 1.0f;
    bool offerRange = false;  // float slots at the top level get a slider range
};

struct GraphEditorState {
    // Navigation and selection.
    std::vector<sg::NodeId> path;
    std::map<sg::NodeId, ViewTransform> views;  // per scope
    std::set<sg::NodeId> selection;
    bool showTransforms = true;
    bool showCode = false, showVariants = false;
    // The last frame.
    ScreenRect canvas;
    ViewTransform view;
    ScopeGeometry geometry;
    std::map<sg::NodeId, std::vector<const sg::Diagnostic*>> problems;  // by node in scope
    bool panelActive = false;  // the mouse is over the panel, or it has focus
    // Input.
    Gesture gesture;
    int pressCount = 0;  // left presses so far: one value-editing press is one undo step
    ImGuiID textEditId = 0;
    sg::SlotRef textEditTarget;  // the slot or setting the text field edits
    std::string textEditBuffer;
    // Popups.
    ContextMenu menu;
    std::string search;
    bool addNodePopupOpen = false;  // in the last frame
    sg::Vec2 addAt;                 // where the add-node popup adds, graph units
    PublishForm publish;
    sg::NodeId renaming = sg::kNoNode;
    std::string renameBuffer;
    const char* openPopup = nullptr;  // opened in the canvas's id scope next
    // Previews: which output each node's shows, Preview on object as the host does it (the
    // last frame's GraphView::onObject) and a request for it this frame.
    std::map<sg::NodeId, std::string> previewOutputs;
    OnObjectRequest onObject;
    std::string onObjectTarget;
    std::optional<OnObjectRequest> onObjectRequest;
    std::map<std::string, ImVec2> menuItems;  // the open context menu's items, by label
    // Messages and queued edits.
    std::string toast;
    double toastUntil = 0.0;
    std::vector<Edit> edits;

    sg::NodeId scope() const { return path.empty() ? sg::kNoNode : path.back(); }
    ViewTransform& scopeView() { return views[scope()]; }
    ImVec2 screen(ImVec2 graph) const { return toScreen(view, canvas.min, graph); }
    float zoom() const { return view.zoom; }
    void queue(sg::Operation operation, bool selectCreated = false, std::string coalesce = {}) {
        Edit edit;
        edit.operation = std::move(operation);
        edit.selectCreated = selectCreated;
        edit.coalesce = std::move(coalesce);
        edits.push_back(std::move(edit));
    }
    void showToast(std::string text);
};

// [SECTION] The parts of a frame
// graph_editor_draw.cpp
void drawGrid(GraphEditorState& s);
void drawWires(GraphEditorState& s);
void drawNodes(GraphEditorState& s, const GraphSession& session, const GraphView& view);
void drawGestureOverlay(GraphEditorState& s);
void drawToast(GraphEditorState& s);
void drawHoverTooltip(GraphEditorState& s, const Hit& hit);
// graph_editor_input.cpp
void handleMouse(GraphEditorState& s, const GraphSession& session, const Hit& hit,
                 bool canvasHovered);
void handleKeys(GraphEditorState& s, const GraphSession& session);
void frameNodes(GraphEditorState& s, bool selectionOnly, float maxZoom = 1.5f);
// How a graph opens: all of it framed, but never below the zoom where node titles are
// kReadableTitlePixels high; a graph too large for that opens centred on its Output node.
void frameForReading(GraphEditorState& s);
void deleteSelection(GraphEditorState& s);
void duplicateSelection(GraphEditorState& s, const GraphSession& session);
void copySelection(GraphEditorState& s, const GraphSession& session);
void groupSelection(GraphEditorState& s);
void ungroupSelection(GraphEditorState& s, const GraphSession& session);
void openAddNodePopup(GraphEditorState& s, ImVec2 screen);
// graph_editor_menus.cpp
void drawHeader(GraphEditorState& s, const GraphSession& session, const GraphView& view);
void drawPopups(GraphEditorState& s, const GraphSession& session);
// P (Shift+P: unlit) on the node under the mouse, else the one selected: Preview on object,
// or back when it is that node's already (or there is no node).
void togglePreviewOnObject(GraphEditorState& s, sg::NodeId node, bool lit);
void drawTextWindows(GraphEditorState& s, const GraphView& view, const void* id);
std::vector<const sg::NodeDefinition*> searchNodes(const sg::NodeLibrary& library,
                                                   const std::string& text);

}  // namespace loom::plugin::ui
