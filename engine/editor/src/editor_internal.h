#pragma once
// What the editor's files share (editor.cpp: the window and the main loop; editor_actions.cpp:
// scene edits, undo and keys; editor_panels.cpp: toolbar, hierarchy, inspector, problems and
// the scene view; editor_layout.cpp: where they go): the orbit camera and the editor's state.
#include <glm/gtc/matrix_transform.hpp>
#include <glm/vec2.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "editor_browser.h"
#include "editor_gizmos.h"
#include "editor_instances.h"
#include "editor_materials.h"
#include "engine/behaviour.h"
#include "engine/editor.h"
#include "engine/scene_edit.h"
#include "engine/truth_view.h"

struct GLFWwindow;

namespace loom::editor {

// [SECTION] Orbit camera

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
    float left = 240, right = 320, bottom = 210, split = 0.5f;
    float assets = 0.62f;  // the asset browser's share of the bottom row (problems beside it)
    Maximized maximized = Maximized::None;
};

struct EditorState {
    std::unique_ptr<Scene> scene;
    AssetCache assets;
    std::unique_ptr<Renderer> renderer;
    std::unique_ptr<EditorContext> context;
    std::vector<std::unique_ptr<EditorPlugin>> plugins;
    OrbitCamera camera;
    std::unique_ptr<RenderTarget> sceneTarget;  // made at the first draw (GL: after the window)
    bool sceneViewDrawn = false;                // this frame (a small window may have none)
    std::unique_ptr<PlayMode> play;
    glm::vec2 viewOrigin{0.0f}, viewSize{0.0f};
    EulerAngles euler;  // the inspector's rotation field
    // The inspector's names of material files (pathInProject walks the folders up to the
    // project root: once per file, not every frame).
    std::map<std::string, std::string> projectNames;
    GLFWwindow* window = nullptr;
    // Scene undo: a change becomes a step once nothing is being dragged (scene_edit.h).
    std::unique_ptr<SceneHistory> history;
    std::string stepName = "Edit";  // what the next recorded step is called
    gizmo::TransformGizmo gizmo;
    editor::MaterialPicker materialPicker;
    InstanceEdit instance;  // the material instance the inspector shows
    bool gizmoHot = false;  // the mouse is over a gizmo handle or drags one
    // The first plugin panel's window, as this frame saw it: scene shortcuts leave the keys
    // to it while the mouse is over it (the graph keeps its own undo).
    bool panelHovered = false, panelFocused = false;
    std::string title;                     // the window's, as last set
    bool askToQuit = false, quit = false;  // closing with unsaved changes asks first
    // A scene asked for in the asset browser (double-click, Open): opened at the start of the
    // next frame once nothing stands in the way (unsaved changes ask first).
    std::string sceneToOpen;
    bool askToOpen = false, openSceneNow = false;
    bool promptOpens = false;  // the unsaved-changes prompt is for opening a scene, not closing
    bool fastStart = false;    // EditorOptions::startFast, for scenes opened later too
    EditorLayout layout;
    bool sceneHovered = false;  // the mouse is over the scene view's window
    // Edits that change the node list wait until the panels are drawn (the hierarchy holds
    // references into it while it draws).
    std::vector<std::function<void()>> afterUi;
    BrowserState browser;
    // While a material is dragged over the scene view: the object under the mouse, outlined.
    PickHit dropTarget, dropShown;  // this frame's, and the last frame's (outlined)
    // The truth view while it is on (editor_truth.cpp): what it computed, and its overlay as a
    // texture of the view's size, last set from compute number `truthOverlayComputed`.
    std::unique_ptr<TruthView> truth;
    std::unique_ptr<UiTexture> truthOverlay;
    glm::ivec2 truthOverlaySize{0};
    int truthOverlayComputed = -1;
};

// [SECTION] Actions (editor_actions.cpp)
// The last item drawn, remembered under its label for scripts (EditorContext::widgets).
bool remembered(EditorState& s, const char* label, bool clicked);
// Makes what changed since the last step one undo step (not while playing: Stop puts the
// scene back, and Play changes are no edit).
void recordStep(EditorState& s, const std::string& what);
void select(EditorState& s, NodeId node);
void setPlaying(EditorState& s, bool playing);
// Opens the scene at `path` in place of this one (asking first when this one has unsaved
// changes); the switch itself happens at the start of the next frame (editor.cpp).
void requestScene(EditorState& s, const std::string& path);
// Puts `node` under `parent` (kNoNode: a root) where it is in the world: one undo step; a
// node cannot go under itself or its own children (a message says so).
void reparent(EditorState& s, NodeId node, NodeId parent);
// Saves the scene over the file it came from (not while playing: Play changes are temporary).
bool saveScene(EditorState& s);
void undoScene(EditorState& s, bool redo);
void createInScene(EditorState& s, CreateKind kind);
void duplicateSelection(EditorState& s);
void deleteSelection(EditorState& s);
void frameSelection(EditorState& s);
void handleShortcuts(EditorState& s);
void updateTitle(EditorState& s);

// Puts the material file `path` on `node`'s primitive (every primitive for -1): one undo
// step, and plugins look at the node again.
void assignMaterial(EditorState& s, NodeId node, int primitive, const std::string& path);

// [SECTION] The asset browser (editor_browser.cpp)
// What a material dragged from the browser carries: its file's path (a C string).
inline constexpr const char* kMaterialPayload = "LOOM_MATERIAL";
inline constexpr const char* kTexturePayload = "LOOM_TEXTURE";  // a texture file's path
inline constexpr const char* kFilePayload = "LOOM_FILE";        // any other file's path
inline constexpr const char* kNodePayload = "LOOM_NODE";  // a hierarchy row dragged: its NodeId
void drawBrowser(EditorState& s);

// [SECTION] Asset files (editor_asset_files.cpp): the browser's file operations
// `item` (relative to the project root) as a path on the machine.
std::filesystem::path absoluteOf(const EditorState& s, const std::string& item);
void refresh(BrowserState& b);  // lists the project's files again
// Renames `item` to `name` in its folder (the extension kept when `name` has none); moves it
// into `folder` (relative to the root). Every file that names it is rewritten to name the new
// place (a moved file's own references too); one undo step each. Refused, with a message,
// where the file is in use in a way that cannot follow (docs/editor.md, "The asset browser").
void rename(EditorState& s, const std::string& item, std::string name);
void moveInto(EditorState& s, const std::string& item, const std::string& folder);
void duplicate(EditorState& s, const std::string& item);
void remove(EditorState& s, const std::string& item);  // refused while anything refers to it
void createInstance(EditorState& s, const std::string& item);  // of the material `item`
// A new asset of a plugin's `kind` (a folder when `plugin` is null) in the folder shown.
void create(EditorState& s, EditorPlugin* plugin, const std::string& kind);
// [SECTION] Panels (editor_panels.cpp)
void drawCreateMenu(EditorState& s);
void drawToolbar(EditorState& s);
void drawHierarchyNode(EditorState& s, NodeId id);
// The hierarchy's space below its rows: a node dropped there becomes a root.
void drawHierarchyRootDrop(EditorState& s);
void drawInspector(EditorState& s);
// `file` as the project names it ("materials/silver.mat"), worked out once per file.
const std::string& projectName(EditorState& s, const std::string& file);
void drawProblems(EditorState& s);
void drawSceneView(EditorState& s);
// Asks before closing, or before opening another scene, when the scene has unsaved changes.
void drawQuitPrompt(EditorState& s);

// [SECTION] The truth view (editor_truth.cpp)
// Computes the truth view of the scene view just drawn again when what it shows changed (on:
// EditorContext::truthView), or lets it go (off).
void updateTruthView(EditorState& s, const View& view, int width, int height);
// Its overlay over the scene view's image at `origin` (window pixels), its counts in a corner.
void drawTruthView(EditorState& s, glm::vec2 origin, glm::vec2 size);
// Fix bias (TruthView::fixBias) of the lights the truth view shows, from the scene view as last
// drawn: one undo step, a message per light. Not while playing.
void fixBias(EditorState& s);

// [SECTION] Layout (editor_layout.cpp)
void drawLayout(EditorState& s, int width, int height);

}  // namespace loom::editor
