#pragma once
// The shader graph plugin in the editor (DESIGN.md §7): selecting an object opens its graph
// material in the graph editor panel; every edit is saved at once (atomically) and compiled
// off the render thread, and the scene draws the new shader on that object as soon as it is
// ready. Published values change the material's uniforms without a recompile. A broken edit
// shows its problems on the nodes and the last good shader keeps drawing.
//
//     loom::plugin::registerGraphEditor();   // before loom::runEditor()
//
// The pipeline, per edit (GraphCompiler): the graph -> effect text (sg::compileGraph, on a
// worker) -> every variant validated with glslang and counted (worker) -> handed to the asset
// cache on the main thread (AssetCache::generatedEffect); the renderer builds the GL programs
// when it next draws with them.
#include <chrono>
#include <functional>
#include <map>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include <engine/editor.h>
#include <shadergraph/compiler.h>

#include "plugin/graph_editor.h"
#include "plugin/graph_session.h"

namespace loom::plugin {

// Registers the graph editor panel with the editor (and the "graph" importer). Idempotent.
void registerGraphEditor();

// What one compile of a graph gave.
struct GraphBuild {
    std::uint64_t generation = 0;  // which opened graph it is of (GraphEditorPlugin::open)
    std::uint64_t revision = 0;
    sg::Graph graph;             // what was compiled (node titles for its diagnostics)
    sg::CompiledEffect effect;   // the text and the source map
    sg::Diagnostics problems;    // graph problems and glslang's, on their nodes
    GraphView::Cost cost = GraphView::Cost::Unknown;
    std::string variants;        // "pass keywords: vertex / fragment instructions, slots" lines
    int maxFragmentInstructions = 0, maxInterpolatorSlots = 0;
    double compileMs = 0.0, glslangMs = 0.0;  // until validated; its glslang part
    bool counted = false;        // cost, variants and the counts are filled in
    // The validated stages and the parse they were compiled for, handed to the renderer.
    std::shared_ptr<VariantCompiler> compiled;
    std::shared_ptr<const Effect> parsed;
    bool ok() const { return !sg::hasErrors(problems); }
};

// The instruction counts of a validated build, which come after it (spirv-opt -O of every
// variant takes longer than validating them, and the scene need not wait for it).
struct GraphCounts {
    std::uint64_t generation = 0, revision = 0;
    GraphView::Cost cost = GraphView::Cost::Unknown;
    std::string variants;
    int maxFragmentInstructions = 0, maxInterpolatorSlots = 0;
};

// Compiles graphs on a worker thread; the newest request wins (older ones not yet started
// are dropped).
class GraphCompiler {
public:
    GraphCompiler();
    ~GraphCompiler();
    void request(std::uint64_t generation, std::uint64_t revision, const sg::Graph& graph,
                 const sg::NodeLibrary& library, std::string name);
    // The newest validated build not taken yet, and then its counts.
    std::optional<GraphBuild> take();
    std::optional<GraphCounts> takeCounts();
    bool busy() const;

    // The same work on the calling thread (tests, `loom compile`-like tools): validated and
    // counted.
    static GraphBuild build(std::uint64_t revision, const sg::Graph& graph,
                            const sg::NodeLibrary& library, const std::string& name);
    // The two halves: the graph compiled and every variant validated with glslang; then
    // every variant optimized and counted (nothing for a build with errors).
    static GraphBuild validate(std::uint64_t revision, const sg::Graph& graph,
                               const sg::NodeLibrary& library, const std::string& name);
    // `stop`, asked between variants, gives up (nullopt) when it says so.
    static std::optional<GraphCounts> count(const GraphBuild& build,
                                            const std::function<bool()>& stop = {});
    static void apply(GraphBuild& build, const GraphCounts& counts);

private:
    struct Job {
        std::uint64_t generation;
        std::uint64_t revision;
        sg::Graph graph;
        const sg::NodeLibrary* library;
        std::string name;
    };
    void run();
    mutable std::mutex mMutex;
    std::condition_variable mWake;
    std::optional<Job> mJob;
    std::optional<GraphBuild> mDone;
    std::optional<GraphCounts> mCounted;
    bool mWorking = false, mStop = false;
    std::thread mThread;
};

// The panel. Public so tests and `loom bench edit` can drive it.
class GraphEditorPlugin : public EditorPlugin {
public:
    ~GraphEditorPlugin() override;
    const char* name() const override { return "Shader Graph"; }
    bool hasPanel() const override { return true; }
    void drawPanel(EditorContext& e) override;
    void drawInspector(EditorContext& e, NodeId node) override;
    void onSelect(EditorContext& e, NodeId node) override;
    void onFrame(EditorContext& e, float dt) override;

    // Opens `material`'s graph (a graph material loaded by the asset cache); false if it is
    // none. A file that does not load without errors is not opened for editing (an edit would
    // save a partial graph over it): the panel shows its problems and opens it as soon as the
    // file, fixed, loads.
    bool open(EditorContext& e, const std::shared_ptr<Material>& material);
    // The graph material file that could not be opened, empty when there is none.
    std::filesystem::path unopenedFile() const {
        return mMaterial && !mSession ? std::filesystem::path(mMaterial->path) : std::filesystem::path();
    }
    // A new graph material for the selected object, from the template, assigned to it.
    bool createFor(EditorContext& e, NodeId node);

    GraphSession* session() { return mSession.get(); }
    GraphEditor& editor() { return mEditor; }
    // The revision of the graph the scene draws with (its effect handed to the assets).
    std::uint64_t drawnRevision() const { return mDrawnRevision; }
    const std::optional<GraphBuild>& lastBuild() const { return mLastBuild; }
    // The scene draws what the session holds: nothing is compiling or waiting to be drawn.
    bool upToDate() const;
    // When the newest good build was handed to the asset cache (for `loom bench edit`).
    std::chrono::steady_clock::time_point drawnSince() const { return mDrawnSince; }
    static GraphEditorPlugin* instance();  // the one the editor made, if any

private:
    // A maximized node's preview (thesis §5.2, fig. 5.2): its subgraph on a lit sphere.
    struct Preview {
        std::unique_ptr<RenderTarget> target;
        std::shared_ptr<Material> material;
        std::uint64_t revision = ~std::uint64_t(0);
        bool valid = false;
    };
    void updatePreviews(EditorContext& e);
    void afterEdit(EditorContext& e);
    void applyBuild(EditorContext& e, GraphBuild build);
    void applyCounts(const GraphCounts& counts);
    bool checkEdits(EditorContext& e);  // afterEdit() once per new revision
    void applyTextures(EditorContext& e, Material& material, const sg::CompiledEffect& effect);
    void applyPublishedValues(EditorContext& e);
    void save(EditorContext& e);

    std::unique_ptr<GraphSession> mSession;
    // The session's material; without a session, a graph material whose file did not load.
    std::shared_ptr<Material> mMaterial;
    std::vector<std::string> mUnopenedProblems;  // why, then
    // The material's file as the panel last read or wrote it: another stamp means someone
    // else wrote it (a text editor, `git checkout`), and the file is read again.
    std::filesystem::file_time_type mFileStamp{};
    std::chrono::steady_clock::time_point mLastFileCheck{};
    GraphEditor mEditor;
    GraphCompiler mCompiler;
    GraphView mView;
    std::optional<GraphBuild> mLastBuild;
    std::uint64_t mSeenRevision = 0, mRequestedRevision = 0, mDrawnRevision = 0;
    std::uint64_t mGeneration = 0;  // grows with every graph opened: older builds are dropped
    std::chrono::steady_clock::time_point mLastSave{}, mDrawnSince{};
    std::map<sg::NodeId, Preview> mPreviews;
    std::unique_ptr<Renderer> mPreviewRenderer;
    Scene mPreviewScene;
    NodeId mPreviewCamera = kNoNode, mPreviewBall = kNoNode;
    int mInspectorPresses = 0;
};

}  // namespace loom::plugin
