// Scene edits through the editor: undo steps, Play / Stop, save, create, duplicate, delete,
// frame, and the keys that do them. Takes the editor's state; gives the scene changed and
// recorded as undo steps (scene_edit.h).
#include <imgui.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "editor_internal.h"

namespace loom::editor {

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

void reparent(EditorState& s, NodeId node, NodeId parent) {
    if (node >= s.scene->nodes.size() || s.scene->node(node).parent == parent) return;
    if (!reparentNode(*s.scene, node, parent)) {
        s.context->message("a node cannot go under itself or one of its children");
        return;
    }
    s.stepName = "Reparent";
}

void requestScene(EditorState& s, const std::string& path) {
    std::error_code ec;
    if (std::filesystem::equivalent(path, s.scene->path, ec)) return;  // open already
    s.sceneToOpen = path;
    if (s.context->sceneUnsaved)
        s.askToOpen = true;
    else
        s.openSceneNow = true;
}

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

void assignMaterial(EditorState& s, NodeId node, int primitive, const std::string& path) {
    if (node == kNoNode || node >= s.scene->nodes.size()) return;
    recordStep(s, s.stepName);
    std::shared_ptr<Material> material = s.assets.material(path);
    std::vector<MeshRenderer>& renderers = s.scene->node(node).renderers;
    for (size_t i = 0; i < renderers.size(); ++i)
        if (primitive < 0 || size_t(primitive) == i) renderers[i].material = material;
    recordStep(s, "Assign material");
    select(s, node);  // plugins look at the node again (the graph of its new material)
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

// "Loom editor - scenes/entrance.gltf *" while the scene has unsaved changes.
void updateTitle(EditorState& s) {
    std::string title = "Loom editor - " + s.scene->path + (s.context->sceneUnsaved ? " *" : "");
    if (title == s.title) return;
    s.title = title;
    glfwSetWindowTitle(s.window, title.c_str());
}

}  // namespace loom::editor
