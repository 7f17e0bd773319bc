// The editor's panels: toolbar, hierarchy, inspector, problems, the scene view (the real
// renderer, orbit camera, picking, gizmos) and the quit prompt. Takes the editor's state;
// gives ImGui windows' contents and edits (undo steps recorded by editor_actions.cpp).
#include <utility>

#include <imgui.h>

#include "editor_internal.h"
#include "engine/project.h"
#include "engine/startup.h"

namespace loom::editor {

PickHit pickAt(const EditorState& s, ImVec2 mouse);

// A material dragged from the asset browser over the last item drawn (a hierarchy row:
// `onto` that node; the scene view: nullopt, the primitive under the mouse) is outlined in
// the scene view, and assigned when dropped.
void acceptMaterialDrop(EditorState& s, std::optional<PickHit> onto) {
    if (!ImGui::BeginDragDropTarget()) return;
    const ImGuiPayload* payload = ImGui::AcceptDragDropPayload(
        kMaterialPayload, ImGuiDragDropFlags_AcceptBeforeDelivery |
                              (onto ? 0 : ImGuiDragDropFlags_AcceptNoDrawDefaultRect));
    if (payload) {
        PickHit hit = onto ? *onto : pickAt(s, ImGui::GetIO().MousePos);
        s.dropTarget = hit;
        std::string path(static_cast<const char*>(payload->Data));
        if (payload->IsDelivery() && hit.node != kNoNode)
            s.afterUi.push_back(
                [&s, hit, path] { assignMaterial(s, hit.node, hit.primitive, path); });
    }
    ImGui::EndDragDropTarget();
}

// A dragged hierarchy row dropped on the last item: under `parent` (kNoNode: a root).
static void acceptNodeDrop(EditorState& s, NodeId parent) {
    if (!ImGui::BeginDragDropTarget()) return;
    if (const ImGuiPayload* payload = ImGui::AcceptDragDropPayload(kNodePayload)) {
        NodeId moved = *static_cast<const NodeId*>(payload->Data);
        s.afterUi.push_back([&s, moved, parent] { reparent(s, moved, parent); });
    }
    ImGui::EndDragDropTarget();
}

void drawHierarchyRootDrop(EditorState& s) {
    // Only while a row is dragged: otherwise the space is the window's own (its right-click
    // Create menu opens there, not over an item).
    const ImGuiPayload* dragged = ImGui::GetDragDropPayload();
    if (!dragged || !dragged->IsDataType(kNodePayload)) return;
    ImVec2 space = ImGui::GetContentRegionAvail();
    ImGui::Dummy(ImVec2(std::max(space.x, 1.0f), std::max(space.y, 24.0f)));
    acceptNodeDrop(s, kNoNode);
}

void drawCreateMenu(EditorState& s) {
    for (CreateKind kind :
         {CreateKind::PointLight, CreateKind::SpotLight, CreateKind::DirectionalLight,
          CreateKind::Cube, CreateKind::Sphere, CreateKind::Plane, CreateKind::Empty}) {
        if (kind == CreateKind::Cube || kind == CreateKind::Empty) ImGui::Separator();
        if (remembered(s, createKindName(kind), ImGui::MenuItem(createKindName(kind))))
            s.afterUi.push_back([&s, kind] { createInScene(s, kind); });
    }
}

void drawToolbar(EditorState& s) {
    const char* play = s.context->playing ? "Stop" : "Play";
    if (remembered(s, play, ImGui::Button(play))) setPlaying(s, !s.context->playing);
    ImGui::SameLine();
    if (remembered(s, "Save", ImGui::Button("Save"))) saveScene(s);
    ImGui::SameLine();
    ImGui::BeginDisabled(s.context->playing || !s.history->canUndo());
    if (remembered(s, "Undo", ImGui::Button("Undo")))
        s.afterUi.push_back([&s] { undoScene(s, false); });
    ImGui::EndDisabled();
    ImGui::SameLine();
    ImGui::BeginDisabled(s.context->playing || !s.history->canRedo());
    if (remembered(s, "Redo", ImGui::Button("Redo")))
        s.afterUi.push_back([&s] { undoScene(s, true); });
    ImGui::EndDisabled();
    ImGui::SameLine();
    if (remembered(s, "Create", ImGui::Button("Create"))) ImGui::OpenPopup("create");
    if (ImGui::BeginPopup("create")) {
        drawCreateMenu(s);
        ImGui::EndPopup();
    }
    ImGui::SameLine();
    const char* modes[] = {"Move (W)", "Rotate (E)", "Scale (R)"};
    for (int m = 0; m < 3; ++m) {
        ImGui::SameLine();
        if (ImGui::RadioButton(modes[m], s.context->gizmoMode == GizmoMode(m)))
            s.context->gizmoMode = GizmoMode(m);
    }
    ImGui::SameLine();
    ImGui::Checkbox("Local", &s.context->gizmoLocal);
    ImGui::SameLine();
    remembered(s, "Truth view", ImGui::Checkbox("Truth view", &s.context->truthView));
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip(
            "Embree's shadow rays from the points the GPU shaded, over the scene: "
            "false shadow magenta, false light green (of the selected light, or of "
            "every shadow-casting light)");
    if (s.context->truthView) {
        ImGui::SameLine();
        ImGui::BeginDisabled(s.context->playing);
        if (remembered(s, "Fix bias", ImGui::Button("Fix bias")))
            s.afterUi.push_back([&s] { fixBias(s); });
        ImGui::EndDisabled();
        if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
            ImGui::SetTooltip(s.context->playing
                                  ? "Stop playing to fix the bias (Play changes do not stay)"
                                  : "Sets the shadow bias with the fewest wrong pixels from "
                                    "this view (one undo step)");
    }
    ImGui::SameLine();
    ImGui::TextDisabled("%s%s", s.scene->path.c_str(), s.context->sceneUnsaved ? " *" : "");
}

void drawHierarchyNode(EditorState& s, NodeId id) {
    const Node& node = s.scene->node(id);
    ImGuiTreeNodeFlags flags = ImGuiTreeNodeFlags_OpenOnArrow | ImGuiTreeNodeFlags_DefaultOpen;
    if (node.children.empty()) flags |= ImGuiTreeNodeFlags_Leaf;
    if (s.context->selection == id) flags |= ImGuiTreeNodeFlags_Selected;
    const char* kind = node.light ? " (light)" : node.camera ? " (camera)" : "";
    bool open = ImGui::TreeNodeEx(reinterpret_cast<void*>(uintptr_t(id) + 1), flags, "%s%s",
                                  node.name.c_str(), kind);
    remembered(s, ("node:" + node.name).c_str(), false);
    if (ImGui::IsItemClicked()) select(s, id);
    // Drag a row onto another to put it under that one (Unity's and Godot's hierarchies).
    if (ImGui::BeginDragDropSource()) {
        ImGui::SetDragDropPayload(kNodePayload, &id, sizeof id);
        ImGui::TextUnformatted(node.name.c_str());
        ImGui::EndDragDropSource();
    }
    acceptNodeDrop(s, id);
    acceptMaterialDrop(s, PickHit{id, -1});  // a row takes a material for every primitive
    if (ImGui::BeginPopupContextItem()) {
        select(s, id);
        if (ImGui::MenuItem("Duplicate", "Ctrl+D"))
            s.afterUi.push_back([&s] { duplicateSelection(s); });
        if (ImGui::MenuItem("Delete", "Delete")) s.afterUi.push_back([&s] { deleteSelection(s); });
        ImGui::EndPopup();
    }
    if (!open) return;
    for (NodeId child : node.children) drawHierarchyNode(s, child);
    ImGui::TreePop();
}

void drawLightInspector(Light& light) {
    int type = int(light.type);
    const char* types[] = {"Directional", "Point", "Spot"};
    ImGui::Combo("Type", &type, types, 3);
    light.type = LightType(type);
    ImGui::ColorEdit3("Color", &light.color.x);
    ImGui::DragFloat("Intensity", &light.intensity, 0.1f, 0.0f, 1e5f);
    ImGui::DragFloat("Range (0: infinite)", &light.range, 0.05f, 0.0f, 1e4f);
    if (light.type == LightType::Spot) {
        float inner = glm::degrees(light.innerConeAngle),
              outer = glm::degrees(light.outerConeAngle);
        ImGui::DragFloat("Inner cone", &inner, 0.2f, 0.0f, outer);
        ImGui::DragFloat("Outer cone", &outer, 0.2f, inner, 90.0f);
        light.innerConeAngle = glm::radians(inner);
        light.outerConeAngle = glm::radians(outer);
    }
    ImGui::Checkbox("Cast shadows", &light.castShadows);
    ImGui::InputInt("Shadow resolution", &light.shadowResolution, 256, 1024);
    light.shadowResolution = std::clamp(light.shadowResolution, 16, 8192);
    ImGui::DragFloat("Shadow bias", &light.shadowBias, 0.01f, 0.0f, 20.0f);
}

// "Change..." opens the project's materials with a search field; the one clicked is assigned
// to this primitive (one undo step), and plugins look at the node again.
void drawMaterialPicker(EditorState& s, NodeId id, size_t primitive) {
    std::string label = "Change material " + std::to_string(primitive);
    if (remembered(s, label.c_str(), ImGui::Button("Change..."))) {
        s.materialPicker.open(projectRootOf(s.scene->path));  // looked up on a click only
        ImGui::OpenPopup("pick material");
    }
    if (!ImGui::BeginPopup("pick material")) return;
    std::string chosen = s.materialPicker.draw(s.context->widgets);
    if (!chosen.empty()) {
        std::string path = (s.materialPicker.root() / chosen).string();
        s.afterUi.push_back(
            [&s, id, primitive, path] { assignMaterial(s, id, int(primitive), path); });
        ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
}

const std::string& projectName(EditorState& s, const std::string& file) {
    auto it = s.projectNames.find(file);
    if (it == s.projectNames.end()) it = s.projectNames.emplace(file, pathInProject(file)).first;
    return it->second;
}

void drawInspector(EditorState& s) {
    NodeId id = s.context->selection;
    if (id == kNoNode || id >= s.scene->nodes.size()) {
        ImGui::TextDisabled("Click an object in the scene or the hierarchy.");
        return;
    }
    Node& node = s.scene->node(id);
    // Room on the right for the longest label ("Range (0: infinite)", "Shadow resolution").
    ImGui::PushItemWidth(-ImGui::CalcTextSize("Range (0: infinite)").x -
                         ImGui::GetStyle().ItemInnerSpacing.x * 2.0f);
    ImGui::Text("%s", node.name.c_str());
    if (ImGui::CollapsingHeader("Transform", ImGuiTreeNodeFlags_DefaultOpen)) {
        ImGui::DragFloat3("Position", &node.local.translation.x, 0.01f);
        glm::vec3 euler = s.euler.degrees(id, node.local.rotation);
        if (ImGui::DragFloat3("Rotation", &euler.x, 0.5f)) node.local.rotation = s.euler.set(euler);
        ImGui::DragFloat3("Scale", &node.local.scale.x, 0.01f);
    }
    for (size_t i = 0; i < node.renderers.size(); ++i) {
        MeshRenderer& r = node.renderers[i];
        ImGui::PushID(int(i));
        std::string header = node.renderers.size() > 1
                                 ? "Renderer (primitive " + std::to_string(i) + ")###renderer"
                                 : std::string("Renderer###renderer");
        if (ImGui::CollapsingHeader(header.c_str(), ImGuiTreeNodeFlags_DefaultOpen)) {
            std::string material =  // as the project names it, not where it is on the machine
                !r.material                ? "(none)"
                : r.material->path.empty() ? r.material->name
                                           : projectName(s, r.material->path);
            ImGui::TextWrapped("Material: %s", material.c_str());
            drawMaterialPicker(s, id, i);
            drawInstanceInspector(s, r.material);
            if (r.material && r.material->effect && r.material->effect->effect)
                ImGui::TextDisabled("Effect: %s", r.material->effect->effect->name.c_str());
            ImGui::Checkbox("Cast shadows", &r.castShadows);
            ImGui::Checkbox("Receive shadows", &r.receiveShadows);
        }
        ImGui::PopID();
    }
    if (node.light && ImGui::CollapsingHeader("Light", ImGuiTreeNodeFlags_DefaultOpen))
        drawLightInspector(*node.light);
    for (auto& p : s.plugins) p->drawInspector(*s.context, id);
    ImGui::PopItemWidth();
}

void drawProblems(EditorState& s) {
    auto show = [](const Diagnostic& d) {
        ImVec4 color = d.severity == Severity::Error     ? ImVec4(1.0f, 0.45f, 0.4f, 1.0f)
                       : d.severity == Severity::Warning ? ImVec4(1.0f, 0.8f, 0.3f, 1.0f)
                                                         : ImVec4(0.8f, 0.8f, 0.8f, 1.0f);
        // The editor's own messages ("saved ...") are not about a file: just the text.
        bool message = d.code == DiagnosticCode::EditorMessage;
        ImGui::TextColored(color, "%s", message ? d.message.c_str() : d.format().c_str());
    };
    ImGui::PushTextWrapPos(0.0f);  // long paths and GLSL lines wrap rather than run off
    for (const Diagnostic& d : s.assets.problems()) show(d);
    for (const Diagnostic& d : s.renderer->problems()) show(d);
    for (const Diagnostic& d : s.context->log) show(d);
    ImGui::PopTextWrapPos();
}

// What is under `mouse` (window pixels) in the scene view.
PickHit pickAt(const EditorState& s, ImVec2 mouse) {
    glm::vec2 local = (glm::vec2(mouse.x, mouse.y) - s.viewOrigin) / s.viewSize;
    glm::vec2 ndc(local.x * 2.0f - 1.0f, 1.0f - local.y * 2.0f);
    View v = s.camera.view(s.viewSize.x / s.viewSize.y);
    glm::mat4 inverse = glm::inverse(v.projection * v.view);
    glm::vec4 a = inverse * glm::vec4(ndc, -1.0f, 1.0f), b = inverse * glm::vec4(ndc, 1.0f, 1.0f);
    glm::vec3 from = glm::vec3(a) / a.w, to = glm::vec3(b) / b.w;
    return pickPrimitive(*s.scene, from, glm::normalize(to - from));
}

// Orbit with the right mouse button, pan with the middle, zoom with the wheel; a left click
// picks the object under the cursor.
void handleSceneInput(EditorState& s, bool hovered) {
    ImGuiIO& io = ImGui::GetIO();
    if (!hovered) return;
    OrbitCamera& c = s.camera;
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Right)) {
        c.yaw -= io.MouseDelta.x * 0.01f;
        c.pitch = std::clamp(c.pitch - io.MouseDelta.y * 0.01f, -1.5f, 1.5f);
    }
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Middle)) {
        View v = c.view(1.0f);
        glm::mat4 toWorld = glm::inverse(v.view);
        float scale = c.distance * 0.0015f;
        c.target +=
            (-glm::vec3(toWorld[0]) * io.MouseDelta.x + glm::vec3(toWorld[1]) * io.MouseDelta.y) *
            scale;
    }
    if (io.MouseWheel != 0.0f)
        c.distance = std::max(0.05f, c.distance * std::pow(0.9f, io.MouseWheel));
    bool click = ImGui::IsMouseReleased(ImGuiMouseButton_Left) &&
                 io.MouseDragMaxDistanceSqr[ImGuiMouseButton_Left] < 16.0f && !s.gizmoHot;
    if (click) select(s, pickAt(s, io.MousePos).node);
}

// The selection's light gizmo and its transform gizmo, over the image just drawn; a drag
// starts only with the mouse over the view, and goes on wherever the mouse goes.
void drawGizmos(EditorState& s, const View& view, bool hovered) {
    gizmo::ViewPlace place{view, s.viewOrigin, s.viewSize};
    NodeId node = s.context->selection;
    s.context->gizmo = {};
    s.gizmoHot = false;
    if (node == kNoNode || node >= s.scene->nodes.size()) return;
    ImDrawList* draw = ImGui::GetWindowDrawList();
    draw->PushClipRect(ImVec2(s.viewOrigin.x, s.viewOrigin.y),
                       ImVec2(s.viewOrigin.x + s.viewSize.x, s.viewOrigin.y + s.viewSize.y));
    gizmo::drawLight(*s.scene, node, place, draw);
    GizmoMode mode = s.context->gizmoMode;
    bool local = s.context->gizmoLocal;
    s.context->gizmo = gizmo::handlesOf(*s.scene, node, place, mode, local);
    bool grabbable = hovered || s.gizmo.dragging();
    s.gizmoHot =
        s.gizmo.update(*s.scene, node, place, mode, local, ImGui::GetIO().KeyCtrl, grabbable, draw);
    if (s.gizmo.dragging())
        s.stepName = mode == GizmoMode::Translate ? "Move"
                     : mode == GizmoMode::Rotate  ? "Rotate"
                                                  : "Scale";
    draw->PopClipRect();
}

void drawSceneView(EditorState& s) {
    ImVec2 size = ImGui::GetContentRegionAvail();
    int w = std::max(16, int(size.x)), h = std::max(16, int(size.y));
    if (!s.sceneTarget) s.sceneTarget = std::make_unique<RenderTarget>(w, h);
    RenderTarget& target = *s.sceneTarget;
    if (w != target.width() || h != target.height()) target.resize(w, h);
    View view = s.camera.view(float(w) / float(h));
    // What plugins have nodes drawn with (EditorContext::drawnWith), for this draw only.
    std::vector<std::pair<MeshRenderer*, std::shared_ptr<Material>>> own;
    for (const auto& [node, material] : s.context->drawnWith) {
        if (node >= s.scene->nodes.size() || !material) continue;
        for (MeshRenderer& r : s.scene->node(node).renderers)
            own.emplace_back(&r, std::exchange(r.material, material));
    }
    s.context->sceneStats = s.renderer->render(*s.scene, view, target);
    for (auto& [r, material] : own) r->material = std::move(material);
    s.sceneViewDrawn = true;
    if (s.context->selection != kNoNode && s.context->selection < s.scene->nodes.size())
        s.renderer->drawOutline(*s.scene, view, target, s.context->selection,
                                glm::vec4(1.0f, 0.55f, 0.1f, 1.0f));
    NodeId drop = s.dropShown.node;  // where a dragged material would go (last frame's)
    if (drop != kNoNode && drop < s.scene->nodes.size())
        s.renderer->drawOutline(*s.scene, view, target, drop, glm::vec4(0.3f, 0.85f, 1.0f, 1.0f));
    updateTruthView(s, view, w, h);
    bindWindowForUi();
    ImVec2 origin = ImGui::GetCursorScreenPos();
    s.viewOrigin = {origin.x, origin.y};
    s.viewSize = {float(w), float(h)};
    s.context->view = view;
    s.context->viewOrigin = s.viewOrigin;
    s.context->viewSize = s.viewSize;
    s.context->sceneView = &target;
    ImGui::Image(reinterpret_cast<ImTextureID>(uintptr_t(target.displayTexture())),
                 ImVec2(float(w), float(h)), ImVec2(0, 1), ImVec2(1, 0));
    bool hovered = ImGui::IsItemHovered();
    drawTruthView(s, s.viewOrigin, s.viewSize);
    if (s.context->sceneStats.pending > 0)  // a fast start: placeholders while shaders build
        ImGui::GetWindowDrawList()->AddText(ImVec2(origin.x + 8.0f, origin.y + 6.0f),
                                            IM_COL32(230, 230, 230, 255), "Compiling shaders...");
    acceptMaterialDrop(s, std::nullopt);  // onto the primitive under the mouse
    drawGizmos(s, view, hovered);
    handleSceneInput(s, hovered);
}

// Closing the window, or opening another scene, with unsaved scene changes asks, as every
// editor does.
void drawQuitPrompt(EditorState& s) {
    if (s.askToQuit || s.askToOpen) {
        s.promptOpens = s.askToOpen;
        ImGui::OpenPopup("Unsaved changes");
    }
    s.askToQuit = s.askToOpen = false;
    if (!ImGui::BeginPopupModal("Unsaved changes", nullptr, ImGuiWindowFlags_AlwaysAutoResize))
        return;
    bool opening = s.promptOpens;
    if (opening)
        ImGui::Text("Save the changes to %s before opening %s?", s.scene->path.c_str(),
                    s.sceneToOpen.c_str());
    else
        ImGui::Text("Save the changes to %s before closing?", s.scene->path.c_str());
    // Go on: close the window, or open the other scene at the next frame.
    auto goOn = [&] { (opening ? s.openSceneNow : s.quit) = true; };
    if (remembered(s, opening ? "Save and open" : "Save and close", ImGui::Button("Save"))) {
        if (saveScene(s)) goOn();  // a failed save stays, its problems shown
        ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (remembered(s, "Don't Save", ImGui::Button("Don't Save"))) {
        goOn();
        ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (remembered(s, "Cancel", ImGui::Button("Cancel"))) {
        if (opening) s.sceneToOpen.clear();
        ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
}

}  // namespace loom::editor
