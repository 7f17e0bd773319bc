// The editor shell: a GLFW window with Dear ImGui panels around the real renderer.
#include "engine/editor.h"

#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <iostream>
#include <vector>

#include "editor_gizmos.h"
#include "editor_materials.h"
#include "engine/behaviour.h"
#include "engine/project.h"
#include "engine/scene_edit.h"

namespace loom {

void EditorContext::message(const std::string& text) {
    log.push_back(
        makeDiagnostic(DiagnosticCode::EditorMessage, Severity::Note, "", "", 0, 0, text));
}

glm::vec3 EulerAngles::degrees(NodeId node, const glm::quat& rotation) {
    if (node != mNode || rotation != mRotation) {
        mNode = node;
        mRotation = rotation;
        mDegrees = glm::degrees(glm::eulerAngles(rotation));
    }
    return mDegrees;
}

glm::quat EulerAngles::set(glm::vec3 degrees) {
    mDegrees = degrees;
    mRotation = glm::quat(glm::radians(degrees));
    return mRotation;
}

static std::vector<EditorPluginFactory>& pluginFactories() {
    static std::vector<EditorPluginFactory> factories;
    return factories;
}
void registerEditorPlugin(EditorPluginFactory factory) {
    pluginFactories().push_back(std::move(factory));
}

// [SECTION] Orbit camera
namespace {

struct OrbitCamera {
    glm::vec3 target{0.0f};
    float yaw = 0.0f, pitch = -0.4f, distance = 5.0f;
    float fov = 0.8f;

    glm::vec3 position() const {
        glm::vec3 back(std::cos(pitch) * std::sin(yaw), -std::sin(pitch),
                       std::cos(pitch) * std::cos(yaw));
        return target + back * distance;
    }
    View view(float aspect) const {
        View v;
        v.position = position();
        v.view = glm::lookAt(v.position, target, glm::vec3(0, 1, 0));
        v.projection = glm::perspective(fov, aspect, std::max(0.01f, distance * 0.01f),
                                        distance * 50.0f + 100.0f);
        return v;
    }
    // Starts where the scene's camera looks, orbiting the point it looks at.
    void frame(const Scene& scene) {
        View v = sceneCameraView(scene, scene.firstCamera(), 1.0f);
        glm::vec3 forward = -glm::vec3(glm::inverse(v.view)[2]);
        glm::vec3 center(0.0f);
        int count = 0;
        for (NodeId id = 0; id < scene.nodes.size(); ++id)
            for (const MeshRenderer& r : scene.node(id).renderers)
                if (r.mesh)
                    center += r.mesh->bounds.transformed(scene.worldMatrix(id)).center(), ++count;
        if (count) center /= float(count);
        distance = std::max(0.5f, glm::dot(center - v.position, forward));
        target = v.position + forward * distance;
        pitch = std::asin(std::clamp(forward.y, -1.0f, 1.0f));
        yaw = std::atan2(-forward.x, -forward.z);
    }
};

// [SECTION] Editor state
enum class Maximized { None, Scene, Panel };

// Where the splits between the panels are (pixels; the scene view's share of the centre).
struct EditorLayout {
    float left = 240, right = 320, bottom = 150, split = 0.5f;
    Maximized maximized = Maximized::None;
};

struct EditorState {
    std::unique_ptr<Scene> scene;
    AssetCache assets;
    std::unique_ptr<Renderer> renderer;
    std::unique_ptr<EditorContext> context;
    std::vector<std::unique_ptr<EditorPlugin>> plugins;
    OrbitCamera camera;
    RenderTarget sceneTarget{16, 16};
    std::unique_ptr<PlayMode> play;
    glm::vec2 viewOrigin{0.0f}, viewSize{0.0f};
    EulerAngles euler;  // the inspector's rotation field
    GLFWwindow* window = nullptr;
    // Scene undo: a change becomes a step once nothing is being dragged (scene_edit.h).
    std::unique_ptr<SceneHistory> history;
    std::string stepName = "Edit";  // what the next recorded step is called
    gizmo::TransformGizmo gizmo;
    editor::MaterialPicker materialPicker;
    bool gizmoHot = false;  // the mouse is over a gizmo handle or drags one
    // The first plugin panel's window, as this frame saw it: scene shortcuts leave the keys
    // to it while the mouse is over it (the graph keeps its own undo).
    bool panelHovered = false, panelFocused = false;
    std::string title;                     // the window's, as last set
    bool askToQuit = false, quit = false;  // closing with unsaved changes asks first
    EditorLayout layout;
    bool sceneHovered = false;  // the mouse is over the scene view's window
    // Edits that change the node list wait until the panels are drawn (the hierarchy holds
    // references into it while it draws).
    std::vector<std::function<void()>> afterUi;
};

// The last item drawn, remembered under its label for scripts (EditorContext::widgets).
bool remembered(EditorState& s, const char* label, bool clicked);

// Makes what changed since the last step one undo step (not while playing: Stop puts the
// scene back, and Play changes are no edit).
void recordStep(EditorState& s, const std::string& what) {
    if (s.context->playing) return;
    if (s.history->record(*s.scene, what)) s.context->sceneUnsaved = s.history->unsaved();
    s.stepName = "Edit";
}

bool remembered(EditorState& s, const char* label, bool clicked) {
    ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
    s.context->widgets[label] = {(a.x + b.x) * 0.5f, (a.y + b.y) * 0.5f};
    return clicked;
}

void select(EditorState& s, NodeId node) {
    s.context->selection = node;
    for (auto& p : s.plugins) p->onSelect(*s.context, node);
}

// A selection that an undo or a delete left pointing past the nodes is cleared.
void keepSelectionValid(EditorState& s) {
    if (s.context->selection != kNoNode && s.context->selection >= s.scene->nodes.size())
        select(s, kNoNode);
}

void setPlaying(EditorState& s, bool playing) {
    if (playing == s.context->playing) return;
    if (playing) {
        recordStep(s, s.stepName);  // what was edited before Play is a step of its own
        std::vector<Diagnostic> problems;
        s.play->play(problems);
        s.context->log.insert(s.context->log.end(), problems.begin(), problems.end());
    } else {
        s.play->stop();  // every scene object as before Play; material asset edits stay
        s.history->resync(*s.scene);
    }
    s.context->playing = playing;
    for (auto& p : s.plugins) p->onPlay(*s.context, playing);
}

// [SECTION] Panels
// Saves the scene over the file it came from (not while playing: Play changes are temporary).
bool saveScene(EditorState& s) {
    if (s.context->playing) {
        s.context->message("stop playing to save the scene");
        return false;
    }
    recordStep(s, s.stepName);
    std::vector<Diagnostic> problems;
    bool saved = saveGltfScene(*s.scene, s.scene->path, problems);
    if (saved) {
        s.history->markSaved();
        s.context->sceneUnsaved = false;
        s.context->message("saved " + s.scene->path);
    }
    s.context->log.insert(s.context->log.end(), problems.begin(), problems.end());
    return saved;
}

// [SECTION] Scene edits: undo, create, duplicate, delete, frame
void undoScene(EditorState& s, bool redo) {
    if (s.context->playing) {
        s.context->message("stop playing to undo scene edits");
        return;
    }
    bool done = redo ? s.history->redo(*s.scene) : s.history->undo(*s.scene);
    if (!done) return;
    s.context->sceneUnsaved = s.history->unsaved();
    keepSelectionValid(s);
    select(s, s.context->selection);  // plugins look at the node again (its material may differ)
}

// A new node where the scene view looks (Unity puts it at the view's pivot), selected.
void createInScene(EditorState& s, CreateKind kind) {
    recordStep(s, s.stepName);
    NodeId id = createNode(*s.scene, s.assets, kind, s.camera.target);
    recordStep(s, std::string("Create ") + createKindName(kind));
    select(s, id);
}

void duplicateSelection(EditorState& s) {
    if (s.context->selection == kNoNode) return;
    recordStep(s, s.stepName);
    NodeId copy = duplicateNode(*s.scene, s.context->selection);
    recordStep(s, "Duplicate");
    select(s, copy);
}

void deleteSelection(EditorState& s) {
    if (s.context->selection == kNoNode) return;
    recordStep(s, s.stepName);
    deleteNode(*s.scene, s.context->selection);
    select(s, kNoNode);
    recordStep(s, "Delete");
}

// The world box of a node's meshes, or a small one around its position (a light, an empty).
Bounds worldBounds(const Scene& scene, NodeId id) {
    glm::mat4 world = scene.worldMatrix(id);
    glm::vec3 at(world[3]);
    Bounds b{at - 0.5f, at + 0.5f};
    bool any = false;
    for (const MeshRenderer& r : scene.node(id).renderers) {
        if (!r.mesh) continue;
        Bounds m = r.mesh->bounds.transformed(world);
        b = any ? Bounds{glm::min(b.min, m.min), glm::max(b.max, m.max)} : m;
        any = true;
    }
    return b;
}

// F: the orbit camera turns around the selection, close enough that it fills the view.
void frameSelection(EditorState& s) {
    if (s.context->selection == kNoNode) return;
    Bounds b = worldBounds(*s.scene, s.context->selection);
    float radius = std::max(0.25f, glm::length(b.max - b.min) * 0.5f);
    s.camera.target = b.center();
    s.camera.distance = radius / std::sin(s.camera.fov * 0.5f) * 1.1f;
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
    if (ImGui::IsItemClicked()) select(s, id);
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
void drawMaterialPicker(EditorState& s, NodeId id, MeshRenderer& r, size_t primitive) {
    std::string label = "Change material " + std::to_string(primitive);
    if (remembered(s, label.c_str(), ImGui::Button("Change..."))) {
        s.materialPicker.open(projectRootOf(s.scene->path));  // looked up on a click only
        ImGui::OpenPopup("pick material");
    }
    if (!ImGui::BeginPopup("pick material")) return;
    std::string chosen = s.materialPicker.draw(s.context->widgets);
    if (!chosen.empty()) {
        r.material = s.assets.material((s.materialPicker.root() / chosen).string());
        s.stepName = "Assign material";
        s.afterUi.push_back([&s, id] { select(s, id); });
        ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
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
            std::string material =
                r.material ? (r.material->path.empty() ? r.material->name : r.material->path)
                           : "(none)";
            ImGui::TextWrapped("Material: %s", material.c_str());
            drawMaterialPicker(s, id, r, i);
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
    if (click) {
        glm::vec2 local = (glm::vec2(io.MousePos.x, io.MousePos.y) - s.viewOrigin) / s.viewSize;
        glm::vec2 ndc(local.x * 2.0f - 1.0f, 1.0f - local.y * 2.0f);
        View v = c.view(s.viewSize.x / s.viewSize.y);
        glm::mat4 inverse = glm::inverse(v.projection * v.view);
        glm::vec4 a = inverse * glm::vec4(ndc, -1.0f, 1.0f),
                  b = inverse * glm::vec4(ndc, 1.0f, 1.0f);
        glm::vec3 from = glm::vec3(a) / a.w, to = glm::vec3(b) / b.w;
        select(s, pickNode(*s.scene, from, glm::normalize(to - from)));
    }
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
    if (w != s.sceneTarget.width() || h != s.sceneTarget.height()) s.sceneTarget.resize(w, h);
    View view = s.camera.view(float(w) / float(h));
    s.renderer->render(*s.scene, view, s.sceneTarget);
    if (s.context->selection != kNoNode && s.context->selection < s.scene->nodes.size())
        s.renderer->drawOutline(*s.scene, view, s.sceneTarget, s.context->selection,
                                glm::vec4(1.0f, 0.55f, 0.1f, 1.0f));
    glDisable(GL_FRAMEBUFFER_SRGB);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    ImVec2 origin = ImGui::GetCursorScreenPos();
    s.viewOrigin = {origin.x, origin.y};
    s.viewSize = {float(w), float(h)};
    s.context->view = view;
    s.context->viewOrigin = s.viewOrigin;
    s.context->viewSize = s.viewSize;
    s.context->sceneView = &s.sceneTarget;
    ImGui::Image(reinterpret_cast<ImTextureID>(uintptr_t(s.sceneTarget.displayTexture())),
                 ImVec2(float(w), float(h)), ImVec2(0, 1), ImVec2(1, 0));
    bool hovered = ImGui::IsItemHovered();
    drawGizmos(s, view, hovered);
    handleSceneInput(s, hovered);
}

// [SECTION] Keys, the title and closing
// Ctrl+S saves from anywhere; the scene's other keys act unless a text field has the keys or
// the graph panel does (the mouse over it, or it focused with the mouse over no window).
void handleShortcuts(EditorState& s) {
    ImGuiIO& io = ImGui::GetIO();
    if (io.WantTextInput) return;
    auto pressed = [](int key) { return ImGui::IsKeyPressed(key, false); };
    if (io.KeyCtrl && pressed(GLFW_KEY_S)) s.afterUi.push_back([&s] { saveScene(s); });
    // Shift+Space (Unity's): the scene view or the panel under the mouse fills the window.
    if (io.KeyShift && !io.KeyCtrl && pressed(GLFW_KEY_SPACE)) {
        Maximized& m = s.layout.maximized;
        Maximized under = s.panelHovered   ? Maximized::Panel
                          : s.sceneHovered ? Maximized::Scene
                                           : Maximized::None;
        m = m != Maximized::None ? Maximized::None : under;
    }
    bool graphHasKeys =
        s.panelHovered || (s.panelFocused && !ImGui::IsWindowHovered(ImGuiHoveredFlags_AnyWindow));
    if (graphHasKeys) return;
    if (io.KeyCtrl && pressed(GLFW_KEY_Z))
        s.afterUi.push_back([&s, redo = io.KeyShift] { undoScene(s, redo); });
    if (io.KeyCtrl && pressed(GLFW_KEY_Y)) s.afterUi.push_back([&s] { undoScene(s, true); });
    if (io.KeyCtrl && pressed(GLFW_KEY_D)) s.afterUi.push_back([&s] { duplicateSelection(s); });
    if (pressed(GLFW_KEY_DELETE)) s.afterUi.push_back([&s] { deleteSelection(s); });
    if (io.KeyCtrl || io.KeyShift) return;
    if (pressed(GLFW_KEY_F)) frameSelection(s);
    if (pressed(GLFW_KEY_W)) s.context->gizmoMode = GizmoMode::Translate;
    if (pressed(GLFW_KEY_E)) s.context->gizmoMode = GizmoMode::Rotate;
    if (pressed(GLFW_KEY_R)) s.context->gizmoMode = GizmoMode::Scale;
}

// Closing the window with unsaved scene changes asks, as every editor does.
void drawQuitPrompt(EditorState& s) {
    if (s.askToQuit) ImGui::OpenPopup("Unsaved changes");
    s.askToQuit = false;
    if (!ImGui::BeginPopupModal("Unsaved changes", nullptr, ImGuiWindowFlags_AlwaysAutoResize))
        return;
    ImGui::Text("Save the changes to %s before closing?", s.scene->path.c_str());
    if (remembered(s, "Save and close", ImGui::Button("Save"))) {
        s.quit = saveScene(s);  // a failed save stays open, its problems shown
        ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (remembered(s, "Don't Save", ImGui::Button("Don't Save"))) {
        s.quit = true;
        ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (remembered(s, "Cancel", ImGui::Button("Cancel"))) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
}

// "Loom editor - scenes/entrance.gltf *" while the scene has unsaved changes.
void updateTitle(EditorState& s) {
    std::string title = "Loom editor - " + s.scene->path + (s.context->sceneUnsaved ? " *" : "");
    if (title == s.title) return;
    s.title = title;
    glfwSetWindowTitle(s.window, title.c_str());
}

// [SECTION] Layout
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

// Toolbar on top, hierarchy left, inspector right, problems below, the scene view in the
// middle — split with the first plugin panel when a plugin has one. The splits can be
// dragged; Shift+Space maximizes the scene view or the panel under the mouse, and back.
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
        place(0, toolbar, left, H - toolbar);
        ImGui::Begin("Hierarchy", nullptr, fixed);
        for (NodeId root : s.scene->roots) drawHierarchyNode(s, root);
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
    if (whole) return;
    place(left, toolbar + centerH, centerW, bottom);
    ImGui::Begin("Problems", nullptr, fixed);
    drawProblems(s);
    ImGui::End();
    const float grip = 6.0f;
    drawSplit("##split-left", {left - grip * 0.5f, toolbar}, {grip, H - toolbar}, true, 1.0f,
              l.left, 120.0f, W * 0.35f);
    drawSplit("##split-right", {W - right - grip * 0.5f, toolbar}, {grip, H - toolbar}, true, -1.0f,
              l.right, 200.0f, W * 0.45f);
    drawSplit("##split-bottom", {left, toolbar + centerH - grip * 0.5f}, {centerW, grip}, false,
              -1.0f, l.bottom, 60.0f, H * 0.5f);
    if (panel) {
        float split = l.split * centerW;
        drawSplit("##split-panel", {left + sceneW - grip * 0.5f, toolbar}, {grip, centerH}, true,
                  1.0f, split, centerW * 0.15f, centerW * 0.85f);
        l.split = split / std::max(centerW, 1.0f);
    }
}

}  // namespace

// [SECTION] Key taps shorter than a frame
// ImGui 1.86 reads the keys as held-down state once per frame, so a key pressed and released
// between two frames was never seen: a quick tap of Enter did not commit a field, Ctrl+Z or
// Ctrl+S did nothing (on llvmpipe the editor draws 10-25 frames a second, and a tap lasts
// 30-100 ms). The editor's key callback holds releases back until a frame has seen the keys
// pressed before them, as ImGui 1.87's event queue does.
namespace {
struct HeldRelease {
    int key, scancode, mods;
};
bool gUnseenPress = false;  // a key was pressed since the last ImGui::NewFrame
std::vector<HeldRelease> gHeldReleases;

void keyCallback(GLFWwindow* window, int key, int scancode, int action, int mods) {
    // While any press is unseen, every release waits, so that a chord keeps its order: in a
    // quick Ctrl+S, Ctrl may be seen in one frame and S pressed and Ctrl released before the
    // next, which must still see Ctrl down with S.
    if (action == GLFW_RELEASE && gUnseenPress) {
        gHeldReleases.push_back({key, scancode, mods});
        return;
    }
    if (action == GLFW_PRESS) gUnseenPress = true;
    ImGui_ImplGlfw_KeyCallback(window, key, scancode, action, mods);
}

// At the end of a frame: it has seen every key pressed so far (events come only from
// glfwPollEvents, at the start of the next).
void releaseHeldKeys(GLFWwindow* window) {
    gUnseenPress = false;
    std::vector<HeldRelease> held;
    held.swap(gHeldReleases);
    for (const HeldRelease& r : held)
        ImGui_ImplGlfw_KeyCallback(window, r.key, r.scancode, GLFW_RELEASE, r.mods);
}
}  // namespace

// [SECTION] Main loop
// A script's input replaces what GLFW reported this frame.
static void applyInput(const EditorInput& input) {
    ImGuiIO& io = ImGui::GetIO();
    io.MousePos = ImVec2(input.mouse.x, input.mouse.y);
    for (int b = 0; b < 3; ++b) io.MouseDown[b] = input.buttons[b];
    io.MouseWheel += input.wheel;
    io.KeyCtrl = input.ctrl;
    io.KeyShift = input.shift;
    for (bool& down : io.KeysDown) down = false;
    for (int key : input.keys)
        if (key >= 0 && key < int(IM_ARRAYSIZE(io.KeysDown))) io.KeysDown[key] = true;
    if (!input.text.empty()) io.AddInputCharactersUTF8(input.text.c_str());
}

// Loads the scene and makes what works on it: renderer, Play mode, the plugins and the
// context they see, the orbit camera. A scene with errors opens all the same, its problems
// in the Problems panel (as Unity and Godot open one); false when nothing could be read.
static bool loadScene(EditorState& s, const std::string& path) {
    std::vector<Diagnostic> problems;
    s.scene = loadGltfScene(path, s.assets, problems);
    for (const Diagnostic& d : problems) std::cerr << d.format() << '\n';
    if (!s.scene) return false;
    s.renderer = std::make_unique<Renderer>(s.assets);
    s.play = std::make_unique<PlayMode>(*s.scene);
    s.context = std::make_unique<EditorContext>(EditorContext{*s.scene, s.assets, *s.renderer});
    s.context->log = problems;
    for (auto& make : pluginFactories()) s.plugins.push_back(make());
    s.camera.frame(*s.scene);
    s.history = std::make_unique<SceneHistory>(*s.scene);
    return true;
}

// A script's input is the only input (EditorOptions::script): the window's focus is not
// passed on either. When another window takes the focus (tests run editors side by side on
// one X server), ImGui 1.86 clears every key held at its next frame, and a scripted Ctrl+Z
// in that frame was lost.
static void startImGui(GLFWwindow* window, bool scripted) {
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForOpenGL(window, true);
    glfwSetKeyCallback(window, keyCallback);  // in place of the backend's, which it calls
    if (scripted) glfwSetWindowFocusCallback(window, nullptr);
    gUnseenPress = false;
    gHeldReleases.clear();
    ImGui_ImplOpenGL3_Init("#version 450");
}

static void stopImGui() {
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
}

// --play and --select: as if the user pressed Play and clicked the node.
static void applyStartOptions(EditorState& s, const EditorOptions& o) {
    if (o.startPlaying) setPlaying(s, true);
    if (o.select.empty()) return;
    NodeId node = s.scene->find(o.select);
    if (node == kNoNode)
        std::cerr << "loom edit: no node named '" << o.select << "'\n";
    else
        select(s, node);
}

// Time goes on for Play mode's behaviours, the plugins and the shaders' loom_Time.
static void advanceTime(EditorState& s, float dt) {
    s.play->update(dt);
    for (auto& p : s.plugins) p->onFrame(*s.context, dt);
    if (s.play->playing()) s.renderer->time = s.play->time();
}

// Builds this frame's UI, with the script's input in place of the user's when there is a
// script; false when the script has finished.
static bool buildUi(EditorState& s, const EditorOptions& o, EditorInput& input, int frame,
                    int width, int height) {
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    bool scriptGoesOn = true;
    if (o.script) {
        input.wheel = 0.0f;
        input.text.clear();
        scriptGoesOn = o.script(*s.context, input, frame);
        applyInput(input);
    }
    ImGui::NewFrame();
    s.context->widgets.clear();
    drawLayout(s, width, height);
    handleShortcuts(s);
    drawQuitPrompt(s);
    std::vector<std::function<void()>> edits;
    edits.swap(s.afterUi);
    for (const auto& edit : edits) edit();
    if (!ImGui::IsAnyItemActive() && !s.gizmo.dragging()) recordStep(s, s.stepName);
    updateTitle(s);
    ImGui::Render();
    return scriptGoesOn;
}

// Draws the UI built into the window's back buffer.
static void drawUi(int width, int height) {
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glDisable(GL_FRAMEBUFFER_SRGB);
    glViewport(0, 0, width, height);
    glClearColor(0.1f, 0.1f, 0.11f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

static void writeScreenshot(const std::string& path, int width, int height) {
    RenderTarget window;
    window.resize(width, height);
    writePng(path, window.readPixels());
}

// Frame after frame until the window closes, `frames` are drawn or the script has finished.
static void runFrames(GpuContext& gpu, EditorState& s, const EditorOptions& o) {
    EditorInput input;
    auto last = std::chrono::steady_clock::now();
    for (int frame = 0; !s.quit; ++frame) {
        glfwPollEvents();
        if (glfwWindowShouldClose(gpu.window())) {
            glfwSetWindowShouldClose(gpu.window(), GLFW_FALSE);
            bool ask = s.context->sceneUnsaved && !o.script && o.frames == 0;
            if (!ask) break;
            s.askToQuit = true;
        }
        auto now = std::chrono::steady_clock::now();
        advanceTime(s, std::chrono::duration<float>(now - last).count());
        last = now;
        int w = 0, h = 0;
        gpu.framebufferSize(w, h);
        bool scriptGoesOn = buildUi(s, o, input, frame, w, h);
        releaseHeldKeys(gpu.window());
        drawUi(w, h);
        bool lastFrame = (o.frames > 0 && frame + 1 >= o.frames) || !scriptGoesOn;
        if (lastFrame && !o.screenshot.empty()) writeScreenshot(o.screenshot, w, h);
        gpu.swapBuffers();
        if (lastFrame) break;
    }
}

int runEditor(const EditorOptions& o) {
    std::string error;
    auto gpu =
        GpuContext::createWindow(o.width, o.height, "Loom editor - " + o.scene, error, o.fitScreen);
    if (!gpu) {
        std::cerr << "loom edit: " << error << '\n';
        return 1;
    }
    EditorState s;
    s.window = gpu->window();
    if (!loadScene(s, o.scene)) return 1;
    startImGui(gpu->window(), bool(o.script));
    applyStartOptions(s, o);
    runFrames(*gpu, s, o);
    stopImGui();
    return 0;
}

// [SECTION] Picking
// Moller-Trumbore against every triangle of every renderer: scenes an editor opens are small.
NodeId pickNode(const Scene& scene, glm::vec3 origin, glm::vec3 direction) {
    NodeId best = kNoNode;
    float nearest = 1e30f;
    for (NodeId id = 0; id < scene.nodes.size(); ++id) {
        glm::mat4 world = scene.worldMatrix(id);
        for (const MeshRenderer& r : scene.node(id).renderers) {
            if (!r.mesh) continue;
            const auto& v = r.mesh->vertices;
            const auto& idx = r.mesh->indices;
            for (size_t t = 0; t + 2 < idx.size(); t += 3) {
                if (idx[t] >= v.size() || idx[t + 1] >= v.size() || idx[t + 2] >= v.size())
                    continue;
                glm::vec3 a = glm::vec3(world * glm::vec4(v[idx[t]].position, 1.0f));
                glm::vec3 e1 = glm::vec3(world * glm::vec4(v[idx[t + 1]].position, 1.0f)) - a;
                glm::vec3 e2 = glm::vec3(world * glm::vec4(v[idx[t + 2]].position, 1.0f)) - a;
                glm::vec3 p = glm::cross(direction, e2);
                float det = glm::dot(e1, p);
                if (std::abs(det) < 1e-12f) continue;
                glm::vec3 s = origin - a;
                float u = glm::dot(s, p) / det;
                if (u < 0.0f || u > 1.0f) continue;
                glm::vec3 q = glm::cross(s, e1);
                float w = glm::dot(direction, q) / det;
                if (w < 0.0f || u + w > 1.0f) continue;
                float distance = glm::dot(e2, q) / det;
                if (distance > 0.0f && distance < nearest) nearest = distance, best = id;
            }
        }
    }
    return best;
}

}  // namespace loom
