// Maximized nodes' previews (thesis §5.2, fig. 5.2): each node's subgraph drawn on a lit
// sphere into a 128 x 128 image the graph editor shows in the node. Takes the session's
// document each frame; gives GraphView::previews.
//
// Off the frame thread (std::async, one run at a time): the preview graphs compiled
// (sg::compileGraph with CompilerOptions::preview), their text parsed and every variant
// validated with glslang, on one thread so the graph build the scene waits for keeps the
// other cores. The preview scene is plain data made once, with the plugin.
// On the frame thread, because they touch GL or the frame thread's asset cache:
//   - AssetCache::generatedEffect: the cache is the frame thread's and not locked; it parses
//     the text once more and adopts the worker's stages (no glslang run here);
//   - applyTextures: texture files are loaded and uploaded to GL by the asset cache;
//   - the RenderTarget (a GL framebuffer and textures) and the Renderer: drawing the sphere
//     links the GL programs, uploads the sphere's mesh and draws into the target.
#include <engine/scene_edit.h>
#include <shadergraph/compile_graph.h>

#include "graph_plugin_internal.h"

namespace loom::plugin {
namespace fs = std::filesystem;

namespace {

constexpr int kPreviewPixels = 128;

// What a worker run is given: copies, so the session may change meanwhile.
struct PreviewJob {
    std::uint64_t epoch = 0, revision = 0;
    sg::Graph graph;
    const sg::NodeLibrary* library = nullptr;  // cached for the program's life (libraryFor)
    std::string materialFile;
    std::vector<sg::NodeId> nodes;
};

// The asset cache's key of a node's preview effect.
std::string previewKey(const std::string& materialFile, sg::NodeId node) {
    return materialFile + "#preview" + std::to_string(node);
}

// On the worker.
PreviewBatch buildPreviews(const PreviewJob& job) {
    PreviewBatch batch;
    batch.epoch = job.epoch;
    batch.revision = job.revision;
    for (sg::NodeId node : job.nodes) {
        PreviewBuild built;
        built.node = node;
        sg::CompilerOptions options;
        options.name = "preview";
        options.preview = node;
        built.effect = sg::compileGraph(job.graph, *job.library, options);
        if (built.effect.ok())
            built.validated = validateEffect(built.effect, previewKey(job.materialFile, node), 1);
        batch.previews.push_back(std::move(built));
    }
    return batch;
}

std::set<sg::NodeId> maximizedNodes(const sg::Document& doc) {
    std::set<sg::NodeId> maximized;
    for (const auto& [id, layout] : doc.layout.nodes) {
        if (layout.mode == sg::WindowMode::Maximized) maximized.insert(id);
    }
    return maximized;
}

}  // namespace

GraphPreviews::GraphPreviews() {
    PreviewScene preview = makePreviewScene();
    mScene = std::move(preview.scene);
    mBall = preview.ball;
    mCamera = preview.camera;
}

// A run still going is waited for (std::future's destructor): it holds only copies.
GraphPreviews::~GraphPreviews() = default;

void GraphPreviews::clear() {
    mPreviews.clear();
    ++mEpoch;
}

void GraphPreviews::update(EditorContext& e, const GraphSession& session, GraphView& view) {
    std::set<sg::NodeId> maximized = maximizedNodes(session.document());
    for (auto it = mPreviews.begin(); it != mPreviews.end();) {
        it = maximized.count(it->first) ? std::next(it) : mPreviews.erase(it);
    }
    if (maximized.empty()) return;
    for (sg::NodeId id : maximized) mPreviews[id];
    drawBuilt(e, session);
    startBuild(session);
    showImages(view);
}

void GraphPreviews::startBuild(const GraphSession& session) {
    if (mBuilding.valid()) return;  // one run at a time: the newest revision goes next
    PreviewJob job;
    for (const auto& [id, preview] : mPreviews) {
        if (preview.revision != session.revision()) job.nodes.push_back(id);
    }
    if (job.nodes.empty()) return;
    job.epoch = mEpoch;
    job.revision = session.revision();
    job.graph = session.document().graph;
    job.library = &session.library();
    job.materialFile = session.file().string();
    mBuilding =
        std::async(std::launch::async, [job = std::move(job)] { return buildPreviews(job); });
}

void GraphPreviews::drawBuilt(EditorContext& e, const GraphSession& session) {
    if (!mBuilding.valid() ||
        mBuilding.wait_for(std::chrono::seconds(0)) != std::future_status::ready)
        return;
    PreviewBatch batch = mBuilding.get();
    if (batch.epoch != mEpoch) return;  // of a graph opened before this one
    for (const PreviewBuild& built : batch.previews) {
        auto it = mPreviews.find(built.node);
        if (it == mPreviews.end()) continue;  // no longer maximized
        it->second.revision = batch.revision;
        draw(e, session.file(), it->second, built);
    }
}

void GraphPreviews::draw(EditorContext& e, const fs::path& materialFile, Preview& preview,
                         const PreviewBuild& built) {
    preview.valid = built.effect.ok();
    if (!preview.valid) return;  // the last good image stays, dimmed
    if (!preview.target)
        preview.target = std::make_unique<RenderTarget>(kPreviewPixels, kPreviewPixels);
    if (!preview.material) preview.material = std::make_shared<Material>();
    preview.material->effect =
        e.assets.generatedEffect(previewKey(materialFile.string(), built.node), built.effect.text,
                                 {}, built.validated.compiled, built.validated.parsed);
    applyTextures(e, *preview.material, built.effect, materialFile);
    if (!mRenderer) mRenderer = std::make_unique<Renderer>(e.assets);
    mScene.node(mBall).renderers[0].material = preview.material;
    mRenderer->render(mScene, sceneCameraView(mScene, mCamera, 1.0f), *preview.target);
    preview.valid = mRenderer->problems().empty();
}

void GraphPreviews::showImages(GraphView& view) const {
    view.previews.clear();
    for (const auto& [id, preview] : mPreviews) {
        if (!preview.target) continue;
        NodePreview image;
        image.texture = reinterpret_cast<ImTextureID>(uintptr_t(preview.target->displayTexture()));
        image.valid = preview.valid;
        view.previews[id] = image;
    }
}

}  // namespace loom::plugin
