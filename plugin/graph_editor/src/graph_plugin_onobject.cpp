// Preview on object (graph_plugin_internal.h, docs/editor.md): a node's output drawn on the
// selected object in the scene view, as Blender's Node Wrangler previews any node on the real
// object. Its effect is the node's preview (plugin/graph_preview.h) with every pass the scene
// needs — lit by each light with its shadow, or unlit — on the mesh as the graph's vertex stage
// moves it (a ShadowCaster pass when it moves). The scene view draws the object with it through
// EditorContext::drawnWith, so the scene, its undo history and its file never see it.
#include "graph_plugin_internal.h"

namespace loom::plugin {

namespace {

// The asset cache's key of the effect drawn on the object.
std::string onObjectKey(const std::string& materialFile) {
    return materialFile + "#onobject";
}

// The object's own material when it is the graph's or an instance of it (its values are the
// ones the object shows), else the graph's material.
std::shared_ptr<Material> valuesOf(EditorContext& e, NodeId object,
                                   const std::shared_ptr<Material>& graph) {
    for (const MeshRenderer& r : e.scene.node(object).renderers) {
        if (!r.material) continue;
        if (r.material == graph) return r.material;
        for (const auto& parent : e.assets.parentChain(*r.material))
            if (parent == graph) return r.material;
    }
    return graph;
}

}  // namespace

// A build still going is waited for (std::future's destructor): it holds only copies.
ObjectPreview::~ObjectPreview() = default;

void ObjectPreview::start(EditorContext& e, NodeId object, const OnObjectRequest& request,
                          const std::shared_ptr<Material>& graphMaterial) {
    if (object != mObject) stop(e);
    mObject = object;
    mWanted = {request.node, "", request.lit};
    mSource = valuesOf(e, object, graphMaterial);
    mProblem.clear();
    ++mEpoch;
}

void ObjectPreview::stop(EditorContext& e) {
    if (mObject != kNoNode) e.drawnWith.erase(mObject);
    mObject = kNoNode;
    mWanted = mBuilt = {};
    mMaterial.reset();
    mSource.reset();
    mPublished.clear();
    mBuiltSerial = ~std::uint64_t(0);
    mProblem.clear();
    ++mEpoch;
}

bool ObjectPreview::upToDate(const GraphSession& session) const {
    return !active() || (!mBuilding.valid() && session.revision() == mRevision &&
                         mBuiltSerial == mSerial && mBuilt == mWanted);
}

void ObjectPreview::take(EditorContext& e, const GraphSession& session, PreviewBuild built) {
    mBuilt = built.request;
    mBuiltSerial = mBuildSerial;
    mProblem = built.ok() ? "" : firstError(built);
    if (!built.ok()) return;  // the last good one goes on drawing
    if (!mMaterial) mMaterial = std::make_shared<Material>();
    std::vector<Diagnostic> problems;
    PreviewStage::apply(e.assets, built, onObjectKey(session.file().string()), session.file(),
                        *mMaterial, problems);
    e.log.insert(e.log.end(), problems.begin(), problems.end());
    mPublished.clear();
    for (const sg::MaterialProperty& p : built.effect.properties) mPublished.push_back(p.name);
    e.drawnWith[mObject] = mMaterial;
}

void ObjectPreview::update(EditorContext& e, const GraphSession& session,
                           const std::string& output) {
    if (!active()) return;
    if (mObject >= static_cast<NodeId>(e.scene.nodes.size()) ||
        e.scene.node(mObject).renderers.empty() ||
        !sg::findNode(session.document().graph, mWanted.node)) {
        stop(e);  // the object went (an undo of its creation), or the node did
        return;
    }
    mWanted.output = output;
    if (session.revision() != mRevision) {
        mRevision = session.revision();
        if (!(session.document().graph == mGraph)) {
            mGraph = session.document().graph;
            ++mSerial;
        }
    }
    if (mBuilding.valid() &&
        mBuilding.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
        PreviewBuild built = mBuilding.get();
        if (mBuildEpoch == mEpoch && built.request == mWanted) take(e, session, std::move(built));
    }
    // The values the object shows, as they change (the inspector, a published value dragged).
    if (mMaterial && mSource) {
        for (const std::string& name : mPublished) {
            auto value = mSource->values.find(name);
            if (value != mSource->values.end()) mMaterial->values[name] = value->second;
        }
    }
    if (mBuilding.valid() || (mBuiltSerial == mSerial && mBuilt == mWanted)) return;
    mBuildEpoch = mEpoch;
    mBuildSerial = mSerial;
    mBuilding = std::async(std::launch::async,
                           [graph = mGraph, library = &session.library(), request = mWanted,
                            key = onObjectKey(session.file().string())] {
                               return buildPreview(graph, *library, request, key, 1);
                           });
}

}  // namespace loom::plugin
