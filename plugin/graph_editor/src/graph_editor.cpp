// The graph editor's frame: header line, the canvas (geometry, drawing, input), popups, and
// the queued edits applied through the session at the end.
#include "plugin/graph_editor.h"

#include <algorithm>
#include <utility>

#include "graph_editor_internal.h"

namespace loom::plugin {

void ui::GraphEditorState::showToast(std::string text) {
    toast = std::move(text);
    toastUntil = ImGui::GetTime() + kToastSeconds;
}

namespace {

using ui::GestureKind;
using ui::GraphEditorState;

constexpr ImU32 kCanvasBackground = IM_COL32(28, 28, 32, 255);

// The current scope's view, without making one (a scope is framed when first drawn).
ui::ViewTransform currentView(const GraphEditorState& s) {
    auto it = s.views.find(s.scope());
    return it == s.views.end() ? ui::ViewTransform{} : it->second;
}

// [SECTION] Keeping the view state valid (an undo can remove the group being looked into)
void syncWithDocument(GraphEditorState& s, const sg::Document& document) {
    for (size_t i = 0; i < s.path.size(); ++i) {
        const sg::Node* group = sg::findNode(document.graph, s.path[i]);
        sg::NodeId parent = i == 0 ? sg::kNoNode : s.path[i - 1];
        if (!group || !group->isGroup() || sg::scopeOf(document.graph, group->id) != parent) {
            s.path.resize(i);
            s.gesture = {};
            break;
        }
    }
    std::erase_if(s.selection, [&](sg::NodeId id) {
        return !sg::findNode(document.graph, id) || sg::scopeOf(document.graph, id) != s.scope();
    });
    std::erase_if(s.previewOutputs, [&](const auto& chosen) {
        const sg::Node* node = sg::findNode(document.graph, chosen.first);
        const sg::Slot* slot = node ? node->findSlot(chosen.second) : nullptr;
        return !slot || slot->direction != sg::Direction::Output;
    });
}

// Diagnostics by the node of the current scope they belong to: a problem deep inside a group
// marks the group.
void collectProblems(GraphEditorState& s, const sg::Graph& graph, const GraphView& view) {
    s.problems.clear();
    for (const auto& d : view.diagnostics) {
        sg::NodeId id = d.node;
        while (id != sg::kNoNode && sg::scopeOf(graph, id) != s.scope())
            id = sg::scopeOf(graph, id);
        if (id != sg::kNoNode && s.geometry.find(id)) s.problems[id].push_back(&d);
    }
}

std::string firstProblem(const sg::Diagnostics& diagnostics) {
    for (const auto& d : diagnostics) {
        if (d.severity == sg::Severity::Error) return d.message;
    }
    return diagnostics.empty() ? "the edit was refused" : diagnostics.front().message;
}

// [SECTION] Applying the frame's edits
void selectCreated(GraphEditorState& s, const sg::Document& document,
                   const std::vector<sg::NodeId>& created) {
    std::set<sg::NodeId> selection;
    for (sg::NodeId id : created) {
        if (sg::findNode(document.graph, id) && sg::scopeOf(document.graph, id) == s.scope()) {
            selection.insert(id);
        }
    }
    if (!selection.empty()) s.selection = std::move(selection);
}

void applyEdits(GraphEditorState& s, GraphSession& session) {
    std::vector<ui::Edit> edits = std::move(s.edits);
    s.edits.clear();
    for (auto& edit : edits) {
        sg::EditResult result;
        switch (edit.kind) {
            case ui::Edit::Kind::Undo: session.undo(); continue;
            case ui::Edit::Kind::Redo: session.redo(); continue;
            case ui::Edit::Kind::Paste:
                result = session.paste(edit.clipboard, s.scope(), edit.at);
                break;
            case ui::Edit::Kind::Apply:
                result = session.apply(*edit.operation, edit.coalesce);
                break;
        }
        if (!result.applied) {
            s.showToast(firstProblem(result.diagnostics));
        } else if (edit.selectCreated) {
            selectCreated(s, session.document(), result.created);
        }
    }
}

// [SECTION] The canvas
void drawCanvas(GraphEditorState& s, GraphSession& session, const GraphView& view, ImVec2 size) {
    s.canvas = {ImGui::GetCursorScreenPos(), {}};
    s.canvas.max = {s.canvas.min.x + size.x, s.canvas.min.y + size.y};
    bool firstLook = !s.views.count(s.scope());
    ui::LayoutInputs inputs{s.scope(), s.showTransforms, &s.selection, {0.0f, 0.0f}};
    if (s.gesture.kind == GestureKind::MoveNodes) inputs.dragOffset = s.gesture.offset;
    if (s.textEditId != 0) {
        inputs.typing = s.textEditTarget;
        inputs.typed = &s.textEditBuffer;
    }
    s.geometry = ui::layoutScope(session.document(), session.library(), inputs);
    s.view = s.scopeView();
    if (firstLook) ui::frameForReading(s);  // all of it, if readable
    s.view = s.scopeView();
    ImGui::SetWindowFontScale(s.view.zoom);
    ImGui::GetWindowDrawList()->AddRectFilled(s.canvas.min, s.canvas.max, kCanvasBackground);
    collectProblems(s, session.document().graph, view);
    ui::Hit hit = ui::hitTest(s.geometry, s.view, s.canvas.min, ImGui::GetIO().MousePos);
    ui::drawGrid(s);
    ui::drawWires(s);
    ui::drawNodes(s, session, view);
    ui::drawGestureOverlay(s);
    ImGui::SetCursorScreenPos(s.canvas.min);
    ImGui::InvisibleButton("##canvas", size,
                           ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                               ImGuiButtonFlags_MouseButtonMiddle);
    bool hovered = ImGui::IsItemHovered();
    if (hovered && s.gesture.kind == GestureKind::None) ui::drawHoverTooltip(s, hit);
    ui::handleMouse(s, session, hit, hovered);
    ui::handleKeys(s, session);
    ui::drawToast(s);
    ui::drawPopups(s, session);
}

}  // namespace

// [SECTION] GraphEditor
GraphEditor::GraphEditor() : mState(std::make_unique<ui::GraphEditorState>()) {}
GraphEditor::~GraphEditor() = default;

void GraphEditor::draw(GraphSession& session, const GraphView& view) {
    GraphEditorState& s = *mState;
    syncWithDocument(s, session.document());
    s.onObject = view.onObject;
    s.onObjectTarget = view.onObjectTarget;
    // The keys are the graph's with the mouse over it, or with it focused and the mouse over
    // no other window (the scene view's keys act while the mouse is over the scene).
    s.panelActive = ImGui::IsWindowHovered(ImGuiHoveredFlags_ChildWindows) ||
                    (ImGui::IsWindowFocused(ImGuiFocusedFlags_ChildWindows) &&
                     !ImGui::IsWindowHovered(ImGuiHoveredFlags_AnyWindow));
    if (ImGui::IsMouseClicked(ImGuiMouseButton_Left)) ++s.pressCount;
    ui::drawHeader(s, session, view);
    ImVec2 size = ImGui::GetContentRegionAvail();
    size = {std::max(size.x, 64.0f), std::max(size.y, 64.0f)};
    ImGuiWindowFlags flags =
        ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse | ImGuiWindowFlags_NoMove;
    ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, {0.0f, 0.0f});
    bool open = ImGui::BeginChild("##graph-canvas", size, false, flags);
    ImGui::PopStyleVar();  // read by BeginChild only: popups keep their padding
    if (open) drawCanvas(s, session, view, size);
    ImGui::EndChild();
    ui::drawTextWindows(s, view, this);
    applyEdits(s, session);
}

void GraphEditor::reset() {
    *mState = ui::GraphEditorState{};
}

std::string GraphEditor::previewOutput(sg::NodeId node) const {
    auto it = mState->previewOutputs.find(node);
    return it == mState->previewOutputs.end() ? std::string() : it->second;
}

const std::map<sg::NodeId, std::string>& GraphEditor::previewOutputs() const {
    return mState->previewOutputs;
}

void GraphEditor::setPreviewOutput(sg::NodeId node, std::string output) {
    if (output.empty())
        mState->previewOutputs.erase(node);
    else
        mState->previewOutputs[node] = std::move(output);
}

std::optional<OnObjectRequest> GraphEditor::takeOnObjectRequest() {
    return std::exchange(mState->onObjectRequest, std::nullopt);
}

sg::NodeId GraphEditor::scope() const {
    return mState->scope();
}

const std::vector<sg::NodeId>& GraphEditor::path() const {
    return mState->path;
}

void GraphEditor::enterGroup(sg::NodeId group) {
    mState->path.push_back(group);
    mState->selection.clear();
    mState->gesture = {};
}

void GraphEditor::leaveTo(size_t depth) {
    if (depth < mState->path.size()) mState->path.resize(depth);
    mState->selection.clear();
    mState->gesture = {};
}

const std::set<sg::NodeId>& GraphEditor::selection() const {
    return mState->selection;
}

void GraphEditor::select(std::set<sg::NodeId> nodes) {
    mState->selection = std::move(nodes);
}

bool GraphEditor::showTransforms() const {
    return mState->showTransforms;
}

void GraphEditor::setShowTransforms(bool show) {
    mState->showTransforms = show;
}

float GraphEditor::zoom() const {
    return currentView(*mState).zoom;
}

std::string GraphEditor::toast() const {
    return mState->toast;
}

bool GraphEditor::addNodePopupOpen() const {
    return mState->addNodePopupOpen;
}

// [SECTION] Where things were drawn (the geometry of the last frame, the view as it is now)
std::optional<ImVec2> GraphEditor::slotScreenPosition(sg::NodeId node, const std::string& slot,
                                                      bool output) const {
    const ui::SlotBox* box = mState->geometry.findSlot({node, slot}, output);
    if (!box) return std::nullopt;
    return graphToScreen({box->anchor.x, box->anchor.y});
}

std::optional<ScreenRect> GraphEditor::nodeScreenRect(sg::NodeId node) const {
    const ui::NodeBox* box = mState->geometry.find(node);
    if (!box) return std::nullopt;
    return ScreenRect{graphToScreen({box->position.x, box->position.y}),
                      graphToScreen({box->max().x, box->max().y})};
}

std::optional<ScreenRect> GraphEditor::settingScreenRect(sg::NodeId node,
                                                         const std::string& setting) const {
    const ui::NodeBox* box = mState->geometry.find(node);
    if (!box || box->mode == sg::WindowMode::Minimized || box->thin) return std::nullopt;
    for (const auto& row : box->settings) {
        if (row.name != setting) continue;
        double x = box->position.x + ui::kLabelInset + ui::textWidth(row.name) + ui::kPadding;
        double y = box->position.y + row.y;
        return ScreenRect{graphToScreen({x, y}),
                          graphToScreen({box->max().x - ui::kPadding, y + row.height})};
    }
    return std::nullopt;
}

std::optional<ScreenRect> GraphEditor::valueScreenRect(sg::NodeId node,
                                                       const std::string& input) const {
    const ui::NodeBox* box = mState->geometry.find(node);
    if (!box || box->mode == sg::WindowMode::Minimized || box->thin || !box->node)
        return std::nullopt;
    const sg::Slot* model = box->node->findSlot(input);
    for (const auto& slot : box->inputs) {
        if (slot.name != input || slot.connected || !model) continue;
        double x = box->position.x + box->editorX, y = box->position.y + slot.rowY;
        double width = ui::editorWidth(ui::valueEditorFor(*model));
        return ScreenRect{graphToScreen({x, y}), graphToScreen({x + width, y + ui::kRowHeight})};
    }
    return std::nullopt;
}

std::optional<ImVec2> GraphEditor::titleBarScreenPosition(sg::NodeId node) const {
    const ui::NodeBox* box = mState->geometry.find(node);
    if (!box) return std::nullopt;
    return graphToScreen(
        {box->position.x + ui::kPadding * 2.0, box->position.y + ui::kTitleHeight * 0.5});
}

std::optional<ImVec2> GraphEditor::modeButtonScreenPosition(sg::NodeId node) const {
    const ui::NodeBox* box = mState->geometry.find(node);
    if (!box) return std::nullopt;
    double x = box->max().x - ui::kPadding - ui::kModeButtonSize * 0.5;
    return graphToScreen({x, box->position.y + ui::kTitleHeight * 0.5});
}

std::optional<ImVec2> GraphEditor::menuItemScreenPosition(const std::string& label) const {
    auto it = mState->menuItems.find(label);
    if (it == mState->menuItems.end()) return std::nullopt;
    return it->second;
}

ImVec2 GraphEditor::graphToScreen(sg::Vec2 position) const {
    return ui::toScreen(currentView(*mState), mState->canvas.min,
                        {float(position.x), float(position.y)});
}

sg::Vec2 GraphEditor::screenToGraph(ImVec2 position) const {
    ImVec2 graph = ui::toGraph(currentView(*mState), mState->canvas.min, position);
    return {graph.x, graph.y};
}

ScreenRect GraphEditor::canvasRect() const {
    return mState->canvas;
}

}  // namespace loom::plugin
