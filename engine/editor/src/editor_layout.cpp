// Where the editor's panels go: toolbar on top, hierarchy left, inspector right, problems
// below, the scene view and the first plugin panel in the middle; splits that drag, and
// Shift+Space's maximized panel. Takes the window's size; gives ImGui windows.
#include <imgui.h>

#include "editor_internal.h"

namespace loom::editor {

// A split between panels, dragged with the left mouse button: a thin window over the seam
// holding an invisible button. `value` moves by the mouse's travel along the split's axis
// (`sign` -1 when the panel it sizes lies on the other side).
void drawSplit(const char* id, ImVec2 at, ImVec2 size, bool vertical, float sign, float& value,
               float lo, float hi) {
    ImGui::SetNextWindowPos(at);
    ImGui::SetNextWindowSize(size);
    ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
    ImGui::PushStyleVar(ImGuiStyleVar_WindowMinSize, ImVec2(1, 1));
    ImGui::Begin(id, nullptr,
                 ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoBackground |
                     ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings);
    ImGui::InvisibleButton(id, size);
    if (ImGui::IsItemHovered() || ImGui::IsItemActive())
        ImGui::SetMouseCursor(vertical ? ImGuiMouseCursor_ResizeEW : ImGuiMouseCursor_ResizeNS);
    if (ImGui::IsItemActive()) {
        ImVec2 delta = ImGui::GetIO().MouseDelta;
        value = std::clamp(value + sign * (vertical ? delta.x : delta.y), lo, hi);
    }
    ImGui::End();
    ImGui::PopStyleVar(2);
}

// Toolbar on top, hierarchy left, inspector right, the asset browser and problems below,
// the scene view in the middle — split with the first plugin panel when a plugin has one. The
// splits can be dragged; Shift+Space maximizes the scene view or the panel under the mouse, and
// back.
void drawLayout(EditorState& s, int width, int height) {
    const float toolbar = 36;
    EditorLayout& l = s.layout;
    float W = float(width), H = float(height);
    l.left = std::clamp(l.left, 120.0f, std::max(120.0f, W * 0.35f));
    l.right = std::clamp(l.right, 200.0f, std::max(200.0f, W * 0.45f));
    l.bottom = std::clamp(l.bottom, 60.0f, std::max(60.0f, H * 0.5f));
    auto place = [](float x, float y, float w, float h) {
        ImGui::SetNextWindowPos(ImVec2(x, y));
        ImGui::SetNextWindowSize(ImVec2(std::max(w, 32.0f), std::max(h, 32.0f)));
    };
    const ImGuiWindowFlags fixed =
        ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse;
    place(0, 0, W, toolbar);
    ImGui::Begin("Toolbar", nullptr, fixed | ImGuiWindowFlags_NoTitleBar);
    drawToolbar(s);
    ImGui::End();
    EditorPlugin* panel = nullptr;
    for (auto& p : s.plugins)
        if (p->hasPanel()) panel = panel ? panel : p.get();
    if (!panel && l.maximized == Maximized::Panel) l.maximized = Maximized::None;
    bool whole = l.maximized != Maximized::None;
    float left = whole ? 0.0f : l.left, right = whole ? 0.0f : l.right;
    float bottom = whole ? 0.0f : l.bottom;
    float centerW = W - left - right, centerH = H - toolbar - bottom;
    float sceneW = l.maximized == Maximized::Scene   ? centerW
                   : l.maximized == Maximized::Panel ? 0.0f
                   : panel                           ? std::floor(centerW * l.split)
                                                     : centerW;
    if (!whole) {
        place(0, toolbar, left, centerH);
        ImGui::Begin("Hierarchy", nullptr, fixed);
        for (NodeId root : s.scene->roots) drawHierarchyNode(s, root);
        drawHierarchyRootDrop(s);
        if (ImGui::BeginPopupContextWindow(
                "hierarchy", ImGuiPopupFlags_MouseButtonRight | ImGuiPopupFlags_NoOpenOverItems)) {
            drawCreateMenu(s);
            ImGui::EndPopup();
        }
        ImGui::End();
        place(W - right, toolbar, right, H - toolbar);
        ImGui::Begin("Inspector", nullptr, fixed);
        drawInspector(s);
        ImGui::End();
    }
    s.sceneHovered = false;
    if (sceneW > 0.0f) {
        place(left, toolbar, sceneW, centerH);
        ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
        ImGui::Begin("Scene", nullptr, fixed | ImGuiWindowFlags_NoScrollbar);
        s.sceneHovered = ImGui::IsWindowHovered(ImGuiHoveredFlags_ChildWindows);
        drawSceneView(s);
        ImGui::End();
        ImGui::PopStyleVar();
    }
    s.panelHovered = s.panelFocused = false;
    if (panel && centerW - sceneW > 0.0f) {
        place(left + sceneW, toolbar, centerW - sceneW, centerH);
        ImGui::Begin(panel->name(), nullptr, fixed);
        s.panelHovered = ImGui::IsWindowHovered(ImGuiHoveredFlags_ChildWindows);
        s.panelFocused = ImGui::IsWindowFocused(ImGuiFocusedFlags_ChildWindows);
        panel->drawPanel(*s.context);
        ImGui::End();
    }
    s.dropShown = s.dropTarget;  // the scene view drew it; the panels below set it anew
    s.dropTarget = {};
    if (whole) return;
    // The bottom row, under the hierarchy and the centre: the asset browser, problems beside.
    float rowW = W - right, assetsW = std::floor(rowW * l.assets);
    place(0, toolbar + centerH, assetsW, bottom);
    ImGui::Begin("Assets", nullptr, fixed | ImGuiWindowFlags_NoScrollbar);
    drawBrowser(s);
    ImGui::End();
    place(assetsW, toolbar + centerH, rowW - assetsW, bottom);
    ImGui::Begin("Problems", nullptr, fixed);
    drawProblems(s);
    ImGui::End();
    const float grip = 6.0f;
    drawSplit("##split-left", {left - grip * 0.5f, toolbar}, {grip, centerH}, true, 1.0f, l.left,
              120.0f, W * 0.35f);
    drawSplit("##split-right", {W - right - grip * 0.5f, toolbar}, {grip, H - toolbar}, true, -1.0f,
              l.right, 200.0f, W * 0.45f);
    drawSplit("##split-bottom", {0, toolbar + centerH - grip * 0.5f}, {rowW, grip}, false, -1.0f,
              l.bottom, 60.0f, H * 0.5f);
    float assetsSplit = assetsW;
    drawSplit("##split-assets", {assetsW - grip * 0.5f, toolbar + centerH}, {grip, bottom}, true,
              1.0f, assetsSplit, rowW * 0.2f, rowW * 0.9f);
    l.assets = assetsSplit / std::max(rowW, 1.0f);
    if (panel) {
        float split = l.split * centerW;
        drawSplit("##split-panel", {left + sceneW - grip * 0.5f, toolbar}, {grip, centerH}, true,
                  1.0f, split, centerW * 0.15f, centerW * 0.85f);
        l.split = split / std::max(centerW, 1.0f);
    }
}

}  // namespace loom::editor
