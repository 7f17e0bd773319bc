#pragma once
// The graph plugin's private parts, shared by its source files:
//   graph_plugin.cpp            registration; opening a graph material; each frame: edits to
//                               the worker, builds and counts to the scene, published values
//   graph_compiler.cpp          the build worker (graph_compiler.h)
//   graph_plugin_save.cpp       saving the open graph material (atomic, throttled), noticing
//                               another writer, and a new graph material from the template
//   graph_plugin_previews.cpp   maximized nodes' previews, compiled off the frame thread
//   graph_plugin_onobject.cpp   Preview on object: a node's output on the selected object
//   graph_plugin_panel.cpp      the panel (an ImGui window body)
//   graph_plugin_inspector.cpp  the inspector section: the published values
// The state lives in one GraphPluginState behind GraphEditorPlugin (plugin/graph_plugin.h),
// so the public header carries no ImGui, no thread and none of this.
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <future>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <engine/editor.h>

#include "graph_compiler.h"
#include "plugin/graph_editor.h"
#include "plugin/graph_plugin.h"
#include "plugin/graph_preview.h"
#include "plugin/graph_session.h"

namespace loom::plugin {

// [SECTION] Shared by the parts (graph_plugin.cpp)
// A property value's numbers: one for a number, all of a vector's, none for a texture path.
std::vector<double> numbersOf(const sg::Value& value);
// The textures a compiled effect names, set on `material` as the asset cache reads a `.mat`
// file's "properties" (paths relative to `materialFile`); problems go to the log.
void applyTextures(EditorContext& e, Material& material, const sg::CompiledEffect& effect,
                   const std::filesystem::path& materialFile);

// [SECTION] Saving (graph_plugin_save.cpp)
// The open graph material's file as the panel last read or wrote it: another stamp on disk
// means someone else wrote it (a text editor, `git checkout`), and the file is read again.
class MaterialFile {
public:
    void opened(std::filesystem::file_time_type stamp) { mStamp = stamp; }
    std::filesystem::file_time_type stamp() const { return mStamp; }
    // Writes the session's asset now (atomically: sg::saveMaterialFile); problems go to the
    // log. The asset cache is told, so it does not reload our own write.
    void save(EditorContext& e, GraphSession& session);
    // Every change is saved at once; while a value is dragged, at most every 100 ms: save()
    // when the last save is that old.
    void saveIfDue(EditorContext& e, GraphSession& session);
    // `path` carries another stamp than the one we read or wrote; looked at, at most, at the
    // asset cache's polling interval (250 ms): false in between.
    bool changedOnDisk(const std::filesystem::path& path);

private:
    std::filesystem::file_time_type mStamp{};
    std::chrono::steady_clock::time_point mLastSave{}, mLastCheck{};
};

// A new graph material file for scene node `node`, from the template (a published color
// into Blinn-Phong into the Output), in the project's materials folder beside the scene's
// (or the scene's own folder), named after the node. Empty when it could not be written:
// the problems are in the log.
std::filesystem::path writeTemplateMaterial(EditorContext& e, NodeId node);
// The same in `folder`, named "new-graph-material.mat" (then "-2", ...).
std::filesystem::path writeTemplateMaterialIn(EditorContext& e,
                                              const std::filesystem::path& folder);

// [SECTION] Previews (graph_plugin_previews.cpp)
// The previews one worker run built, all of the same graph.
struct PreviewBatch {
    std::uint64_t epoch = 0, serial = 0;  // GraphPreviews::mEpoch, mSerial of the graph built
    std::vector<PreviewBuild> previews;
};

// What the previews are drawn on and which outputs they show: the graph editor's choices
// (GraphEditor::previewMesh, previewOutput) and the selected object's mesh.
struct PreviewChoices {
    PreviewMesh mesh = PreviewMesh::Sphere;
    std::shared_ptr<Mesh> objectMesh;           // for PreviewMesh::Object: the selected object's
    std::map<sg::NodeId, std::string> outputs;  // by node; "" (or none): its first
};

// Maximized nodes' previews (thesis §5.2, fig. 5.2; plugin/graph_preview.h): each node's
// subgraph on the graph's preview mesh, framed on what the graph's vertex stage makes of it.
// Its graph is compiled, parsed and validated off the frame thread; the frame thread hands
// the result to the asset cache and draws the node's image.
class GraphPreviews {
public:
    GraphPreviews();
    ~GraphPreviews();
    GraphPreviews(const GraphPreviews&) = delete;
    GraphPreviews& operator=(const GraphPreviews&) = delete;

    // Draws the previews built since the last call, starts building those the maximized
    // nodes of `session` lack (one build at a time; the newest graph goes next; an edit of
    // the layout alone builds nothing), draws them all again on another mesh, and puts every
    // image into `view.previews`.
    void update(EditorContext& e, const GraphSession& session, const PreviewChoices& choices,
                GraphView& view);
    // Another graph: forgets every preview; a build under way is dropped when it ends.
    void clear();
    // Every maximized node's preview shows the session's graph as it is now.
    bool upToDate(const GraphSession& session) const;
    // A preview's pixels as drawn (rows top to bottom), for tests; none before it is drawn.
    std::optional<Image> pixels(sg::NodeId node) const;

private:
    struct Preview {
        std::unique_ptr<RenderTarget> target;
        std::shared_ptr<Material> material;
        PreviewRequest wanted, built;              // what it should show, and what it was built for
        std::uint64_t serial = ~std::uint64_t(0);  // of the graph it shows (mSerial)
        bool valid = false;
        std::string message;  // why there is no image (or the image is stale)
    };
    void drawBuilt(EditorContext& e, const GraphSession& session);
    void drawAgain(EditorContext& e);
    void draw(Preview& preview, const View& view);
    void startBuild(const GraphSession& session);
    void showImages(GraphView& view) const;

    std::map<sg::NodeId, Preview> mPreviews;
    std::future<PreviewBatch> mBuilding;          // the worker's run, while one goes on
    std::uint64_t mEpoch = 0;                     // grows with clear(): older batches are dropped
    std::uint64_t mRevision = ~std::uint64_t(0);  // the session's, when mGraph was looked at
    sg::Graph mGraph;           // the graph the previews show (or are being built for)
    std::uint64_t mSerial = 0;  // grows when mGraph changes
    // GL: the frame thread's. Made with the first preview drawn.
    std::unique_ptr<Renderer> mRenderer;
    PreviewStage mStage;                      // the mesh and the light, plain data
    PreviewMesh mMesh = PreviewMesh::Sphere;  // as chosen
    std::shared_ptr<Mesh> mObjectMesh;
    View mView;  // the framing, of the mesh as the newest batch's vertex stage moves it
};

// [SECTION] Preview on object (graph_plugin_onobject.cpp)
// A node's output drawn on the selected object in the scene view, instead of its material
// (EditorContext::drawnWith), lit by the scene's lights and shadows or unlit, until stopped:
// the scene is not changed and nothing is saved. It follows every edit of the graph: its
// effect is compiled and validated off the frame thread, and the object goes on drawing the
// last good one meanwhile (its own material until the first arrives).
class ObjectPreview {
public:
    ObjectPreview() = default;
    ~ObjectPreview();
    ObjectPreview(const ObjectPreview&) = delete;
    ObjectPreview& operator=(const ObjectPreview&) = delete;

    // Starts drawing `request.node`'s output on scene node `object`, with the published
    // values of `graphMaterial` (or of the object's own instance of it).
    void start(EditorContext& e, NodeId object, const OnObjectRequest& request,
               const std::shared_ptr<Material>& graphMaterial);
    void stop(EditorContext& e);  // the object draws its own material from the next frame
    // Each frame: the newest graph built (one build at a time), showing the node's `output`
    // ("": its first), a build that arrived handed to the scene view, the published values
    // followed.
    void update(EditorContext& e, const GraphSession& session, const std::string& output);
    bool active() const { return mObject != kNoNode; }
    NodeId object() const { return mObject; }
    OnObjectRequest request() const { return {mWanted.node, mWanted.lit}; }
    const std::string& problem() const { return mProblem; }  // of the last build, if it failed
    bool upToDate(const GraphSession& session) const;

private:
    void take(EditorContext& e, const GraphSession& session, PreviewBuild built);

    NodeId mObject = kNoNode;
    PreviewRequest mWanted, mBuilt;       // what it should show, and what the drawn build shows
    std::shared_ptr<Material> mSource;    // whose published values it draws with
    std::shared_ptr<Material> mMaterial;  // what the object draws meanwhile
    std::vector<std::string> mPublished;  // the drawn effect's material properties
    std::future<PreviewBuild> mBuilding;
    std::uint64_t mEpoch = 0;  // grows with start and stop: older builds are dropped
    std::uint64_t mRevision = ~std::uint64_t(0);  // the session's, when mGraph was looked at
    sg::Graph mGraph;
    std::uint64_t mSerial = 0;                        // grows when mGraph changes
    std::uint64_t mBuildEpoch = 0, mBuildSerial = 0;  // of the build under way
    std::uint64_t mBuiltSerial = ~std::uint64_t(0);   // of the drawn build
    std::string mProblem;
};

// [SECTION] The plugin's state (graph_plugin.cpp; the panel and the inspector read it)
struct GraphPluginState {
    std::unique_ptr<GraphSession> session;
    // The session's material; without a session, a graph material whose file did not load.
    std::shared_ptr<Material> material;
    std::vector<std::string> unopenedProblems;  // why, then
    MaterialFile materialFile;
    GraphEditor editor;
    GraphCompiler compiler;
    GraphView view;
    std::optional<GraphBuild> lastBuild;
    std::uint64_t seenRevision = 0, requestedRevision = 0, drawnRevision = 0;
    std::uint64_t generation = 0;  // grows with every graph opened: older builds are dropped
    std::chrono::steady_clock::time_point drawnSince{};
    GraphPreviews previews;
    ObjectPreview onObject;
    // The mesh each graph's previews draw on, by file, as long as the editor runs.
    std::map<std::string, PreviewMesh> previewMeshes;
    bool panelHasKeys = false;  // this frame, the graph panel takes the keys (P is its own)
    // The selected object's mesh as PreviewMesh::Object draws it, made again when the
    // selection, its meshes or its transform change.
    struct ObjectMesh {
        NodeId node = kNoNode;
        glm::mat4 world{0.0f};
        std::vector<const Mesh*> meshes;
        std::shared_ptr<Mesh> mesh;
    } objectMesh;
    int inspectorPresses = 0;  // one undo step per drag in the inspector
    std::string reopen;        // the open material's file was renamed to this: opened next frame

    // Opens `graphMaterial`'s graph (a graph material loaded by the asset cache); false if
    // it is none. A file that does not load without errors is not opened for editing: its
    // problems are kept for the panel, and it opens as soon as the file, fixed, loads.
    bool open(EditorContext& e, const std::shared_ptr<Material>& graphMaterial);
    // A new graph material for the selected object, from the template, assigned to it.
    bool createFor(EditorContext& e, NodeId node);
    // Someone else wrote the file (or fixed the one that did not load): read it again.
    void reloadIfChanged(EditorContext& e);
    bool checkEdits(EditorContext& e);  // afterEdit() once per new revision
    void afterEdit(EditorContext& e);
    void applyBuild(EditorContext& e, GraphBuild build);
    void applyCounts(const GraphCounts& counts);
    void applyPublishedValues();
    // Another graph (or none: the open file was renamed or deleted): what was shown of the
    // last one goes.
    void startOver(EditorContext& e);
    // What the previews draw on this frame (graph_plugin_panel.cpp).
    PreviewChoices previewChoices(const EditorContext& e);
    // A Preview on object the editor asked for, started or stopped (graph_plugin_panel.cpp).
    void onObjectRequest(EditorContext& e, const OnObjectRequest& request);
};

}  // namespace loom::plugin
