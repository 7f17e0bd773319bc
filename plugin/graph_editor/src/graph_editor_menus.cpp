// The header line (the path of groups, the graph's name in its cost color, the toolbar), the
// add-node search, the context menus of nodes, slots and hidden Transforms, and the windows
// with the generated code and the variant list.
#include <algorithm>
#include <cctype>
#include <cfloat>
#include <cstdio>
#include <map>
#include <tuple>

#include "graph_editor_internal.h"

#include <imgui_stdlib.h>  // after imgui.h

namespace loom::plugin::ui {
namespace {

std::string lower(std::string text) {
    for (char& c : text) c = char(std::tolower(static_cast<unsigned char>(c)));
    return text;
}

// Best first: the type itself, a type that starts with the text, contains it, an alias, the
// category.
int rank(const sg::NodeDefinition& definition, const std::string& needle) {
    std::string type = lower(definition.type);
    if (type == needle) return 0;
    if (type.rfind(needle, 0) == 0) return 1;
    if (type.find(needle) != std::string::npos) return 2;
    for (const auto& alias : definition.aliases) {
        if (lower(alias).find(needle) != std::string::npos) return 3;
    }
    return 4;
}

// [SECTION] Header
void drawPath(GraphEditorState& s, const GraphSession& session, const GraphView& view) {
    ImGui::PushStyleColor(ImGuiCol_Button, IM_COL32(0, 0, 0, 0));
    ImGui::PushStyleColor(ImGuiCol_Text, costColor(view.cost));
    if (ImGui::SmallButton((view.name + "##path-root").c_str())) s.path.clear();
    ImGui::PopStyleColor();
    if (ImGui::IsItemHovered() && view.cost != GraphView::Cost::Unknown) {
        static const char* kCostText[] = {"", "runs fast on all hardware",
                                          "runs on all hardware, maybe slowly",
                                          "may not run on all hardware"};
        ImGui::SetTooltip("%s", kCostText[int(view.cost)]);
    }
    for (size_t depth = 0; depth < s.path.size(); ++depth) {
        const sg::Node* group = sg::findNode(session.document().graph, s.path[depth]);
        ImGui::SameLine(0.0f, 2.0f);
        ImGui::TextDisabled(">");
        ImGui::SameLine(0.0f, 2.0f);
        std::string label = (group ? group->title() : "?") + "##path" + std::to_string(depth);
        if (ImGui::SmallButton(label.c_str())) s.path.resize(depth + 1);
    }
    ImGui::PopStyleColor();
}

void drawToolbar(GraphEditorState& s, const GraphSession& session) {
    ImGui::SameLine(0.0f, 24.0f);
    ImGui::BeginDisabled(!session.canUndo());
    if (ImGui::SmallButton("Undo")) s.edits.push_back({Edit::Kind::Undo});
    if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled) && session.canUndo()) {
        ImGui::SetTooltip("Undo %s (Ctrl+Z)", session.undoText().c_str());
    }
    ImGui::EndDisabled();
    ImGui::SameLine();
    ImGui::BeginDisabled(!session.canRedo());
    if (ImGui::SmallButton("Redo")) s.edits.push_back({Edit::Kind::Redo});
    if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled) && session.canRedo()) {
        ImGui::SetTooltip("Redo %s (Ctrl+Shift+Z)", session.redoText().c_str());
    }
    ImGui::EndDisabled();
    ImGui::SameLine(0.0f, 16.0f);
    ImGui::Checkbox("Show transforms", &s.showTransforms);
    ImGui::SameLine();
    if (ImGui::SmallButton("Code")) s.showCode = !s.showCode;
    ImGui::SameLine();
    if (ImGui::SmallButton("Variants")) s.showVariants = !s.showVariants;
}

// [SECTION] The add-node search
void addNode(GraphEditorState& s, const GraphSession& session,
             const sg::NodeDefinition& definition) {
    sg::op::AddNode add = sg::makeAddNode(session.library(), definition.type, s.scope(), s.addAt);
    s.queue(std::move(add), true);
    ImGui::CloseCurrentPopup();
}

void drawAddNodePopup(GraphEditorState& s, const GraphSession& session) {
    ImGui::SetNextWindowSizeConstraints({220.0f, 0.0f}, {320.0f, 420.0f});
    s.addNodePopupOpen = ImGui::BeginPopup("##add-node");
    if (!s.addNodePopupOpen) return;
    if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
    ImGui::SetNextItemWidth(-FLT_MIN);
    bool enter = ImGui::InputTextWithHint("##search", "Search nodes", &s.search,
                                          ImGuiInputTextFlags_EnterReturnsTrue);
    std::vector<const sg::NodeDefinition*> found = searchNodes(session.library(), s.search);
    if (enter && !found.empty()) {
        addNode(s, session, *found.front());
    } else if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape))) {
        ImGui::CloseCurrentPopup();
    }
    ImGui::BeginChild("##results", {0.0f, std::min(360.0f, 22.0f * float(found.size() + 4))});
    std::string category;
    for (const sg::NodeDefinition* definition : found) {
        if (definition->category != category) {
            category = definition->category;
            ImGui::TextDisabled("%s", category.c_str());
        }
        ImGui::Indent(8.0f);
        bool first = definition == found.front();
        if (ImGui::Selectable(definition->type.c_str(), first)) addNode(s, session, *definition);
        if (ImGui::IsItemHovered() && !definition->description.empty()) {
            ImGui::SetTooltip("%s", definition->description.c_str());
        }
        ImGui::Unindent(8.0f);
    }
    if (found.empty()) ImGui::TextDisabled("no node matches");
    ImGui::EndChild();
    ImGui::EndPopup();
}

// [SECTION] Context menus
void drawModeItems(GraphEditorState& s, const GraphSession& session, sg::NodeId id) {
    auto it = session.document().layout.nodes.find(id);
    if (it == session.document().layout.nodes.end()) return;
    const sg::NodeLayout& layout = it->second;
    const std::pair<const char*, sg::WindowMode> modes[] = {
        {"Minimized", sg::WindowMode::Minimized},
        {"Normal", sg::WindowMode::Normal},
        {"Maximized (preview)", sg::WindowMode::Maximized}};
    for (const auto& [label, mode] : modes) {
        if (ImGui::MenuItem(label, nullptr, layout.mode == mode) && layout.mode != mode) {
            sg::NodeLayout changed = layout;
            changed.mode = mode;
            s.queue(sg::op::SetLayout{id, changed});
        }
    }
}

void drawStageMenu(GraphEditorState& s, const sg::Node& node) {
    if (node.isGroup() || !ImGui::BeginMenu("Stage")) return;
    const std::pair<const char*, sg::Stage> stages[] = {{"Auto", sg::Stage::Either},
                                                        {"Vertex", sg::Stage::Vertex},
                                                        {"Fragment", sg::Stage::Fragment}};
    for (const auto& [label, stage] : stages) {
        if (ImGui::MenuItem(label, nullptr, node.stage == stage) && node.stage != stage) {
            s.queue(sg::op::SetStage{node.id, stage});
        }
    }
    ImGui::EndMenu();
}

// The centre of the last item drawn, remembered under `label` for scripts
// (GraphEditor::menuItemScreenPosition).
void rememberItem(GraphEditorState& s, const std::string& label) {
    ImVec2 lo = ImGui::GetItemRectMin(), hi = ImGui::GetItemRectMax();
    s.menuItems[label] = {(lo.x + hi.x) * 0.5f, (lo.y + hi.y) * 0.5f};
}

bool menuItem(GraphEditorState& s, const char* label, const char* shortcut = nullptr,
              bool selected = false, bool enabled = true) {
    bool clicked = ImGui::MenuItem(label, shortcut, selected, enabled);
    rememberItem(s, label);
    return clicked;
}

// Which output the node's preview shows (a node with more than one), and Preview on object.
void drawPreviewItems(GraphEditorState& s, const sg::Node& node) {
    if (node.outputs.empty()) return;
    auto chosen = s.previewOutputs.find(node.id);
    bool choose = node.outputs.size() > 1 && ImGui::BeginMenu("Preview output");
    if (node.outputs.size() > 1) rememberItem(s, "Preview output");
    if (choose) {
        for (const sg::Slot& slot : node.outputs) {
            bool current = chosen != s.previewOutputs.end() ? chosen->second == slot.name
                                                            : &slot == &node.outputs.front();
            bool clicked = ImGui::MenuItem(slot.name.c_str(), nullptr, current);
            rememberItem(s, "Preview output: " + slot.name);
            if (clicked && !current) s.previewOutputs[node.id] = slot.name;
        }
        ImGui::EndMenu();
    }
    bool on = s.onObject.node == node.id;
    bool can = !s.onObjectTarget.empty() || on;
    if (menuItem(s, "Preview on object", "P", on && s.onObject.lit, can))
        togglePreviewOnObject(s, node.id, true);
    if (menuItem(s, "Preview on object, unlit", "Shift+P", on && !s.onObject.lit, can))
        togglePreviewOnObject(s, node.id, false);
    if (!can && ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
        ImGui::SetTooltip("Select an object in the scene to draw this node on it");
    ImGui::Separator();
}

void drawNodeMenu(GraphEditorState& s, const GraphSession& session) {
    const sg::Node* node = sg::findNode(session.document().graph, s.menu.node);
    if (!node) return;
    ImGui::TextDisabled("%s", node->title().c_str());
    ImGui::Separator();
    drawPreviewItems(s, *node);
    drawModeItems(s, session, node->id);
    drawStageMenu(s, *node);
    if (ImGui::MenuItem("Rename...")) {
        s.renaming = node->id;
        s.renameBuffer = node->title();
        s.openPopup = "##rename";
    }
    if (isInsertedTransform(*node) && ImGui::MenuItem("Hide")) {
        sg::NodeLayout layout = session.document().layout.nodes.at(node->id);
        layout.hidden = true;
        s.queue(sg::op::SetLayout{node->id, layout});
    }
    ImGui::Separator();
    if (node->isGroup() && ImGui::MenuItem("Enter group", "double-click")) {
        s.path.push_back(node->id);
        s.selection.clear();
    }
    if (ImGui::MenuItem("Group", "Ctrl+G")) groupSelection(s);
    if (node->isGroup() && ImGui::MenuItem("Ungroup", "Ctrl+Shift+G")) ungroupSelection(s, session);
    ImGui::Separator();
    if (ImGui::MenuItem("Copy", "Ctrl+C")) copySelection(s, session);
    if (ImGui::MenuItem("Duplicate", "Ctrl+D")) duplicateSelection(s, session);
    if (ImGui::MenuItem("Delete", "Del")) deleteSelection(s);
}

void startPublish(GraphEditorState& s, const sg::Slot& slot, bool topLevel) {
    s.publish = {};
    s.publish.slot = s.menu.slot;
    s.publish.name = slot.name;
    s.publish.offerRange = topLevel && slot.type == sg::SlotType::Float;
    if (slot.range) {
        s.publish.useRange = true;
        s.publish.min = float(slot.range->min);
        s.publish.max = float(slot.range->max);
    }
    s.openPopup = "##publish";
}

void drawSlotMenu(GraphEditorState& s, const GraphSession& session) {
    const sg::Document& document = session.document();
    const sg::Node* node = sg::findNode(document.graph, s.menu.slot.node);
    const sg::Slot* slot = node ? node->findSlot(s.menu.slot.slot) : nullptr;
    if (!slot) return;
    bool edge = node->id == s.scope();  // the scope's own group slot, seen from inside
    bool topLevel = sg::scopeOf(document.graph, node->id) == sg::kNoNode && !edge;
    ImGui::TextDisabled("%s.%s", node->title().c_str(), slot->name.c_str());
    ImGui::Separator();
    bool publishable = !edge && (slot->direction == sg::Direction::Input || !topLevel);
    if (publishable && !slot->published) {
        const char* label =
            topLevel ? "Publish as material property..." : "Publish onto the group...";
        bool free = slot->direction == sg::Direction::Output || !slot->connection;
        if (ImGui::MenuItem(label, nullptr, false, free)) {
            startPublish(s, *slot, topLevel);
        }
    }
    if (!edge && slot->published && ImGui::MenuItem("Unpublish"))
        s.queue(sg::op::Unpublish{s.menu.slot});
    bool wired = slot->direction == sg::Direction::Input && slot->connection;
    if (wired && ImGui::MenuItem("Disconnect")) s.queue(sg::op::Disconnect{s.menu.slot});
}

void drawHiddenTransformMenu(GraphEditorState& s, const GraphSession& session) {
    auto it = session.document().layout.nodes.find(s.menu.node);
    if (it == session.document().layout.nodes.end()) return;
    if (ImGui::MenuItem("Show transform")) {
        sg::NodeLayout layout = it->second;
        layout.hidden = false;
        s.queue(sg::op::SetLayout{s.menu.node, layout});
        if (!s.showTransforms) s.showTransforms = true;
    }
    if (ImGui::MenuItem("Delete (keep a direct wire)")) s.queue(sg::op::RemoveNodes{{s.menu.node}});
}

void drawContextMenu(GraphEditorState& s, const GraphSession& session) {
    s.menuItems.clear();
    if (!ImGui::BeginPopup("##graph-menu")) return;
    switch (s.menu.kind) {
        case MenuKind::Node: drawNodeMenu(s, session); break;
        case MenuKind::Slot: drawSlotMenu(s, session); break;
        case MenuKind::HiddenTransform: drawHiddenTransformMenu(s, session); break;
        case MenuKind::None: break;
    }
    ImGui::EndPopup();
}

// [SECTION] Forms: publish, rename
void drawPublishPopup(GraphEditorState& s) {
    if (!ImGui::BeginPopup("##publish")) return;
    if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
    bool enter = ImGui::InputText("Name", &s.publish.name, ImGuiInputTextFlags_EnterReturnsTrue);
    if (s.publish.offerRange) {
        ImGui::Checkbox("Slider", &s.publish.useRange);
        if (s.publish.useRange) {
            ImGui::DragFloat("Min", &s.publish.min, 0.01f);
            ImGui::DragFloat("Max", &s.publish.max, 0.01f);
        }
    }
    if ((ImGui::Button("Publish") || enter) && !s.publish.name.empty()) {
        sg::op::Publish publish{s.publish.slot, s.publish.name, std::nullopt};
        if (s.publish.offerRange && s.publish.useRange)
            publish.range = sg::Range{s.publish.min, s.publish.max};
        s.queue(std::move(publish));
        ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
}

void drawRenamePopup(GraphEditorState& s) {
    if (!ImGui::BeginPopup("##rename")) return;
    if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
    if (ImGui::InputText("Name", &s.renameBuffer, ImGuiInputTextFlags_EnterReturnsTrue)) {
        s.queue(sg::op::Rename{s.renaming, s.renameBuffer});
        ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
}

// [SECTION] Text windows
void drawNumberedText(const std::string& text) {
    std::vector<std::pair<size_t, size_t>> lines;
    for (size_t start = 0; start <= text.size();) {
        size_t end = text.find('\n', start);
        if (end == std::string::npos) end = text.size();
        lines.push_back({start, end});
        start = end + 1;
    }
    ImGuiListClipper clipper;
    clipper.Begin(int(lines.size()));
    while (clipper.Step()) {
        for (int i = clipper.DisplayStart; i < clipper.DisplayEnd; ++i) {
            ImGui::TextDisabled("%4d", i + 1);
            ImGui::SameLine();
            const auto& [start, end] = lines[size_t(i)];
            ImGui::TextUnformatted(text.data() + start, text.data() + end);
        }
    }
}

void drawTextWindow(const char* title, bool& open, const std::string& text, const void* id) {
    if (!open) return;
    ImGui::SetNextWindowSize({640.0f, 480.0f}, ImGuiCond_FirstUseEver);
    char name[128];
    std::snprintf(name, sizeof(name), "%s###%s%p", title, title, id);
    if (ImGui::Begin(name, &open)) {
        if (ImGui::SmallButton("Copy")) ImGui::SetClipboardText(text.c_str());
        ImGui::Separator();
        ImGui::BeginChild("##text", {0.0f, 0.0f}, false, ImGuiWindowFlags_HorizontalScrollbar);
        if (text.empty()) {
            ImGui::TextDisabled("(nothing yet)");
        } else {
            drawNumberedText(text);
        }
        ImGui::EndChild();
    }
    ImGui::End();
}

}  // namespace

std::vector<const sg::NodeDefinition*> searchNodes(const sg::NodeLibrary& library,
                                                   const std::string& text) {
    std::string needle = lower(text);
    std::vector<const sg::NodeDefinition*> found = library.search(text);
    std::map<std::string, int> categoryRank;
    for (const auto* d : found) {
        auto [it, added] = categoryRank.try_emplace(d->category, rank(*d, needle));
        if (!added) it->second = std::min(it->second, rank(*d, needle));
    }
    std::stable_sort(found.begin(), found.end(), [&](const auto* a, const auto* b) {
        auto key = [&](const sg::NodeDefinition* d) {
            return std::make_tuple(categoryRank[d->category], d->category, rank(*d, needle),
                                   d->type);
        };
        return key(a) < key(b);
    });
    return found;
}

void drawHeader(GraphEditorState& s, const GraphSession& session, const GraphView& view) {
    drawPath(s, session, view);
    drawToolbar(s, session);
}

void drawPopups(GraphEditorState& s, const GraphSession& session) {
    if (s.openPopup) {
        ImGui::OpenPopup(s.openPopup);
        s.openPopup = nullptr;
    }
    drawAddNodePopup(s, session);
    drawContextMenu(s, session);
    if (s.openPopup) {  // a menu item asked for a form
        ImGui::OpenPopup(s.openPopup);
        s.openPopup = nullptr;
    }
    drawPublishPopup(s);
    drawRenamePopup(s);
}

void drawTextWindows(GraphEditorState& s, const GraphView& view, const void* id) {
    drawTextWindow("Generated code", s.showCode, view.code, id);
    drawTextWindow("Variants", s.showVariants, view.variants, id);
}

}  // namespace loom::plugin::ui
