// The scene view's truth view (docs/editor.md, docs/shadows.md): Embree's verdict on the
// shadows of the selected light (or every shadow-casting light) over the image, computed again
// whenever what it shows changes, its counts in the view's corner, and Fix bias. Takes the
// editor's state; gives the overlay drawn over the scene view and Fix bias as one undo step.
#include <imgui.h>

#include <cstdio>

#include "editor_internal.h"

namespace loom::editor {

namespace {

ImU32 color(const uint8_t (&rgb)[3], uint8_t alpha = 255) {
    return IM_COL32(rgb[0], rgb[1], rgb[2], alpha);
}

}  // namespace

void updateTruthView(EditorState& s, const View& view, int width, int height) {
    if (!s.context->truthView) {
        s.truth.reset();  // its reference and buffers go with it
        s.truthOverlay.reset();
        s.context->truth = nullptr;
        return;
    }
    if (!s.truth) s.truth = std::make_unique<TruthView>();
    std::vector<NodeId> lights = truthLights(*s.scene, s.context->selection);
    s.truth->update(*s.scene, view, *s.renderer, width, height, lights);
    s.context->truth = s.truth.get();
    // Fix bias computes too, between frames: the overlay follows every compute.
    if (s.truthOverlay && s.truthOverlayComputed == s.truth->computed()) return;
    // A texture's size is fixed at its first set(): a new one when the view's size changed.
    const Image& overlay = s.truth->overlay();
    if (!s.truthOverlay || s.truthOverlaySize != glm::ivec2(overlay.width, overlay.height))
        s.truthOverlay = std::make_unique<UiTexture>();
    s.truthOverlay->set(overlay);
    s.truthOverlaySize = {overlay.width, overlay.height};
    s.truthOverlayComputed = s.truth->computed();
}

void drawTruthView(EditorState& s, glm::vec2 origin, glm::vec2 size) {
    if (!s.context->truthView || !s.truth || !s.truthOverlay) return;
    ImDrawList* draw = ImGui::GetWindowDrawList();
    ImVec2 a(origin.x, origin.y), b(origin.x + size.x, origin.y + size.y);
    draw->PushClipRect(a, b, true);
    draw->AddImage(reinterpret_cast<ImTextureID>(uintptr_t(s.truthOverlay->id())), a, b);
    // The counts in the bottom-left corner, two short lines a light (the view may be narrow),
    // under the legend of the colours.
    std::vector<std::string> lines;
    for (const LightTruth& l : s.truth->lights()) {
        const ShadowComparison& c = l.comparison;
        char line[256];
        std::snprintf(line, sizeof line, "%s: %ld false shadow, %ld false lit", l.name.c_str(),
                      c.falseShadow, c.falseLit);
        lines.push_back(line);
        std::snprintf(line, sizeof line, "  %ld outside the %d-px band, of %ld px",
                      c.outsideBandPixels, c.bandPixels, c.coveredPixels);
        lines.push_back(line);
    }
    if (lines.empty()) lines.push_back("no light casts shadows");
    const float lineHeight = ImGui::GetTextLineHeightWithSpacing(), pad = 6.0f;
    const float box = ImGui::GetTextLineHeight() * 0.8f, gap = 4.0f;
    const char* title = "Truth view (Embree)";
    const char* legend[2] = {"false shadow", "false light"};
    float legendWidth = 0.0f;
    for (const char* label : legend)
        legendWidth += box + gap + ImGui::CalcTextSize(label).x + 12.0f;
    float width = std::max(ImGui::CalcTextSize(title).x, legendWidth);
    for (const std::string& line : lines)
        width = std::max(width, ImGui::CalcTextSize(line.c_str()).x);
    const float height = lineHeight * float(lines.size() + 2);
    ImVec2 corner(a.x + pad, b.y - pad - height - 2.0f * pad);
    draw->AddRectFilled(corner,
                        ImVec2(corner.x + width + 2.0f * pad, corner.y + height + 2.0f * pad),
                        IM_COL32(0, 0, 0, 170), 3.0f);
    const ImU32 text = IM_COL32(235, 235, 235, 255);
    ImVec2 at(corner.x + pad, corner.y + pad);
    draw->AddText(at, text, title);
    at.y += lineHeight;
    for (int k = 0; k < 2; ++k) {
        draw->AddRectFilled(ImVec2(at.x, at.y + 2.0f), ImVec2(at.x + box, at.y + 2.0f + box),
                            color(k == 0 ? kTruthFalseShadow : kTruthFalseLit));
        draw->AddText(ImVec2(at.x + box + gap, at.y), text, legend[k]);
        at.x += box + gap + ImGui::CalcTextSize(legend[k]).x + 12.0f;
    }
    at = ImVec2(corner.x + pad, corner.y + pad + 2.0f * lineHeight);
    for (const std::string& line : lines) {
        draw->AddText(at, text, line.c_str());
        at.y += lineHeight;
    }
    draw->PopClipRect();
}

void fixBias(EditorState& s) {
    if (s.context->playing || !s.truth || s.viewSize.x < 1.0f || s.viewSize.y < 1.0f) return;
    recordStep(s, s.stepName);  // what was edited before is a step of its own
    int width = int(s.viewSize.x), height = int(s.viewSize.y);
    std::vector<BiasFix> fixes =
        s.truth->fixBias(*s.scene, s.context->view, *s.renderer, width, height,
                         truthLights(*s.scene, s.context->selection));
    recordStep(s, "Fix bias");
    for (const BiasFix& f : fixes) {
        char line[256];
        std::snprintf(line, sizeof line,
                      "Fix bias: %s's shadow bias %.2f -> %.2f: %ld -> %ld wrong px (%ld -> %ld "
                      "outside the edge band) of %ld, %d biases tried",
                      f.name.c_str(), f.before, f.after, f.wrongBefore, f.wrongAfter,
                      f.outsideBefore, f.outsideAfter, f.covered, f.tried);
        s.context->message(line);
    }
    if (fixes.empty()) s.context->message("Fix bias: no light casts shadows");
}

}  // namespace loom::editor
