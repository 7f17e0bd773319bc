// Drawing a scope: the grid, wires as bezier curves in their source slot's color, nodes with a
// title bar colored by category, slots colored by type, the inline value editors of
// unconnected inputs, previews, and the marks the host's diagnostics leave (thesis §5.1, §6.1).
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "graph_editor_internal.h"

#include <imgui_stdlib.h>  // after imgui.h

namespace loom::plugin::ui {

// [SECTION] Color tables
// Slot colors by type (thesis §5.1: "distinct colors for the different slots ... red for
// colors"). One explicit table, every type listed.
ImU32 slotTypeColor(sg::SlotType type) {
    switch (type) {
        case sg::SlotType::Float: return IM_COL32(190, 190, 190, 255);
        case sg::SlotType::Vec2: return IM_COL32(120, 210, 120, 255);
        case sg::SlotType::Vec3: return IM_COL32(235, 210, 80, 255);
        case sg::SlotType::Vec4: return IM_COL32(200, 120, 230, 255);
        case sg::SlotType::Color: return IM_COL32(235, 80, 80, 255);
        case sg::SlotType::Mat3: return IM_COL32(80, 200, 210, 255);
        case sg::SlotType::Mat4: return IM_COL32(60, 150, 230, 255);
        case sg::SlotType::Int: return IM_COL32(140, 180, 255, 255);
        case sg::SlotType::Texture2D: return IM_COL32(240, 150, 60, 255);
        case sg::SlotType::Cube: return IM_COL32(190, 110, 50, 255);
        case sg::SlotType::Generic: return IM_COL32(120, 120, 130, 255);
    }
    return IM_COL32(120, 120, 130, 255);
}

// Title bar colors by node category; categories from data files fall back to gray.
ImU32 categoryColor(const std::string& category) {
    struct Entry {
        const char* category;
        ImU32 color;
    };
    static const Entry kTable[] = {
        {"Input", IM_COL32(60, 120, 70, 255)},       {"Math", IM_COL32(55, 85, 140, 255)},
        {"Channel", IM_COL32(45, 115, 120, 255)},    {"Texture", IM_COL32(140, 85, 45, 255)},
        {"Transform", IM_COL32(110, 70, 140, 255)},  {"Lighting", IM_COL32(150, 125, 40, 255)},
        {"Output", IM_COL32(150, 50, 50, 255)},      {"Custom", IM_COL32(90, 90, 90, 255)},
        {"Group", IM_COL32(75, 60, 110, 255)},       {"Groups", IM_COL32(75, 60, 110, 255)},
        {"Procedural", IM_COL32(100, 115, 45, 255)},
    };
    for (const auto& entry : kTable) {
        if (category == entry.category) return entry.color;
    }
    return IM_COL32(80, 80, 85, 255);
}

ImU32 costColor(GraphView::Cost cost) {
    switch (cost) {
        case GraphView::Cost::Low: return IM_COL32(90, 210, 90, 255);
        case GraphView::Cost::Medium: return IM_COL32(235, 200, 60, 255);
        case GraphView::Cost::High: return IM_COL32(235, 70, 60, 255);
        case GraphView::Cost::Unknown: return IM_COL32(220, 220, 220, 255);
    }
    return IM_COL32(220, 220, 220, 255);
}

namespace {

constexpr ImU32 kCanvasGrid = IM_COL32(60, 60, 66, 120);
constexpr ImU32 kNodeBody = IM_COL32(38, 40, 46, 245);
constexpr ImU32 kNodeBorder = IM_COL32(15, 15, 18, 255);
constexpr ImU32 kGroupStack = IM_COL32(58, 50, 80, 230);
constexpr ImU32 kEdgeBody = IM_COL32(34, 34, 40, 200);
constexpr ImU32 kSelected = IM_COL32(255, 170, 60, 255);
constexpr ImU32 kError = IM_COL32(235, 70, 60, 255);
constexpr ImU32 kWarning = IM_COL32(240, 190, 60, 255);
constexpr ImU32 kText = IM_COL32(230, 230, 230, 255);
constexpr ImU32 kTextDim = IM_COL32(150, 150, 155, 255);
constexpr ImU32 kPublished = IM_COL32(120, 200, 255, 255);
constexpr ImU32 kSlotHole = IM_COL32(25, 25, 28, 255);
constexpr ImU32 kRefused = IM_COL32(235, 70, 60, 255);
constexpr ImU32 kSelectionFill = IM_COL32(255, 170, 60, 40);
constexpr ImU32 kCodeBackground = IM_COL32(18, 18, 22, 255);

ImVec2 operator+(ImVec2 a, ImVec2 b) {
    return {a.x + b.x, a.y + b.y};
}

ImVec2 scaled(ImVec2 v, float k) {
    return {v.x * k, v.y * k};
}

ImDrawList* canvasDrawList() {
    return ImGui::GetWindowDrawList();
}

void text(ImVec2 at, ImU32 color, const std::string& s) {
    canvasDrawList()->AddText(ImGui::GetFont(), ImGui::GetFontSize(), at, color, s.c_str());
}

// Vertically centers text (or a widget of `height`) in a row of kRowHeight.
float rowInset(const GraphEditorState& s, float height) {
    return (kRowHeight * s.zoom() - height) * 0.5f;
}

bool worst(const std::vector<const sg::Diagnostic*>& problems, sg::Severity& severity) {
    if (problems.empty()) return false;
    severity = sg::Severity::Note;
    for (const auto* d : problems) severity = std::min(severity, d->severity);
    return severity != sg::Severity::Note;
}

const std::vector<const sg::Diagnostic*>* problemsOf(const GraphEditorState& s, sg::NodeId id) {
    auto it = s.problems.find(id);
    return it == s.problems.end() ? nullptr : &it->second;
}

bool slotHasProblem(const GraphEditorState& s, const NodeBox& box, const std::string& slot) {
    const auto* problems = problemsOf(s, box.id);
    if (!problems || box.kind != BoxKind::Node) return false;
    return std::any_of(problems->begin(), problems->end(), [&](const sg::Diagnostic* d) {
        return d->node == box.id && d->slot == slot && d->severity == sg::Severity::Error;
    });
}

// [SECTION] Values <-> widgets
std::vector<float> numbersOf(const sg::Value& value, int count) {
    std::vector<float> numbers(size_t(count), 0.0f);
    if (auto* one = std::get_if<double>(&value))
        std::fill(numbers.begin(), numbers.end(), float(*one));
    if (auto* many = std::get_if<std::vector<double>>(&value)) {
        for (size_t i = 0; i < numbers.size() && i < many->size(); ++i)
            numbers[i] = float((*many)[i]);
    }
    return numbers;
}

sg::Value valueOf(const float* numbers, int count) {
    return std::vector<double>(numbers, numbers + count);
}

std::string textOf(const sg::Value& value) {
    auto* s = std::get_if<std::string>(&value);
    return s ? *s : std::string();
}

// Tab in a code editor: ImGui's AllowTabInput offers a '\t', which is dropped and inserted as
// spaces once the keys of the frame are handled.
int indentWithSpaces(ImGuiInputTextCallbackData* data) {
    int& tabs = *static_cast<int*>(data->UserData);
    if (data->EventFlag == ImGuiInputTextFlags_CallbackCharFilter) {
        if (data->EventChar != '\t') return 0;
        ++tabs;
        return 1;
    }
    if (data->EventFlag != ImGuiInputTextFlags_CallbackAlways || tabs == 0) return 0;
    if (data->HasSelection()) {
        int from = std::min(data->SelectionStart, data->SelectionEnd);
        data->DeleteChars(from, std::abs(data->SelectionEnd - data->SelectionStart));
    }
    data->InsertChars(data->CursorPos, std::string(size_t(tabs * kTabSpaces), ' ').c_str());
    tabs = 0;
    return 0;
}

// GLSL: a multi-line field on a darker ground (ImGui's default font is monospace). Enter is a
// new line; Ctrl+Enter or a click away commits, Escape gives the old text back.
bool codeInput(const char* label, std::string& buffer, ImVec2 size) {
    int tabs = 0;
    ImGuiInputTextFlags flags = ImGuiInputTextFlags_AllowTabInput |
                                ImGuiInputTextFlags_CallbackCharFilter |
                                ImGuiInputTextFlags_CallbackAlways;
    ImGui::PushStyleColor(ImGuiCol_FrameBg, kCodeBackground);
    bool changed = ImGui::InputTextMultiline(label, &buffer, size, flags, indentWithSpaces, &tabs);
    ImGui::PopStyleColor();
    return changed;
}

// A text field that edits a copy and commits when it loses focus (Enter or a click away), so
// typing a path or code is one edit, not one per letter. `codeSize` (screen px) makes it a
// code editor.
std::optional<std::string> textField(GraphEditorState& s, const char* label,
                                     const std::string& current, const sg::SlotRef& target,
                                     std::optional<ImVec2> codeSize = std::nullopt) {
    ImGuiID id = ImGui::GetID(label);
    std::string buffer = s.textEditId == id ? s.textEditBuffer : current;
    bool changed =
        codeSize ? codeInput(label, buffer, *codeSize) : ImGui::InputText(label, &buffer);
    if (changed || ImGui::IsItemActivated()) {
        s.textEditId = id;
        s.textEditTarget = target;
        s.textEditBuffer = buffer;
    }
    if (!ImGui::IsItemDeactivated() || s.textEditId != id) return std::nullopt;
    s.textEditId = 0;
    bool edited = ImGui::IsItemDeactivatedAfterEdit() && s.textEditBuffer != current;
    return edited ? std::optional<std::string>(s.textEditBuffer) : std::nullopt;
}

std::string coalesceKey(const GraphEditorState& s, const sg::SlotRef& ref, const char* what) {
    return std::string(what) + ":" + std::to_string(ref.node) + ":" + ref.slot + ":" +
           std::to_string(s.pressCount);
}

void editValue(GraphEditorState& s, const SlotBox& slot, const sg::Slot& model) {
    ValueEditor editor = valueEditorFor(model);
    auto set = [&](sg::Value value) {
        s.queue(sg::op::SetValue{slot.ref, std::move(value)}, false,
                coalesceKey(s, slot.ref, "value"));
    };
    switch (editor.shape) {
        case EditorShape::Number: {
            float v = numbersOf(model.value, 1)[0];
            if (ImGui::DragFloat("##value", &v, 0.01f, 0.0f, 0.0f, "%.3g")) set(double(v));
            break;
        }
        case EditorShape::Integer: {
            int v = int(std::lround(numbersOf(model.value, 1)[0]));
            if (ImGui::DragInt("##value", &v, 0.1f)) set(double(v));
            break;
        }
        case EditorShape::Vector: {
            std::vector<float> v = numbersOf(model.value, editor.components);
            if (ImGui::DragScalarN("##value", ImGuiDataType_Float, v.data(), editor.components,
                                   0.01f, nullptr, nullptr, "%.2f")) {
                set(valueOf(v.data(), editor.components));
            }
            break;
        }
        case EditorShape::Color: {
            std::vector<float> v = numbersOf(model.value, 3);
            ImGuiColorEditFlags flags = ImGuiColorEditFlags_NoInputs | ImGuiColorEditFlags_NoLabel |
                                        ImGuiColorEditFlags_Float;
            if (ImGui::ColorEdit3("##value", v.data(), flags)) set(valueOf(v.data(), 3));
            break;
        }
        case EditorShape::Texture:
        case EditorShape::Text:
            if (auto typed = textField(s, "##value", textOf(model.value), slot.ref)) set(*typed);
            break;
        case EditorShape::Binding:
        case EditorShape::None: break;
    }
}

void editSetting(GraphEditorState& s, const NodeBox& box, const sg::SettingDefinition& setting,
                 std::optional<ImVec2> codeSize) {
    const sg::Value* value = box.node->setting(setting.name);
    sg::Value current = value ? *value : setting.defaultValue;
    auto set = [&](sg::Value v, std::string coalesce = {}) {
        s.queue(sg::op::SetSetting{box.id, setting.name, std::move(v)}, false, std::move(coalesce));
    };
    if (!setting.options.empty()) {
        std::string selected = textOf(current);
        if (ImGui::BeginCombo("##setting", selected.c_str())) {
            for (const auto& option : setting.options) {
                if (ImGui::Selectable(option.c_str(), option == selected) && option != selected) {
                    set(option);
                }
            }
            ImGui::EndCombo();
        }
    } else if (auto* flag = std::get_if<bool>(&current)) {
        bool v = *flag;
        if (ImGui::Checkbox("##setting", &v)) set(v);
    } else if (auto* number = std::get_if<double>(&current)) {
        float v = float(*number);
        if (ImGui::DragFloat("##setting", &v, 0.01f, 0.0f, 0.0f, "%.3g")) {
            set(double(v), coalesceKey(s, {box.id, setting.name}, "setting"));
        }
    } else if (auto typed =
                   textField(s, "##setting", textOf(current), {box.id, setting.name}, codeSize)) {
        set(*typed);
    }
}

// [SECTION] Parts of a node
void drawModeButton(const GraphEditorState& s, const NodeBox& box, ImVec2 lo, ImVec2 hi) {
    float z = s.zoom(), size = kModeButtonSize * z;
    ImVec2 a{hi.x - (kPadding + kModeButtonSize) * z, lo.y + (kTitleHeight * z - size) * 0.5f};
    ImVec2 b = a + ImVec2{size, size};
    ImDrawList* dl = canvasDrawList();
    dl->AddRectFilled(a, b, IM_COL32(0, 0, 0, 70), 2.0f * z);
    ImVec2 pad{3.0f * z, 3.0f * z};
    switch (box.mode) {
        case sg::WindowMode::Minimized:  // a bar: only the title shows
            dl->AddLine({a.x + pad.x, b.y - pad.y}, {b.x - pad.x, b.y - pad.y}, kText, 1.5f * z);
            break;
        case sg::WindowMode::Normal:  // an outline: the slots show
            dl->AddRect(a + pad, {b.x - pad.x, b.y - pad.y}, kText, 0.0f, 0, 1.2f * z);
            break;
        case sg::WindowMode::Maximized:  // filled: the preview shows too
            dl->AddRectFilled(a + pad, {b.x - pad.x, b.y - pad.y}, kText);
            break;
    }
}

void drawStageBadge(const GraphEditorState& s, const NodeBox& box, ImVec2 lo, ImVec2 hi) {
    if (box.kind != BoxKind::Node || !box.node || box.node->stage == sg::Stage::Either) return;
    float z = s.zoom();
    const char* letter = box.node->stage == sg::Stage::Vertex ? "V" : "F";
    ImVec2 at{hi.x - (2.0f * kPadding + kModeButtonSize + 12.0f) * z,
              lo.y + (kTitleHeight * z - ImGui::GetFontSize()) * 0.5f};
    canvasDrawList()->AddRectFilled(at + ImVec2{-2.0f * z, 0},
                                    at + ImVec2{10.0f * z, ImGui::GetFontSize()},
                                    IM_COL32(0, 0, 0, 90), 2.0f * z);
    text(at, kText, letter);
}

void drawFrame(const GraphEditorState& s, const NodeBox& box, ImVec2 lo, ImVec2 hi) {
    ImDrawList* dl = canvasDrawList();
    float z = s.zoom(), rounding = 4.0f * z;
    if (box.isGroup())
        dl->AddRectFilled(lo + ImVec2{4 * z, 4 * z}, hi + ImVec2{4 * z, 4 * z}, kGroupStack,
                          rounding);
    dl->AddRectFilled(lo, hi, box.kind == BoxKind::Node ? kNodeBody : kEdgeBody, rounding);
    ImVec2 titleEnd{hi.x, lo.y + kTitleHeight * z};
    bool bar = box.mode == sg::WindowMode::Minimized || box.thin;
    ImDrawFlags corners = bar ? ImDrawFlags_RoundCornersAll : ImDrawFlags_RoundCornersTop;
    dl->AddRectFilled(lo, titleEnd, categoryColor(box.category), rounding, corners);
    float inset = (box.thin ? kLabelInset : kPadding) * z;
    text(lo + ImVec2{inset, (kTitleHeight * z - ImGui::GetFontSize()) * 0.5f}, kText, box.title);
    if (box.kind == BoxKind::Node && !box.thin) {
        drawModeButton(s, box, lo, hi);
        drawStageBadge(s, box, lo, hi);
    }
    ImU32 border = kNodeBorder;
    float thickness = 1.0f;
    sg::Severity severity;
    if (const auto* problems = problemsOf(s, box.id); problems && worst(*problems, severity)) {
        border = severity == sg::Severity::Error ? kError : kWarning;
        thickness = 2.5f;
    }
    if (box.selected) border = kSelected, thickness = 2.0f;
    dl->AddRect(lo, hi, border, rounding, 0, thickness * std::max(z, 0.5f));
}

void drawSlot(const GraphEditorState& s, const NodeBox& box, const SlotBox& slot) {
    ImDrawList* dl = canvasDrawList();
    ImVec2 at = s.screen(slot.anchor);
    float r = kSlotRadius * s.zoom();
    ImU32 color = slotTypeColor(slot.type);
    if ((slot.connected || slot.output) && !slot.newSlot) {
        dl->AddCircleFilled(at, r, color);
    } else {
        dl->AddCircleFilled(at, r, kSlotHole);
        dl->AddCircle(at, r, color, 0, 1.5f * s.zoom());
    }
    if (slotHasProblem(s, box, slot.name)) dl->AddCircle(at, r + 2.5f * s.zoom(), kError, 0, 2.0f);
}

void drawSlotLabel(const GraphEditorState& s, const NodeBox& box, const SlotBox& slot) {
    float z = s.zoom(), inset = rowInset(s, ImGui::GetFontSize());
    ImU32 color = slot.published ? kPublished : slot.newSlot ? kTextDim : kText;
    ImVec2 row = s.screen({box.position.x, box.position.y + slot.rowY});
    float x = slot.output ? row.x + box.size.x * z - kLabelInset * z -
                                ImGui::CalcTextSize(slot.label.c_str()).x
                          : row.x + kLabelInset * z;
    text({x, row.y + inset}, color, slot.label);
}

void drawInputEditor(GraphEditorState& s, const NodeBox& box, const SlotBox& slot) {
    const sg::Slot* model = box.node->findSlot(slot.name);
    if (!model || slot.connected) return;
    ValueEditor editor = valueEditorFor(*model);
    float z = s.zoom();
    ImVec2 row = s.screen({box.position.x + box.editorX, box.position.y + slot.rowY});
    if (editor.shape == EditorShape::Binding || z < kMinEditorZoom) {
        std::string shown =
            editor.shape == EditorShape::Binding ? model->binding : sg::formatValue(model->value);
        text({row.x, row.y + rowInset(s, ImGui::GetFontSize())}, kTextDim, shown);
        return;
    }
    if (editor.shape == EditorShape::None) return;
    float height = ImGui::GetFrameHeight();
    ImGui::SetCursorScreenPos({row.x, row.y + rowInset(s, height)});
    ImGui::SetNextItemWidth(editorWidth(editor) * z);
    ImGui::PushID(slot.name.c_str());
    editValue(s, slot, *model);
    ImGui::PopID();
}

// The problems of a node in a tooltip, one a line.
void drawProblemList(const std::vector<const sg::Diagnostic*>& problems, sg::NodeId node) {
    ImGui::PushTextWrapPos(ImGui::GetFontSize() * 30.0f);
    for (const auto* d : problems) {
        ImU32 color = d->severity == sg::Severity::Error ? kError : kWarning;
        std::string where = d->node == node ? d->slot : "inside: node " + std::to_string(d->node);
        ImGui::TextColored(ImColor(color), "%s%s%s", where.c_str(), where.empty() ? "" : ": ",
                           d->message.c_str());
    }
    ImGui::PopTextWrapPos();
}

// Whether a box drawn after `box` (so above it) covers part of the screen rectangle [lo, hi].
bool coveredByLaterBox(const GraphEditorState& s, const NodeBox& box, ImVec2 lo, ImVec2 hi) {
    bool later = false;
    for (const auto& other : s.geometry.boxes) {
        if (&other == &box) {
            later = true;
            continue;
        }
        if (!later) continue;
        ImVec2 a = s.screen(other.position), b = s.screen(other.max());
        if (a.x < hi.x && b.x > lo.x && a.y < hi.y && b.y > lo.y) return true;
    }
    return false;
}

// A code setting under another node: its text on the canvas (in the canvas's own order), as
// a live multi-line editor is a window of its own, which would show through the node above.
void drawCodeText(ImVec2 lo, ImVec2 hi, const std::string& code) {
    ImDrawList* dl = ImGui::GetWindowDrawList();
    dl->AddRectFilled(lo, hi, kCodeBackground);
    dl->PushClipRect(lo, hi, true);
    ImGuiStyle& style = ImGui::GetStyle();
    dl->AddText(ImGui::GetFont(), ImGui::GetFontSize(),
                {lo.x + style.FramePadding.x, lo.y + style.FramePadding.y}, kText, code.c_str());
    dl->PopClipRect();
}

void drawSettings(GraphEditorState& s, const NodeBox& box) {
    if (!box.definition) return;
    float z = s.zoom();
    for (const auto& row : box.settings) {
        const sg::SettingDefinition* setting = nullptr;
        for (const auto& d : box.definition->settings) {
            if (d.name == row.name) setting = &d;
        }
        ImVec2 at = s.screen({box.position.x, box.position.y + row.y});
        text({at.x + kLabelInset * z, at.y + rowInset(s, ImGui::GetFontSize())}, kTextDim,
             row.name);
        if (!setting || z < kMinEditorZoom) continue;
        float x = kLabelInset + textWidth(row.name) + kPadding;
        float width = box.size.x - x - kPadding;
        ImGui::SetCursorScreenPos({at.x + x * z, at.y + rowInset(s, ImGui::GetFrameHeight())});
        ImGui::SetNextItemWidth(width * z);
        std::optional<ImVec2> codeSize;
        if (row.code) {
            codeSize = ImVec2{width * z, (row.height - kCodeRowMargin) * z};
            ImVec2 lo = ImGui::GetCursorScreenPos(), hi{lo.x + codeSize->x, lo.y + codeSize->y};
            ImGui::PushID(row.name.c_str());
            bool editing = s.textEditId == ImGui::GetID("##setting");
            ImGui::PopID();
            if (!editing && coveredByLaterBox(s, box, lo, hi)) {
                const sg::Value* value = box.node->setting(setting->name);
                drawCodeText(lo, hi, textOf(value ? *value : setting->defaultValue));
                continue;
            }
        }
        ImGui::PushID(row.name.c_str());
        editSetting(s, box, *setting, codeSize);
        ImGui::PopID();
        // The canvas is not hovered over a code editor: its node's problems show here.
        const auto* problems = problemsOf(s, box.id);
        if (row.code && problems && ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenOverlapped)) {
            ImGui::BeginTooltip();
            drawProblemList(*problems, box.id);
            ImGui::EndTooltip();
        }
    }
}

// The preview field: square, centred in the node (the host frames its image for a square).
void drawPreview(const GraphEditorState& s, const NodeBox& box, const GraphView& view) {
    if (box.previewY < 0.0f) return;
    ImDrawList* dl = canvasDrawList();
    float left = box.position.x + (box.size.x - kPreviewSize) * 0.5f;
    ImVec2 a = s.screen({left, box.position.y + box.previewY});
    ImVec2 b = s.screen({left + kPreviewSize, box.position.y + box.previewY + kPreviewSize});
    ImVec2 inset{4.0f * s.zoom(), 4.0f * s.zoom()};
    auto it = view.previews.find(box.id);
    if (it == view.previews.end() || !it->second.texture) {
        dl->AddRectFilled(a, b, IM_COL32(24, 24, 28, 255));
        bool failed = it != view.previews.end() && !it->second.message.empty();
        const char* what = failed ? it->second.message.c_str() : "building...";
        ImGui::PushClipRect(a, b, true);
        dl->AddText(ImGui::GetFont(), ImGui::GetFontSize(), a + inset, failed ? kWarning : kTextDim,
                    what, nullptr, b.x - a.x - 2.0f * inset.x);
        ImGui::PopClipRect();
        return;
    }
    const NodePreview& preview = it->second;
    ImU32 tint = preview.valid ? IM_COL32_WHITE : IM_COL32(255, 255, 255, 110);
    dl->AddImage(preview.texture, a, b, preview.uv0, preview.uv1, tint);
    if (!preview.valid) text(a + inset, kWarning, "stale");
}

void drawNode(GraphEditorState& s, const NodeBox& box, const GraphView& view) {
    ImVec2 lo = s.screen(box.position), hi = s.screen(box.max());
    if (!ImGui::IsRectVisible(lo, hi + ImVec2{kSlotRadius * 2, kSlotRadius * 2})) return;
    drawFrame(s, box, lo, hi);
    if (box.thin) {
        for (const auto& slot : box.inputs) drawSlot(s, box, slot);
        for (const auto& slot : box.outputs) drawSlot(s, box, slot);
    }
    if (box.mode == sg::WindowMode::Minimized || box.thin) return;
    ImGui::PushID(int(box.id) * 4 + int(box.kind));
    if (box.kind == BoxKind::Node) drawSettings(s, box);
    for (const auto& slot : box.inputs) {
        drawSlotLabel(s, box, slot);
        if (box.kind == BoxKind::Node) drawInputEditor(s, box, slot);
    }
    for (const auto& slot : box.outputs) drawSlotLabel(s, box, slot);
    for (const auto* list : {&box.inputs, &box.outputs}) {
        for (const auto& slot : *list) drawSlot(s, box, slot);
    }
    if (box.kind == BoxKind::Node) drawPreview(s, box, view);
    ImGui::PopID();
    if (box.kind == BoxKind::Node && s.onObject.node == box.id)  // Preview on object
        canvasDrawList()->AddRect(lo + ImVec2{-3.0f, -3.0f}, hi + ImVec2{3.0f, 3.0f},
                                  IM_COL32(90, 200, 255, 255), 6.0f * s.zoom(), 0, 2.0f);
}

void drawBezier(ImVec2 from, ImVec2 to, ImU32 color, float thickness, float zoom) {
    float bend = std::max(40.0f * zoom, std::fabs(to.x - from.x) * 0.5f);
    canvasDrawList()->AddBezierCubic(from, from + ImVec2{bend, 0}, to + ImVec2{-bend, 0}, to, color,
                                     thickness);
}

void drawMarker(ImVec2 at, float zoom) {
    float r = kMarkerRadius * std::max(zoom, 0.6f);
    canvasDrawList()->AddQuadFilled({at.x, at.y - r}, {at.x + r, at.y}, {at.x, at.y + r},
                                    {at.x - r, at.y}, categoryColor("Transform"));
    canvasDrawList()->AddQuad({at.x, at.y - r}, {at.x + r, at.y}, {at.x, at.y + r},
                              {at.x - r, at.y}, kText);
}

}  // namespace

// [SECTION] Inline value editors
ValueEditor valueEditorFor(const sg::Slot& slot) {
    if (!slot.binding.empty()) return {EditorShape::Binding};
    sg::SlotType type = slot.type != sg::SlotType::Generic ? slot.type : slot.declaredType;
    switch (type) {
        case sg::SlotType::Float: return {EditorShape::Number};
        case sg::SlotType::Int: return {EditorShape::Integer};
        case sg::SlotType::Vec2: return {EditorShape::Vector, 2};
        case sg::SlotType::Vec3: return {EditorShape::Vector, 3};
        case sg::SlotType::Vec4: return {EditorShape::Vector, 4};
        case sg::SlotType::Color: return {EditorShape::Color, 3};
        case sg::SlotType::Texture2D:
        case sg::SlotType::Cube: return {EditorShape::Texture};
        case sg::SlotType::Mat3:
        case sg::SlotType::Mat4: return {EditorShape::None};
        case sg::SlotType::Generic: break;
    }
    if (std::holds_alternative<std::string>(slot.value)) return {EditorShape::Text};
    if (auto* many = std::get_if<std::vector<double>>(&slot.value); many && many->size() >= 2) {
        return {EditorShape::Vector, int(std::min<size_t>(many->size(), 4))};
    }
    return {EditorShape::Number};
}

float editorWidth(const ValueEditor& editor) {
    switch (editor.shape) {
        case EditorShape::Number:
        case EditorShape::Integer: return 56.0f;
        case EditorShape::Vector: return 42.0f * float(editor.components);
        case EditorShape::Color: return kRowHeight;
        case EditorShape::Texture: return 120.0f;
        case EditorShape::Text: return 100.0f;
        case EditorShape::Binding: return 90.0f;
        case EditorShape::None: return 0.0f;
    }
    return 0.0f;
}

// [SECTION] The scope
void drawGrid(GraphEditorState& s) {
    ImDrawList* dl = canvasDrawList();
    float step = kGridStep * s.zoom();
    if (step < 8.0f) return;
    ImVec2 lo = s.canvas.min, hi = s.canvas.max;
    float x0 = std::fmod(s.view.pan.x, step), y0 = std::fmod(s.view.pan.y, step);
    for (float x = lo.x + x0; x < hi.x; x += step) dl->AddLine({x, lo.y}, {x, hi.y}, kCanvasGrid);
    for (float y = lo.y + y0; y < hi.y; y += step) dl->AddLine({lo.x, y}, {hi.x, y}, kCanvasGrid);
}

void drawWires(GraphEditorState& s) {
    const Gesture& g = s.gesture;
    for (const auto& wire : s.geometry.wires) {
        bool pickedUp = g.kind == GestureKind::Wire && g.pickedFrom && *g.pickedFrom == wire.target;
        if (pickedUp) continue;
        float thickness = (wire.highlighted ? 3.5f : 2.2f) * std::max(s.zoom(), 0.5f);
        ImVec2 from = s.screen(wire.from), to = s.screen(wire.to);
        drawBezier(from, to, slotTypeColor(wire.type), thickness, s.zoom());
        if (!wire.via.empty()) drawMarker(scaled(from + to, 0.5f), s.zoom());
    }
}

void drawNodes(GraphEditorState& s, const GraphSession&, const GraphView& view) {
    float z = s.zoom();
    ImGui::PushStyleVar(ImGuiStyleVar_FramePadding, {3.0f * z, 1.5f * z});
    ImGui::PushStyleVar(ImGuiStyleVar_ItemInnerSpacing, {3.0f * z, 3.0f * z});
    ImGui::PushStyleVar(ImGuiStyleVar_FrameRounding, 2.0f * z);
    ImGui::PushAllowKeyboardFocus(false);  // Tab opens the add-node search, not a field
    for (const auto& box : s.geometry.boxes) drawNode(s, box, view);
    ImGui::PopAllowKeyboardFocus();
    ImGui::PopStyleVar(3);
}

void drawGestureOverlay(GraphEditorState& s) {
    const Gesture& g = s.gesture;
    ImDrawList* dl = canvasDrawList();
    ImVec2 mouse = ImGui::GetIO().MousePos;
    if (g.kind == GestureKind::Wire) {
        const SlotBox* source = s.geometry.findSlot(g.source, true);
        if (!source) return;
        const SlotBox* target = g.snapped ? s.geometry.findSlot(*g.snapped, false) : nullptr;
        ImVec2 end = target ? s.screen(target->anchor) : mouse;
        ImU32 color = g.refusal.empty() ? slotTypeColor(source->type) : kRefused;
        drawBezier(s.screen(source->anchor), end, color, 2.5f * std::max(s.zoom(), 0.5f), s.zoom());
        if (target) dl->AddCircle(end, kSlotRadius * s.zoom() + 3.0f, color, 0, 2.0f);
        if (!g.refusal.empty()) ImGui::SetTooltip("%s", g.refusal.c_str());
    } else if (g.kind == GestureKind::Rectangle) {
        ImVec2 lo{std::min(g.start.x, mouse.x), std::min(g.start.y, mouse.y)};
        ImVec2 hi{std::max(g.start.x, mouse.x), std::max(g.start.y, mouse.y)};
        dl->AddRectFilled(lo, hi, kSelectionFill);
        dl->AddRect(lo, hi, kSelected);
    }
}

void drawToast(GraphEditorState& s) {
    if (s.toast.empty()) return;
    double left = s.toastUntil - ImGui::GetTime();
    if (left <= 0.0) {
        s.toast.clear();
        return;
    }
    ImDrawList* dl = canvasDrawList();
    ImFont* font = ImGui::GetFont();
    float size = font->FontSize * ImGui::GetIO().FontGlobalScale;
    float wrap = std::max(200.0f, (s.canvas.max.x - s.canvas.min.x) - 40.0f);
    ImVec2 extent = font->CalcTextSizeA(size, FLT_MAX, wrap, s.toast.c_str());
    ImVec2 at{s.canvas.min.x + 12.0f, s.canvas.max.y - extent.y - 20.0f};
    auto alpha = int(255.0 * std::min(1.0, left / 0.5));
    dl->AddRectFilled(at + ImVec2{-6, -4}, at + extent + ImVec2{6, 4},
                      IM_COL32(70, 20, 20, alpha * 9 / 10), 4.0f);
    dl->AddText(font, size, at, IM_COL32(255, 230, 230, alpha), s.toast.c_str(), nullptr, wrap);
}

void drawHoverTooltip(GraphEditorState& s, const Hit& hit) {
    const ScopeGeometry& g = s.geometry;
    if (hit.kind == HitKind::HiddenTransform) {
        ImGui::SetTooltip("An inserted Transform (hidden): right-click to show or delete it");
        return;
    }
    if (hit.box < 0) return;
    const NodeBox& box = g.boxes[size_t(hit.box)];
    const auto* problems = box.kind == BoxKind::Node ? problemsOf(s, box.id) : nullptr;
    if (hit.kind == HitKind::Slot) {
        const SlotBox* slot = g.findSlot(hit.slot, hit.output);
        if (!slot) return;
        if (slot->newSlot) {
            ImGui::SetTooltip(slot->output ? "A new group input: drag it to an input inside"
                                           : "A new group output: drop a wire here");
            return;
        }
        ImGui::BeginTooltip();
        ImGui::Text("%s: %s", slot->name.c_str(), std::string(sg::typeName(slot->type)).c_str());
        if (slot->published)
            ImGui::TextColored(ImColor(kPublished), "published as '%s'", slot->label.c_str());
        if (problems) {
            for (const auto* d : *problems) {
                if (d->node == box.id && d->slot == slot->name)
                    ImGui::TextColored(ImColor(kError), "%s", d->message.c_str());
            }
        }
        ImGui::EndTooltip();
        return;
    }
    if (!problems || problems->empty()) return;
    ImGui::BeginTooltip();
    drawProblemList(*problems, box.id);
    ImGui::EndTooltip();
}

}  // namespace loom::plugin::ui
