// The plugin's panel (an ImGui window body): the graph editor over the open graph, under a
// line that says whether the scene draws the newest edit and what the last build cost; or why
// the selected object's graph material cannot be opened, or a button that makes one. Takes
// the plugin's state; gives edits to the session, which start compiling in the same frame.
#include <imgui.h>

#include "graph_plugin_internal.h"

namespace loom::plugin {
namespace {

void drawUnopened(const GraphPluginState& s) {
    ImGui::TextWrapped("%s cannot be opened for editing:",
                       std::filesystem::path(s.material->path).filename().string().c_str());
    ImGui::PushTextWrapPos(0.0f);
    for (const std::string& problem : s.unopenedProblems)
        ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", problem.c_str());
    ImGui::PopTextWrapPos();
    ImGui::TextWrapped(
        "Fix the file: the graph opens here as soon as it loads without errors. "
        "Nothing is written to it meanwhile.");
}

// The instance the selected object draws with, if it draws with one.
std::shared_ptr<Material> instanceOn(const EditorContext& e, NodeId node) {
    if (node == kNoNode || node >= static_cast<NodeId>(e.scene.nodes.size())) return nullptr;
    for (const MeshRenderer& r : e.scene.node(node).renderers)
        if (r.material && !r.material->parent.empty()) return r.material;
    return nullptr;
}

bool canHoldMaterial(const EditorContext& e, NodeId node) {
    return node != kNoNode && node < static_cast<NodeId>(e.scene.nodes.size()) &&
           !e.scene.node(node).renderers.empty();
}

// "compiling..." or "up to date", and the last build's time and cost.
void drawStatusLine(const GraphPluginState& s) {
    bool compiling = s.compiler.busy() || s.requestedRevision != s.drawnRevision;
    ImGui::TextDisabled("%s", compiling ? "compiling..." : (s.lastBuild ? "up to date" : ""));
    if (!s.lastBuild) return;
    const GraphBuild& build = *s.lastBuild;
    ImGui::SameLine();
    if (build.counted)
        ImGui::TextDisabled("(%.0f ms, %d fragment instructions)", build.compileMs,
                            build.maxFragmentInstructions);
    else if (build.ok())
        ImGui::TextDisabled("(%.0f ms, counting instructions...)", build.compileMs);
    else
        ImGui::TextDisabled("(%.0f ms, errors: see the nodes)", build.compileMs);
}

}  // namespace

void GraphEditorPlugin::drawPanel(EditorContext& e) {
    GraphPluginState& s = *mState;
    bool unopened = s.material && !s.session;
    if (unopened) drawUnopened(s);
    if (!s.session) {
        if (std::shared_ptr<Material> instance = instanceOn(e, e.selection); instance && !unopened)
            ImGui::TextWrapped(
                "%s is a material instance: its values are in the inspector, and "
                "Open Parent there opens the graph it draws with.",
                std::filesystem::path(instance->path).filename().string().c_str());
        else if (!unopened)
            ImGui::TextWrapped("Select an object with a graph material to edit its shader graph.");
        if (canHoldMaterial(e, e.selection) && ImGui::Button("New graph material"))
            s.createFor(e, e.selection);
        return;
    }
    if (ImGui::SmallButton("New graph material") && e.selection != kNoNode)
        s.createFor(e, e.selection);
    ImGui::SameLine();
    drawStatusLine(s);
    s.editor.draw(*s.session, s.view);
    s.checkEdits(e);  // an edit made in the panel starts compiling now, not next frame
}

}  // namespace loom::plugin
