// Maximized nodes' previews (thesis §5.2, fig. 5.2): each node's subgraph — a group's, what
// feeds the output it shows — drawn on the graph's preview mesh into a 128 x 128 image the
// graph editor shows in the node, framed on where the graph's vertex stage puts the mesh
// (plugin/graph_preview.h). Takes the session's document and the editor's choices each frame;
// gives GraphView::previews.
//
// Off the frame thread (std::async, one run at a time): the preview graphs compiled
// (sg::compileGraph with CompilerOptions::preview), their text parsed and every variant
// validated with glslang, on one thread so the graph build the scene waits for keeps the
// other cores. Only an edit of the graph starts one: moving a node or changing a window mode
// does not. On the frame thread, because they touch GL or the frame thread's asset cache:
//   - AssetCache::generatedEffect: the cache is the frame thread's and not locked; it parses
//     the text once more and adopts the worker's stages (no glslang run here);
//   - the textures: loaded and uploaded to GL by the asset cache;
//   - the framing (Renderer::drawnVertices runs the vertex stage on the GPU, once per batch:
//     every preview of a graph has the same vertex stage), the RenderTarget and the Renderer.
#include <engine/scene_edit.h>

#include "graph_plugin_internal.h"

namespace loom::plugin {
namespace fs = std::filesystem;

namespace {

constexpr int kPreviewPixels = 128;

// What a worker run is given: copies, so the session may change meanwhile.
struct PreviewJob {
    std::uint64_t epoch = 0, serial = 0;
    sg::Graph graph;
    const sg::NodeLibrary* library = nullptr;  // cached for the program's life (libraryFor)
    std::string materialFile;
    std::vector<PreviewRequest> requests;
};

// The asset cache's key of a node's preview effect.
std::string previewKey(const std::string& materialFile, sg::NodeId node) {
    return materialFile + "#preview" + std::to_string(node);
}

// On the worker.
PreviewBatch buildPreviews(const PreviewJob& job) {
    PreviewBatch batch;
    batch.epoch = job.epoch;
    batch.serial = job.serial;
    for (const PreviewRequest& request : job.requests) {
        batch.previews.push_back(buildPreview(job.graph, *job.library, request,
                                              previewKey(job.materialFile, request.node), 1));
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

std::string firstError(const PreviewBuild& built) {
    for (const sg::Diagnostic& d : built.effect.diagnostics)
        if (d.severity == sg::Severity::Error) return d.message;
    for (const Diagnostic& d : built.problems)
        if (d.severity == Severity::Error) return d.message;
    return "it does not compile";
}

GraphPreviews::GraphPreviews() = default;

// A run still going is waited for (std::future's destructor): it holds only copies.
GraphPreviews::~GraphPreviews() = default;

void GraphPreviews::clear() {
    mPreviews.clear();
    mRevision = ~std::uint64_t(0);
    mGraph = {};
    ++mEpoch;
}

bool GraphPreviews::upToDate(const GraphSession& session) const {
    if (mBuilding.valid() || session.revision() != mRevision) return false;
    for (const auto& [id, preview] : mPreviews)
        if (preview.serial != mSerial || !(preview.built == preview.wanted)) return false;
    return true;
}

std::optional<Image> GraphPreviews::pixels(sg::NodeId node) const {
    auto it = mPreviews.find(node);
    if (it == mPreviews.end() || !it->second.target) return std::nullopt;
    return it->second.target->readPixels();
}

void GraphPreviews::update(EditorContext& e, const GraphSession& session,
                           const PreviewChoices& choices, GraphView& view) {
    std::set<sg::NodeId> maximized = maximizedNodes(session.document());
    for (auto it = mPreviews.begin(); it != mPreviews.end();)
        it = maximized.count(it->first) ? std::next(it) : mPreviews.erase(it);
    for (sg::NodeId id : maximized) {
        auto output = choices.outputs.find(id);
        mPreviews[id].wanted = {id, output == choices.outputs.end() ? "" : output->second};
    }
    // Every preview shows the graph (not its layout): an edit of it makes them all stale.
    if (session.revision() != mRevision) {
        mRevision = session.revision();
        if (!(session.document().graph == mGraph)) {
            mGraph = session.document().graph;
            ++mSerial;
        }
    }
    // (The stage draws a sphere for the selected object's mesh while nothing is selected.)
    bool objectChanged = choices.mesh == PreviewMesh::Object && choices.objectMesh != mObjectMesh;
    if (choices.mesh != mMesh || objectChanged) {
        mMesh = choices.mesh;
        mObjectMesh = choices.objectMesh;
        mStage.setMesh(mMesh, mObjectMesh);
        drawAgain(e);
    }
    drawBuilt(e, session);
    startBuild(session);
    showImages(view);
}

void GraphPreviews::startBuild(const GraphSession& session) {
    if (mBuilding.valid()) return;  // one run at a time: the newest graph goes next
    PreviewJob job;
    for (const auto& [id, preview] : mPreviews) {
        if (preview.serial != mSerial || !(preview.built == preview.wanted))
            job.requests.push_back(preview.wanted);
    }
    if (job.requests.empty()) return;
    job.epoch = mEpoch;
    job.serial = mSerial;
    job.graph = mGraph;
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
    // Of a graph closed since: dropped. Of an older edit of this one: drawn (it is newer than
    // what shows), and built again next.
    if (batch.epoch != mEpoch) return;
    if (!mRenderer) mRenderer = std::make_unique<Renderer>(e.assets);
    bool framed = false;
    for (const PreviewBuild& built : batch.previews) {
        auto it = mPreviews.find(built.request.node);
        if (it == mPreviews.end() || !(it->second.wanted == built.request)) continue;
        Preview& preview = it->second;
        preview.serial = batch.serial;
        preview.built = built.request;
        preview.valid = built.ok();
        preview.message = preview.valid ? "" : firstError(built);
        if (!preview.valid) continue;  // the last good image stays, dimmed
        if (!preview.material) preview.material = std::make_shared<Material>();
        std::vector<Diagnostic> problems;
        PreviewStage::apply(e.assets, built,
                            previewKey(session.file().string(), built.request.node), session.file(),
                            *preview.material, problems);
        e.log.insert(e.log.end(), problems.begin(), problems.end());
        if (!framed) mView = mStage.frame(*mRenderer, *preview.material);
        framed = true;
        draw(preview, mView);
    }
}

// Another mesh: the framing anew, and every image that has a material drawn again.
void GraphPreviews::drawAgain(EditorContext& e) {
    if (!mRenderer) mRenderer = std::make_unique<Renderer>(e.assets);
    bool framed = false;
    for (auto& [id, preview] : mPreviews) {
        if (!preview.material || !preview.material->effect) continue;
        if (!framed) mView = mStage.frame(*mRenderer, *preview.material);
        framed = true;
        draw(preview, mView);
    }
}

void GraphPreviews::draw(Preview& preview, const View& view) {
    if (!preview.target)
        preview.target = std::make_unique<RenderTarget>(kPreviewPixels, kPreviewPixels);
    FrameStats stats = mStage.draw(*mRenderer, preview.material, view, *preview.target);
    if (stats.errorDraws > 0) {
        preview.valid = false;
        preview.message = "its shader did not build (see Problems)";
    }
}

void GraphPreviews::showImages(GraphView& view) const {
    view.previews.clear();
    for (const auto& [id, preview] : mPreviews) {
        NodePreview image;
        if (preview.target)
            image.texture =
                reinterpret_cast<ImTextureID>(uintptr_t(preview.target->displayTexture()));
        image.valid = preview.valid;
        image.message = preview.message;
        view.previews[id] = image;
    }
}

}  // namespace loom::plugin
