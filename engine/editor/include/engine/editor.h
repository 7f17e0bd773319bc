#pragma once
// The editor: the engine running with an ImGui shell (docs/editor.md) — scene view (the real
// renderer, orbit camera, click to pick, selection outline), hierarchy, inspector, problems
// and a Play / Stop toolbar — and the plugin API through which the shader graph plugin (or
// any other) adds panels, inspector sections and asset importers. The engine never calls a
// plugin by name: plugins register a factory, the editor makes one of each at start-up.
//
//     struct Stats : loom::EditorPlugin {
//         const char* name() const override { return "Stats"; }
//         void drawPanel(loom::EditorContext& e) override { ImGui::Text("%zu nodes", ...); }
//     };
//     loom::registerEditorPlugin([] { return std::make_unique<Stats>(); });
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "engine/assets.h"
#include "engine/renderer.h"
#include "engine/scene.h"
#include "engine/truth_view.h"

namespace loom {

// The scene view's transform gizmo: W moves, E rotates, R scales (as in Unity and Godot).
enum class GizmoMode { Translate, Rotate, Scale };

// Where a transform gizmo draws its handles, in window pixels: its centre and, per axis (x, y,
// z), the end of the axis (move, scale) or the point of its ring halfway between the other
// two axes (rotate). Scripts drag them as a user would. Not visible when the node is behind the
// camera.
struct GizmoHandles {
    glm::vec2 center{0.0f};
    glm::vec2 axis[3] = {};
    bool visible = false;
};

// What plugins see of the running editor.
struct EditorContext {
    Scene& scene;
    AssetCache& assets;
    Renderer& renderer;
    NodeId selection = kNoNode;
    bool playing = false;
    std::vector<Diagnostic> log;  // problems and messages shown in the Problems panel
    void message(const std::string& text);
    // The scene view as last drawn: its camera, where it sits in the window (pixels from the
    // top left) and the image the renderer drew (for scripts that check what it shows).
    View view;
    glm::vec2 viewOrigin{0.0f}, viewSize{0.0f};
    RenderTarget* sceneView = nullptr;
    FrameStats sceneStats;  // of the scene view's last frame (pending: programs still building)
    // The transform gizmo: its mode, whether it follows the node's own axes (else the
    // world's), and where it drew the selection's handles this frame.
    GizmoMode gizmoMode = GizmoMode::Translate;
    bool gizmoLocal = false;
    GizmoHandles gizmo;
    // The truth view (docs/shadows.md; the toolbar's "Truth view"), and while it is on, what the
    // scene view shows of it as last computed (its lights' counts, its overlay).
    bool truthView = false;
    const TruthView* truth = nullptr;
    // The scene has changes that are not saved (the window's title shows a '*').
    bool sceneUnsaved = false;
    // Materials the scene view draws nodes with instead of their own, for as long as a plugin
    // keeps them here (the graph plugin's Preview on object): every primitive of the node
    // draws with it. The scene itself does not change: no undo step, nothing to save.
    std::map<NodeId, std::shared_ptr<Material>> drawnWith;
    // Where the editor's own buttons and menu items were last drawn (their centres, window
    // pixels), by label ("Play", "Create", "Spot Light", "Don't Save"; an asset browser item
    // by "asset:" and its path, a folder by "folder:" and its path): scripts click them as a
    // user would.
    std::map<std::string, glm::vec2> widgets;
    // The asset browser as last drawn (docs/editor.md).
    struct Browser {
        std::string folder;              // shown, relative to the project root ("": the root)
        std::vector<std::string> items;  // shown, relative to the root
        // Per item with a thumbnail: how many images it has had (0: still a placeholder).
        std::map<std::string, int> thumbnailRevision;
        std::map<std::string, unsigned> thumbnailTexture;  // GL texture, 0 while a placeholder
        int thumbnailsWanted = 0, thumbnailsShown = 0;     // of the items shown
        bool thumbnailsBusy = false;                       // the worker has work
        int drawnFromCache = 0, drawnAfresh = 0;           // by the worker since the start
        double panelMs = 0.0;                              // CPU time of the panel's last draw
    } browser;
};

// Scripted input through the editor's own input layer (tests, benchmarks): what the script
// sets is the mouse, buttons and keys the whole UI sees this frame, as if a user did it.
struct EditorInput {
    glm::vec2 mouse{-1.0e6f};  // window pixels
    bool buttons[3] = {};      // left, right, middle held down
    float wheel = 0.0f;        // this frame only
    bool ctrl = false, shift = false;
    std::vector<int> keys;  // GLFW key codes held down ('Z', GLFW_KEY_DELETE, ...)
    std::string text;       // typed this frame
};
// Called once per frame before the UI is built; returning false closes the editor.
using EditorScript = std::function<bool(EditorContext&, EditorInput&, int frame)>;

class EditorPlugin {
public:
    virtual ~EditorPlugin() = default;
    virtual const char* name() const = 0;
    // A panel of its own (an ImGui window body), drawn beside the scene view when wanted.
    virtual bool hasPanel() const { return false; }
    virtual void drawPanel(EditorContext&) {}
    // Extra inspector section for the selected node (after the engine's own sections).
    virtual void drawInspector(EditorContext&, NodeId) {}
    // Events.
    virtual void onSelect(EditorContext&, NodeId) {}
    virtual void onFrame(EditorContext&, float /*dt*/) {}
    // Every frame inside the UI, after the panels, whichever are shown: a plugin's keys that
    // act anywhere, and what it draws over the scene view (ImGui's foreground draw list).
    virtual void drawOverlay(EditorContext&) {}
    virtual void onPlay(EditorContext&, bool /*playing*/) {}
    // The asset browser: what the plugin makes with "Create" in a folder ("Graph Material"),
    // making one (returns its path, empty when it could not: the problems in the log), opening
    // a file on a double-click (true when the plugin did), and a file renamed or deleted
    // (`to` empty) by the browser.
    virtual std::vector<std::string> assetKinds() const { return {}; }
    virtual std::string createAsset(EditorContext&, const std::string& /*kind*/,
                                    const std::string& /*folder*/) {
        return {};
    }
    virtual bool openAsset(EditorContext&, const std::string& /*file*/) { return false; }
    virtual void onAssetMoved(EditorContext&, const std::string& /*from*/,
                              const std::string& /*to*/) {}
};

using EditorPluginFactory = std::function<std::unique_ptr<EditorPlugin>()>;
void registerEditorPlugin(EditorPluginFactory factory);

struct EditorOptions {
    std::string scene;
    int width = 1600, height = 900;
    bool fitScreen = true;   // shrink a window larger than the screen (GpuContext::createWindow)
    int frames = 0;          // stop after this many frames (0: until closed), for scripts
    std::string screenshot;  // write the last frame here
    bool startPlaying = false;
    bool truthView = false;  // start with the truth view on (the toolbar's "Truth view")
    std::string select;      // a node to select at start (its name), as a click would
    std::string browse;      // the asset browser's folder at start, relative to the project root
    std::string open;        // a file to open at start, as a double-click in the browser does
    EditorScript script;     // scripted input (no real input is read while it runs)
    // Open as fast as it can (`loom edit` does): the scene loads while the window opens, the
    // first frame draws at once with a placeholder for each material whose programs are still
    // being built on worker threads, and each object takes its own look as they arrive.
    bool startFast = false;
    // Write when the start-up's moments and parts came (JSON, for `loom bench open`) to this
    // file at the first frame in which every program is built, and close.
    std::string startupReport;
};

// Opens the editor window; returns the exit status (0, or 1 when the scene cannot load). A
// scene that loads with errors opens, its problems in the Problems panel.
int runEditor(const EditorOptions& options);

// The Euler angles (degrees) the inspector shows for a node's rotation. They are worked out
// from the quaternion again only when something else changed it (another node, Stop, an
// undo), so that dragging Y past 90° goes on to 100° instead of jumping to the equivalent
// (180, 80, 180), from which the drag cannot go on; Unity's inspector keeps its angles so.
class EulerAngles {
public:
    glm::vec3 degrees(NodeId node, const glm::quat& rotation);
    glm::quat set(glm::vec3 degrees);  // the rotation for the angles edited in the inspector

private:
    NodeId mNode = kNoNode;
    glm::quat mRotation{1.0f, 0.0f, 0.0f, 0.0f};
    glm::vec3 mDegrees{0.0f};
};

}  // namespace loom
