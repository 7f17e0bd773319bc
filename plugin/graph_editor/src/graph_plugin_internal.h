#pragma once
// The graph plugin's private parts, shared by its source files:
//   graph_plugin.cpp            registration; opening a graph material; each frame: edits to
//                               the worker, builds and counts to the scene, published values
//   graph_compiler.cpp          the build worker (graph_compiler.h)
//   graph_plugin_save.cpp       saving the open graph material (atomic, throttled), noticing
//                               another writer, and a new graph material from the template
//   graph_plugin_previews.cpp   maximized nodes' previews, compiled off the frame thread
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
// One maximized node's preview, compiled and validated with glslang on a worker.
struct PreviewBuild {
    sg::NodeId node = sg::kNoNode;
    sg::CompiledEffect effect;  // of the node's subgraph (CompilerOptions::preview)
    ValidatedEffect validated;  // its stages, when it compiled
};
// The previews one worker run built, all of the same revision of the graph.
struct PreviewBatch {
    std::uint64_t epoch = 0, revision = 0;
    std::vector<PreviewBuild> previews;
};

// A maximized node's preview (thesis §5.2, fig. 5.2): its subgraph on a lit sphere. Its
// graph is compiled, parsed and validated off the frame thread; the frame thread hands the
// result to the asset cache and draws the sphere into the node's image.
class GraphPreviews {
public:
    GraphPreviews();
    ~GraphPreviews();
    GraphPreviews(const GraphPreviews&) = delete;
    GraphPreviews& operator=(const GraphPreviews&) = delete;

    // Draws the previews built since the last call, starts building those the maximized
    // nodes of `session` lack (one build at a time; the newest revision goes next), and puts
    // every image into `view.previews`.
    void update(EditorContext& e, const GraphSession& session, GraphView& view);
    // Another graph: forgets every preview; a build under way is dropped when it ends.
    void clear();

private:
    struct Preview {
        std::unique_ptr<RenderTarget> target;
        std::shared_ptr<Material> material;
        std::uint64_t revision = ~std::uint64_t(0);
        bool valid = false;
    };
    void drawBuilt(EditorContext& e, const GraphSession& session);
    void draw(EditorContext& e, const std::filesystem::path& materialFile, Preview& preview,
              const PreviewBuild& built);
    void startBuild(const GraphSession& session);
    void showImages(GraphView& view) const;

    std::map<sg::NodeId, Preview> mPreviews;
    std::future<PreviewBatch> mBuilding;  // the worker's run, while one goes on
    std::uint64_t mEpoch = 0;             // grows with clear(): older batches are dropped
    // GL: the frame thread's. Made with the first preview drawn.
    std::unique_ptr<Renderer> mRenderer;
    Scene mScene;  // plain data (the sphere's vertices, a light, a camera): made once
    NodeId mCamera = kNoNode, mBall = kNoNode;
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
    void startOver();
};

}  // namespace loom::plugin
