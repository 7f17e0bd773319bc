// The plugin's panel (an ImGui window body): the graph editor over the open graph, under a
// line that says whether the scene draws the newest edit and what the last build cost; or why
// the selected object's graph material cannot be opened, or a button that makes one. Takes
// the plugin's state; gives edits to the session, which start compiling in the same frame.
#include <imgui.h>

#include <shadergraph/model.h>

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

// A widget the scripts click, by label (EditorContext::widgets): the last item drawn.
bool remember(EditorContext& e, const std::string& label, bool clicked) {
    ImVec2 lo = ImGui::GetItemRectMin(), hi = ImGui::GetItemRectMax();
    e.widgets[label] = {(lo.x + hi.x) * 0.5f, (lo.y + hi.y) * 0.5f};
    return clicked;
}

const char* meshLabel(PreviewMesh mesh) {
    switch (mesh) {
        case PreviewMesh::Sphere: return "Sphere";
        case PreviewMesh::Cube: return "Cube";
        case PreviewMesh::Plane: return "Plane";
        case PreviewMesh::Object: return "Selected object";
    }
    return "Sphere";
}

// The mesh the graph's previews draw on.
void drawPreviewMeshMenu(EditorContext& e, GraphPluginState& s) {
    PreviewMesh& mesh = s.previewMeshes[s.session->file().string()];
    ImGui::SameLine();
    ImGui::SetNextItemWidth(170.0f);
    std::string shown = std::string("Previews: ") + meshLabel(mesh);
    bool open = ImGui::BeginCombo("##preview-mesh", shown.c_str());
    remember(e, "Preview mesh", false);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("What every preview of this graph draws on");
    if (!open) return;
    bool object = e.selection != kNoNode && e.selection < e.scene.nodes.size() &&
                  !e.scene.node(e.selection).renderers.empty();
    for (PreviewMesh choice : kPreviewMeshes) {
        bool enabled = choice != PreviewMesh::Object || object;
        if (remember(e, std::string("Preview mesh: ") + meshLabel(choice),
                     ImGui::Selectable(meshLabel(choice), mesh == choice,
                                       enabled ? 0 : ImGuiSelectableFlags_Disabled)))
            mesh = choice;
    }
    ImGui::EndCombo();
}

// What the selected object draws, while it draws a node (Preview on object): on the status
// line, so that the canvas below does not move when it starts.
void drawOnObjectStatus(EditorContext& e, const GraphPluginState& s) {
    if (!s.onObject.active()) return;
    const sg::Node* node = sg::findNode(s.session->document().graph, s.onObject.request().node);
    ImGui::SameLine();
    ImGui::TextColored(ImVec4(0.35f, 0.8f, 1.0f, 1.0f), "%s shows %s%s (Esc or P returns)",
                       e.scene.node(s.onObject.object()).name.c_str(),
                       node ? node->title().c_str() : "?",
                       s.onObject.request().lit ? ", lit" : ", unlit");
    if (!s.onObject.problem().empty()) {
        ImGui::SameLine();
        ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", s.onObject.problem().c_str());
    }
}

}  // namespace

PreviewChoices GraphPluginState::previewChoices(const EditorContext& e) {
    PreviewChoices choices;
    auto mesh = previewMeshes.find(session->file().string());
    choices.mesh = mesh == previewMeshes.end() ? PreviewMesh::Sphere : mesh->second;
    choices.outputs = editor.previewOutputs();
    if (choices.mesh != PreviewMesh::Object) return choices;
    NodeId node = e.selection;
    std::vector<const Mesh*> meshes;
    glm::mat4 world(0.0f);
    if (node != kNoNode && node < e.scene.nodes.size()) {
        for (const MeshRenderer& r : e.scene.node(node).renderers) meshes.push_back(r.mesh.get());
        world = e.scene.worldMatrix(node);
    }
    if (node != objectMesh.node || meshes != objectMesh.meshes || world != objectMesh.world)
        objectMesh = {node, world, meshes, objectPreviewMesh(e.scene, node)};
    choices.objectMesh = objectMesh.mesh;
    return choices;
}

void GraphPluginState::onObjectRequest(EditorContext& e, const OnObjectRequest& request) {
    if (request.node == sg::kNoNode) {
        onObject.stop(e);
        return;
    }
    if (e.selection == kNoNode || e.selection >= e.scene.nodes.size() ||
        e.scene.node(e.selection).renderers.empty())
        return;
    onObject.start(e, e.selection, request, material);
}

void GraphEditorPlugin::drawPanel(EditorContext& e) {
    GraphPluginState& s = *mState;
    s.panelHasKeys = false;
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
    drawPreviewMeshMenu(e, s);
    ImGui::SameLine();
    drawStatusLine(s);
    drawOnObjectStatus(e, s);
    s.view.onObject = s.onObject.request();
    bool target = canHoldMaterial(e, e.selection);
    s.view.onObjectTarget = target ? e.scene.node(e.selection).name : "";
    s.panelHasKeys = ImGui::IsWindowHovered(ImGuiHoveredFlags_ChildWindows) ||
                     (ImGui::IsWindowFocused(ImGuiFocusedFlags_ChildWindows) &&
                      !ImGui::IsWindowHovered(ImGuiHoveredFlags_AnyWindow));
    s.editor.draw(*s.session, s.view);
    if (std::optional<OnObjectRequest> request = s.editor.takeOnObjectRequest())
        s.onObjectRequest(e, *request);
    s.checkEdits(e);  // an edit made in the panel starts compiling now, not next frame
}

}  // namespace loom::plugin
