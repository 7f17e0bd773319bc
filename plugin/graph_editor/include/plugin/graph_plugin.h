#pragma once
// The shader graph plugin in the editor (docs/architecture.md, docs/graph-editor.md):
// selecting an object opens its graph material in the graph editor panel; every edit is
// saved at once (atomically) and compiled off the render thread, and the scene draws the new
// shader on that object as soon as it is ready. Published values change the material's
// uniforms without a recompile. A broken edit shows its problems on the nodes and the last
// good shader keeps drawing.
//
//     loom::plugin::registerGraphEditor();   // before loom::runEditor()
//
// The pipeline, per edit: the graph -> effect text (sg::compileGraph, on a worker) -> every
// variant validated with glslang and counted (worker) -> handed to the asset cache on the
// main thread (AssetCache::generatedEffect); the renderer builds the GL programs when it
// next draws with them.
//
// The host needs only registerGraphEditor(); the rest is what tests and `loom bench edit`
// watch in the running editor. The plugin's state (the worker thread, the panel's ImGui
// widget, previews) lives behind mState, in plugin/graph_editor/src.
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>

#include <engine/editor.h>

namespace loom::plugin {

class GraphEditor;        // plugin/graph_editor.h
class GraphSession;       // plugin/graph_session.h
struct GraphPluginState;  // src/graph_plugin_internal.h

// Registers the graph editor panel with the editor (and the "graph" importer). Idempotent.
void registerGraphEditor();

// The panel, the inspector section and the events the editor sends it.
class GraphEditorPlugin : public EditorPlugin {
public:
    GraphEditorPlugin();
    ~GraphEditorPlugin() override;
    GraphEditorPlugin(const GraphEditorPlugin&) = delete;
    GraphEditorPlugin& operator=(const GraphEditorPlugin&) = delete;

    const char* name() const override { return "Shader Graph"; }
    bool hasPanel() const override { return true; }
    void drawPanel(EditorContext& e) override;
    void drawInspector(EditorContext& e, NodeId node) override;
    void onSelect(EditorContext& e, NodeId node) override;
    void onFrame(EditorContext& e, float dt) override;
    // Escape, and P away from the graph panel, end Preview on object; the scene view says
    // what it shows.
    void drawOverlay(EditorContext& e) override;
    // The asset browser: "New Graph Material" in a folder; a double-click on a graph material
    // opens its graph; the open one renamed or deleted is saved first and let go.
    std::vector<std::string> assetKinds() const override { return {"Graph Material"}; }
    std::string createAsset(EditorContext& e, const std::string& kind,
                            const std::string& folder) override;
    bool openAsset(EditorContext& e, const std::string& file) override;
    void onAssetMoved(EditorContext& e, const std::string& from, const std::string& to) override;

    static GraphEditorPlugin* instance();  // the one the editor made, if any

    // [SECTION] What tests and `loom bench edit` watch
    GraphSession* session();  // the open graph; none when no graph material is open
    GraphEditor& editor();
    // A graph material file that does not load without errors is not opened for editing (an
    // edit would save a partial graph over it): the panel shows its problems and opens it as
    // soon as the file, fixed, loads. This is that file, empty when there is none.
    std::filesystem::path unopenedFile() const;
    // The revision of the graph the scene draws with (its effect handed to the assets).
    std::uint64_t drawnRevision() const;
    // The scene draws what the session holds: nothing is compiling or waiting to be drawn.
    bool upToDate() const;
    // When the newest good build was handed to the asset cache.
    std::chrono::steady_clock::time_point drawnSince() const;
    // The glslang part of the last build's compile (0 before the first).
    double lastGlslangMs() const;
    // Every maximized node's preview and the Preview on object show the graph as it is now.
    bool previewsUpToDate() const;
    // A maximized node's preview as drawn (rows top to bottom); none before it is drawn.
    std::optional<Image> previewPixels(int node) const;  // an sg::NodeId
    // The graph node (sg::NodeId; sg::kNoNode, -1: none) the selected object draws instead of
    // its material (Preview on object), and that object (kNoNode: none).
    int previewedOnObject() const;
    NodeId previewObject() const;

private:
    std::unique_ptr<GraphPluginState> mState;
};

}  // namespace loom::plugin
