// Mouse gestures and keyboard shortcuts, turned into queued sg operations. Wires go from an
// output to an input only, snapping to the nearest compatible input; a wire is picked up at
// its input (thesis §5.1). Moving nodes is one Move (a Batch of them) when the drag ends.
#include <algorithm>
#include <cfloat>
#include <cmath>

#include "graph_editor_internal.h"

namespace loom::plugin::ui {
namespace {

constexpr sg::Vec2 kDuplicateOffset{30.0, 30.0};

ImVec2 mousePos() {
    return ImGui::GetIO().MousePos;
}

sg::Vec2 toVec2(ImVec2 p) {
    return {double(p.x), double(p.y)};
}

const NodeBox* boxAt(const GraphEditorState& s, const Hit& hit) {
    return hit.box < 0 ? nullptr : &s.geometry.boxes[size_t(hit.box)];
}

std::vector<sg::NodeId> selectedNodes(const GraphEditorState& s) {
    std::vector<sg::NodeId> ids;
    for (sg::NodeId id : s.selection) {
        if (s.geometry.find(id)) ids.push_back(id);
    }
    return ids;
}

// [SECTION] Selection and moving nodes
void pressNode(GraphEditorState& s, const NodeBox& box, bool drag) {
    const ImGuiIO& io = ImGui::GetIO();
    bool additive = io.KeyShift || io.KeyCtrl;
    bool selected = s.selection.count(box.id) > 0;
    if (additive) {
        if (selected) {
            s.selection.erase(box.id);
        } else {
            s.selection.insert(box.id);
        }
    } else if (!selected) {
        s.selection = {box.id};
    }
    if (!drag || !s.selection.count(box.id)) return;
    s.gesture.kind = GestureKind::MoveNodes;
    s.gesture.collapseSelection = !additive && selected && s.selection.size() > 1;
}

void finishMove(GraphEditorState& s, const sg::Document& document) {
    ImVec2 offset = s.gesture.offset;
    if (offset.x == 0.0f && offset.y == 0.0f) {
        if (s.gesture.collapseSelection) s.selection = {s.gesture.hit.node()};
        return;
    }
    sg::op::Batch moves;
    for (sg::NodeId id : selectedNodes(s)) {
        auto it = document.layout.nodes.find(id);
        if (it == document.layout.nodes.end()) continue;
        sg::Vec2 p = it->second.position;
        moves.steps.push_back(sg::op::Move{id, {p.x + offset.x, p.y + offset.y}});
    }
    if (moves.steps.size() == 1) {
        s.queue(std::move(moves.steps.front()));
    } else if (!moves.steps.empty()) {
        s.queue(std::move(moves));
    }
}

void updateMove(GraphEditorState& s, const sg::Document& document) {
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Left) ||
        ImGui::IsMouseReleased(ImGuiMouseButton_Left)) {
        ImVec2 delta = ImGui::GetMouseDragDelta(ImGuiMouseButton_Left);
        s.gesture.offset = {delta.x / s.zoom(), delta.y / s.zoom()};
    }
    if (!ImGui::IsMouseReleased(ImGuiMouseButton_Left)) return;
    finishMove(s, document);
    s.gesture = {};
}

void finishRectangle(GraphEditorState& s) {
    ImVec2 a = s.gesture.start, b = mousePos();
    ImVec2 lo{std::min(a.x, b.x), std::min(a.y, b.y)}, hi{std::max(a.x, b.x), std::max(a.y, b.y)};
    for (const auto& box : s.geometry.boxes) {
        if (box.kind != BoxKind::Node) continue;
        ImVec2 p = s.screen(box.position), q = s.screen(box.max());
        bool overlaps = p.x <= hi.x && q.x >= lo.x && p.y <= hi.y && q.y >= lo.y;
        if (overlaps) s.selection.insert(box.id);
    }
}

// [SECTION] Wires
// A hidden Transform on a picked-up wire goes with it when nothing else reads it.
std::optional<sg::NodeId> removableVia(const sg::Document& document, const WireShape& wire) {
    if (wire.via.size() != 1) return std::nullopt;
    sg::NodeId via = wire.via.front();
    int readers = 0;
    sg::NodeId scope = sg::scopeOf(document.graph, via);
    for (const auto& node : *sg::scopeNodes(document.graph, scope)) {
        for (const auto& slot : node.inputs) {
            readers += slot.connection && slot.connection->source.node == via;
        }
    }
    if (const sg::Node* owner = sg::findNode(document.graph, scope)) {
        for (const auto& slot : owner->outputs)
            readers += slot.connection && slot.connection->source.node == via;
    }
    return readers == 1 ? std::optional<sg::NodeId>(via) : std::nullopt;
}

void pressSlot(GraphEditorState& s, const sg::Document& document, const Hit& hit) {
    if (hit.output) {
        s.gesture.kind = GestureKind::Wire;
        s.gesture.source = hit.slot;
        return;
    }
    for (const auto& wire : s.geometry.wires) {
        if (wire.target != hit.slot) continue;
        s.gesture.kind = GestureKind::Wire;
        s.gesture.source = wire.source;
        s.gesture.pickedFrom = hit.slot;
        s.gesture.pickedVia = removableVia(document, wire);
        return;
    }
}

// What the input under the mouse says to the wire, when it would refuse it.
std::string refusalAt(const GraphEditorState& s, const SlotBox& source, const Hit& hover) {
    if (hover.kind != HitKind::Slot || hover.output) return {};
    const SlotBox* target = s.geometry.findSlot(hover.slot, false);
    if (!target || mayConnect(source, *target)) return {};
    if (target->published) return "'" + target->name + "' is published: unpublish it to connect it";
    if (source.newSlot || target->newSlot) return "a new group slot connects to a node inside";
    if (source.ref.node == target->ref.node) return "a node cannot read its own output";
    sg::Compatibility c = sg::compatibility(source.type, target->type);
    std::string reason = c.reason.empty() ? "the types do not match" : std::string(c.reason);
    return "a " + std::string(sg::typeName(source.type)) + " cannot connect into a " +
           std::string(sg::typeName(target->type)) + ": " + reason;
}

// [SECTION] Wires onto the edges: new group slots
// A name for a new slot of `group` as sg gives one: `base`, "base 2", ...
std::string freeSlotName(const sg::Node& group, const std::string& base) {
    std::string name = base;
    for (int n = 2; group.findSlot(name); ++n) name = base + " " + std::to_string(n);
    return name;
}

// A new input of `group`, wired from `source` outside it. sg has no operation that adds a bare
// group slot, so the group's scope is put back as it is with one more input (RestoreScope, the
// inverse of structural edits) and then wired.
std::vector<sg::Operation> addGroupInput(const sg::Document& document, const sg::Node& group,
                                         const sg::SlotRef& source) {
    std::string name = freeSlotName(group, source.slot);
    sg::op::RestoreScope scope{group.id,      group.children,        group.inputs,
                               group.outputs, document.graph.nextId, {}};
    scope.inputs.push_back(sg::makeGroupSlot(name, sg::Direction::Input));
    for (const auto& child : group.children) {
        for (sg::NodeId id : sg::subtreeIds(child)) {
            auto it = document.layout.nodes.find(id);
            if (it != document.layout.nodes.end()) scope.layout[id] = it->second;
        }
    }
    return {std::move(scope), sg::op::Connect{source, {group.id, name}}};
}

// What a wire adds when it is dropped on an edge's empty slot or the group outputs edge (a group
// output: its source is published onto the group), comes from the group inputs' empty slot (a
// group input feeding `target`: the input is published), or is dropped on a group node's body
// (a new input of that group). Nothing when it is none of these.
std::vector<sg::Operation> newGroupSlot(const GraphEditorState& s, const sg::Document& document,
                                        const std::optional<sg::SlotRef>& target,
                                        const Hit& hover) {
    const Gesture& g = s.gesture;
    if (g.source.slot.empty()) {
        if (!target || target->node == s.scope()) return {};
        const sg::Node* reader = sg::findNode(document.graph, target->node);
        const sg::Slot* slot = reader ? reader->findSlot(target->slot) : nullptr;
        std::vector<sg::Operation> steps;
        if (slot && slot->connection) steps.push_back(sg::op::Disconnect{*target});
        steps.push_back(sg::op::Publish{*target, target->slot, std::nullopt});
        return steps;
    }
    const NodeBox* box = boxAt(s, hover);
    bool onBody = !target && box && hover.kind != HitKind::Slot;
    bool onOutputs = target ? target->node == s.scope() && target->slot.empty()
                            : onBody && box->kind == BoxKind::GroupOutputs;
    if (onOutputs && g.source.node != s.scope())
        return {sg::op::Publish{g.source, g.source.slot, std::nullopt}};
    if (onBody && box->isGroup() && box->id != g.source.node)
        return addGroupInput(document, *box->node, g.source);
    return {};
}

void dropWire(GraphEditorState& s, const sg::Document& document, const Hit& hover) {
    const Gesture& g = s.gesture;
    std::optional<sg::SlotRef> target = g.snapped;
    if (!target && hover.kind == HitKind::Slot && !hover.output) {
        target = hover.slot;  // refused by the editor's guess: let sg say why
    }
    if (target && g.pickedFrom && *target == *g.pickedFrom) return;
    sg::op::Batch batch;
    if (g.pickedFrom) {
        batch.steps.push_back(sg::op::Disconnect{*g.pickedFrom});
        if (g.pickedVia) batch.steps.push_back(sg::op::RemoveNodes{{*g.pickedVia}});
    }
    std::vector<sg::Operation> adds = newGroupSlot(s, document, target, hover);
    if (!adds.empty()) {
        for (auto& step : adds) batch.steps.push_back(std::move(step));
    } else if (target && (target->slot.empty() || g.source.slot.empty())) {
        if (!g.refusal.empty()) s.showToast(g.refusal);  // no slot for sg to name
    } else if (target) {
        const sg::Node* reader = sg::findNode(document.graph, target->node);
        const sg::Slot* slot = reader ? reader->findSlot(target->slot) : nullptr;
        bool same =
            slot && slot->connection && slot->connection->source == g.source && !g.pickedFrom;
        if (same) return;
        batch.steps.push_back(sg::op::Connect{g.source, *target});
    }
    if (batch.steps.size() == 1) {
        s.queue(std::move(batch.steps.front()));
    } else if (!batch.steps.empty()) {
        s.queue(std::move(batch));
    }
}

void updateWire(GraphEditorState& s, const sg::Document& document, const Hit& hover) {
    Gesture& g = s.gesture;
    const SlotBox* source = s.geometry.findSlot(g.source, true);
    if (!source) {
        g = {};
        return;
    }
    const SlotBox* snapped = snapTarget(s.geometry, s.view, s.canvas.min, *source, mousePos());
    g.snapped = snapped ? std::optional<sg::SlotRef>(snapped->ref) : std::nullopt;
    g.refusal = snapped ? std::string() : refusalAt(s, *source, hover);
    if (!ImGui::IsMouseReleased(ImGuiMouseButton_Left)) return;
    dropWire(s, document, hover);
    s.gesture = {};
}

// [SECTION] Right button, pan and zoom
void openContextMenu(GraphEditorState& s, const Hit& hit, ImVec2 at) {
    const NodeBox* box = boxAt(s, hit);
    s.menu = {};
    if (hit.kind == HitKind::HiddenTransform) {
        s.menu = {MenuKind::HiddenTransform, hit.node(), {}, false};
    } else if (hit.kind == HitKind::Slot && box && !hit.slot.slot.empty()) {
        s.menu = {MenuKind::Slot, hit.node(), hit.slot, hit.output};
    } else if (box && box->kind == BoxKind::Node) {
        if (!s.selection.count(box->id)) s.selection = {box->id};
        s.menu = {MenuKind::Node, box->id, {}, false};
    } else if (!box) {
        openAddNodePopup(s, at);
        return;
    }
    if (s.menu.kind != MenuKind::None) s.openPopup = "##graph-menu";
}

void updateRightPress(GraphEditorState& s) {
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Right)) {
        s.gesture.kind = GestureKind::Pan;  // a right drag pans
        return;
    }
    if (!ImGui::IsMouseReleased(ImGuiMouseButton_Right)) return;
    Gesture press = s.gesture;
    s.gesture = {};
    openContextMenu(s, press.hit, press.start);
}

void updatePan(GraphEditorState& s) {
    ViewTransform& view = s.scopeView();
    view.pan.x += ImGui::GetIO().MouseDelta.x;
    view.pan.y += ImGui::GetIO().MouseDelta.y;
    if (!ImGui::IsMouseDown(s.gesture.button)) s.gesture = {};
}

void zoomAt(GraphEditorState& s, ImVec2 mouse, float wheel) {
    ViewTransform& view = s.scopeView();
    ImVec2 graph = toGraph(view, s.canvas.min, mouse);
    view.zoom = std::clamp(view.zoom * std::pow(1.15f, wheel), kMinZoom, kMaxZoom);
    view.pan = {mouse.x - s.canvas.min.x - graph.x * view.zoom,
                mouse.y - s.canvas.min.y - graph.y * view.zoom};
}

void pressLeft(GraphEditorState& s, const sg::Document& document, const Hit& hit) {
    const NodeBox* box = boxAt(s, hit);
    const ImGuiIO& io = ImGui::GetIO();
    s.gesture = {};
    s.gesture.start = mousePos();
    s.gesture.hit = hit;
    switch (hit.kind) {
        case HitKind::Slot: pressSlot(s, document, hit); break;
        case HitKind::ModeButton: {
            sg::NodeLayout layout = document.layout.nodes.at(box->id);
            layout.mode = layout.mode == sg::WindowMode::Minimized ? sg::WindowMode::Normal
                          : layout.mode == sg::WindowMode::Normal  ? sg::WindowMode::Maximized
                                                                   : sg::WindowMode::Minimized;
            s.queue(sg::op::SetLayout{box->id, layout});
            break;
        }
        case HitKind::Title:
        case HitKind::Body:
            if (box->kind == BoxKind::Node) pressNode(s, *box, hit.kind == HitKind::Title);
            break;
        case HitKind::HiddenTransform: break;
        case HitKind::None:
            s.gesture.kind = GestureKind::Rectangle;
            s.gesture.additive = io.KeyShift || io.KeyCtrl;
            if (!s.gesture.additive) s.selection.clear();
            break;
    }
}

// A double-click on a group enters it; elsewhere it is a click like any other.
bool enteredGroup(GraphEditorState& s, const Hit& hit) {
    const NodeBox* box = boxAt(s, hit);
    if (!ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left) || !box || !box->isGroup())
        return false;
    if (hit.kind != HitKind::Title && hit.kind != HitKind::Body) return false;
    s.gesture = {};
    s.path.push_back(box->id);
    s.selection.clear();
    return true;
}

// [SECTION] Keys
// Letters without an ImGuiKey_ read their GLFW key code (the ASCII capital).
bool pressed(int key, bool repeat = false) {
    return ImGui::IsKeyPressed(key, repeat);
}

bool pressedNamed(ImGuiKey key, bool repeat = false) {
    int index = ImGui::GetKeyIndex(key);
    return index >= 0 && ImGui::IsKeyPressed(index, repeat);
}

void queueKind(GraphEditorState& s, Edit::Kind kind) {
    Edit edit;
    edit.kind = kind;
    s.edits.push_back(std::move(edit));
}

void pasteClipboard(GraphEditorState& s) {
    const char* text = ImGui::GetClipboardText();
    if (!text || !*text) return;
    Edit edit;
    edit.kind = Edit::Kind::Paste;
    edit.clipboard = text;
    ImVec2 mouse = mousePos();
    bool inside = mouse.x >= s.canvas.min.x && mouse.y >= s.canvas.min.y &&
                  mouse.x <= s.canvas.max.x && mouse.y <= s.canvas.max.y;
    if (inside) edit.at = toVec2(toGraph(s.view, s.canvas.min, mouse));
    edit.selectCreated = true;
    s.edits.push_back(std::move(edit));
}

void editingKeys(GraphEditorState& s, const GraphSession& session) {
    const ImGuiIO& io = ImGui::GetIO();
    if (io.KeyCtrl && pressedNamed(ImGuiKey_Z, true))
        queueKind(s, io.KeyShift ? Edit::Kind::Redo : Edit::Kind::Undo);
    if (io.KeyCtrl && pressedNamed(ImGuiKey_Y, true)) queueKind(s, Edit::Kind::Redo);
    if (io.KeyCtrl && pressedNamed(ImGuiKey_A)) {
        for (const auto& box : s.geometry.boxes) {
            if (box.kind == BoxKind::Node) s.selection.insert(box.id);
        }
    }
    if (io.KeyCtrl && pressedNamed(ImGuiKey_C)) copySelection(s, session);
    if (io.KeyCtrl && pressedNamed(ImGuiKey_V)) pasteClipboard(s);
    if (io.KeyCtrl && pressed('D')) duplicateSelection(s, session);
    if (io.KeyCtrl && pressed('G')) {
        if (io.KeyShift) {
            ungroupSelection(s, session);
        } else {
            groupSelection(s);
        }
    }
    if (!io.KeyCtrl && (pressedNamed(ImGuiKey_Delete) || pressedNamed(ImGuiKey_Backspace))) {
        deleteSelection(s);
    }
}

// Keys that open the search or drop the selection wait for open popups to close (Escape closes
// them first) and for the gesture to end.
void viewKeys(GraphEditorState& s) {
    const ImGuiIO& io = ImGui::GetIO();
    if (io.KeyCtrl) return;
    if (pressed('F')) frameNodes(s, true);
    if (pressedNamed(ImGuiKey_Home)) frameNodes(s, false);
    bool popupOpen = ImGui::IsPopupOpen(nullptr, ImGuiPopupFlags_AnyPopupId);
    if (popupOpen || s.gesture.kind != GestureKind::None) return;
    // Shift+Space is the editor's (it maximizes the panel).
    bool space = pressedNamed(ImGuiKey_Space) && !ImGui::GetIO().KeyShift;
    if (space || pressedNamed(ImGuiKey_Tab)) {
        ImVec2 mouse = mousePos();
        bool inside = mouse.x >= s.canvas.min.x && mouse.y >= s.canvas.min.y &&
                      mouse.x <= s.canvas.max.x && mouse.y <= s.canvas.max.y;
        openAddNodePopup(s, inside ? mouse : s.canvas.center());
    }
    if (pressedNamed(ImGuiKey_Escape)) s.selection.clear();
    if (pressed('P')) {
        Hit hit = hitTest(s.geometry, s.view, s.canvas.min, mousePos());
        sg::NodeId node = hit.box >= 0 && s.geometry.boxes[size_t(hit.box)].kind == BoxKind::Node
                              ? s.geometry.boxes[size_t(hit.box)].id
                          : s.selection.size() == 1 ? *s.selection.begin()
                                                    : sg::kNoNode;
        togglePreviewOnObject(s, node, !ImGui::GetIO().KeyShift);
    }
}

}  // namespace

// [SECTION] Entry points
void togglePreviewOnObject(GraphEditorState& s, sg::NodeId node, bool lit) {
    bool same = node == s.onObject.node && lit == s.onObject.lit;
    if (node == sg::kNoNode || same) {
        if (s.onObject.node != sg::kNoNode) s.onObjectRequest = OnObjectRequest{sg::kNoNode};
        return;
    }
    if (s.onObjectTarget.empty()) {
        s.showToast("Select an object in the scene to draw this node on it");
        return;
    }
    s.onObjectRequest = OnObjectRequest{node, lit};
}

void handleMouse(GraphEditorState& s, const GraphSession& session, const Hit& hit,
                 bool canvasHovered) {
    const sg::Document& document = session.document();
    if (s.gesture.kind == GestureKind::None && canvasHovered) {
        bool left = ImGui::IsMouseClicked(ImGuiMouseButton_Left);
        if (left && !enteredGroup(s, hit)) {
            pressLeft(s, document, hit);
        } else if (ImGui::IsMouseClicked(ImGuiMouseButton_Right)) {
            s.gesture = {GestureKind::RightPress, ImGuiMouseButton_Right, mousePos(), hit};
        } else if (ImGui::IsMouseClicked(ImGuiMouseButton_Middle)) {
            s.gesture = {GestureKind::Pan, ImGuiMouseButton_Middle, mousePos(), hit};
        }
        if (ImGui::GetIO().MouseWheel != 0.0f) zoomAt(s, mousePos(), ImGui::GetIO().MouseWheel);
    }
    switch (s.gesture.kind) {
        case GestureKind::MoveNodes: updateMove(s, document); break;
        case GestureKind::Wire: updateWire(s, document, hit); break;
        case GestureKind::Rectangle:
            if (ImGui::IsMouseReleased(ImGuiMouseButton_Left)) {
                finishRectangle(s);
                s.gesture = {};
            }
            break;
        case GestureKind::Pan: updatePan(s); break;
        case GestureKind::RightPress: updateRightPress(s); break;
        case GestureKind::None: break;
    }
}

void handleKeys(GraphEditorState& s, const GraphSession& session) {
    if (s.gesture.kind != GestureKind::None && pressedNamed(ImGuiKey_Escape)) {
        s.gesture = {};  // drops a wire or a rectangle; nodes being moved stay where they were
        return;
    }
    // Only a text field that has the keyboard keeps the shortcuts: it saw the keys itself. The
    // canvas (held by every gesture), a drag field or a menu do not, so a press in a frame where
    // one of them is active is not lost. ImGui 1.86 has no key ownership; io.WantTextInput says
    // a text field held the keyboard when the frame began.
    if (!s.panelActive || ImGui::GetIO().WantTextInput) return;
    editingKeys(s, session);
    viewKeys(s);
}

void frameNodes(GraphEditorState& s, bool selectionOnly, float maxZoom) {
    ImVec2 lo{FLT_MAX, FLT_MAX}, hi{-FLT_MAX, -FLT_MAX};
    for (const auto& box : s.geometry.boxes) {
        if (selectionOnly && !box.selected) continue;
        lo = {std::min(lo.x, box.position.x), std::min(lo.y, box.position.y)};
        hi = {std::max(hi.x, box.max().x), std::max(hi.y, box.max().y)};
    }
    if (lo.x > hi.x) return;
    const float margin = 40.0f;
    ImVec2 canvas{s.canvas.max.x - s.canvas.min.x, s.canvas.max.y - s.canvas.min.y};
    float zoom = std::min((canvas.x - 2 * margin) / std::max(hi.x - lo.x, 1.0f),
                          (canvas.y - 2 * margin) / std::max(hi.y - lo.y, 1.0f));
    ViewTransform& view = s.scopeView();
    view.zoom = std::clamp(zoom, kMinZoom, maxZoom);
    view.pan = {canvas.x * 0.5f - (lo.x + hi.x) * 0.5f * view.zoom,
                canvas.y * 0.5f - (lo.y + hi.y) * 0.5f * view.zoom};
}

void frameForReading(GraphEditorState& s) {
    frameNodes(s, false, 1.0f);
    // Node titles are drawn at the font's size times the zoom.
    float baseFont = ImGui::GetFont()->FontSize * ImGui::GetIO().FontGlobalScale;
    float readable = kReadableTitlePixels / std::max(baseFont, 1.0f);
    ViewTransform& view = s.scopeView();
    if (view.zoom >= readable) return;
    view.zoom = readable;
    // Too large to show whole at that zoom: centred on the Output node (else on the middle).
    ImVec2 lo{FLT_MAX, FLT_MAX}, hi{-FLT_MAX, -FLT_MAX};
    for (const auto& box : s.geometry.boxes) {
        lo = {std::min(lo.x, box.position.x), std::min(lo.y, box.position.y)};
        hi = {std::max(hi.x, box.max().x), std::max(hi.y, box.max().y)};
    }
    ImVec2 centre{(lo.x + hi.x) * 0.5f, (lo.y + hi.y) * 0.5f};
    for (const auto& box : s.geometry.boxes)
        if (box.category == "Output")
            centre = {(box.position.x + box.max().x) * 0.5f, (box.position.y + box.max().y) * 0.5f};
    ImVec2 canvas{s.canvas.max.x - s.canvas.min.x, s.canvas.max.y - s.canvas.min.y};
    view.pan = {canvas.x * 0.5f - centre.x * view.zoom, canvas.y * 0.5f - centre.y * view.zoom};
}

void deleteSelection(GraphEditorState& s) {
    std::vector<sg::NodeId> ids = selectedNodes(s);
    if (ids.empty()) return;
    s.queue(sg::op::RemoveNodes{ids});
    s.selection.clear();
}

void copySelection(GraphEditorState& s, const GraphSession& session) {
    std::vector<sg::NodeId> ids = selectedNodes(s);
    if (ids.empty()) return;
    ImGui::SetClipboardText(copyNodes(session.document(), ids, session.file()).c_str());
}

void duplicateSelection(GraphEditorState& s, const GraphSession& session) {
    std::vector<sg::NodeId> ids = selectedNodes(s);
    if (ids.empty()) return;
    Edit edit;
    edit.kind = Edit::Kind::Paste;
    edit.clipboard = copyNodes(session.document(), ids, session.file());
    sg::Vec2 corner{DBL_MAX, DBL_MAX};
    for (sg::NodeId id : ids) {
        sg::Vec2 p = session.document().layout.nodes.at(id).position;
        corner = {std::min(corner.x, p.x), std::min(corner.y, p.y)};
    }
    edit.at = sg::Vec2{corner.x + kDuplicateOffset.x, corner.y + kDuplicateOffset.y};
    edit.selectCreated = true;
    s.edits.push_back(std::move(edit));
}

void groupSelection(GraphEditorState& s) {
    std::vector<sg::NodeId> ids = selectedNodes(s);
    if (ids.empty()) return;
    s.queue(sg::op::Group{ids, "Group"}, true);
}

void ungroupSelection(GraphEditorState& s, const GraphSession& session) {
    sg::op::Batch ungroup;
    for (sg::NodeId id : selectedNodes(s)) {
        const sg::Node* node = sg::findNode(session.document().graph, id);
        if (node && node->isGroup()) ungroup.steps.push_back(sg::op::Ungroup{id});
    }
    if (ungroup.steps.empty()) return;
    s.queue(std::move(ungroup));
    s.selection.clear();
}

void openAddNodePopup(GraphEditorState& s, ImVec2 screen) {
    s.addAt = toVec2(toGraph(s.view, s.canvas.min, screen));
    s.search.clear();
    s.openPopup = "##add-node";
}

}  // namespace loom::plugin::ui
