// Saving a scene back to glTF (docs/scene-files.md): the source file's JSON, read with its key
// order and its numbers' texts (gltf_json.h), updated with what the scene changed, written in
// the canonical layout, atomically. What the scene did not change stays byte for byte as the
// source has it. Nodes added in the editor are appended, deleted ones dropped and every node
// index renumbered. A node's values: gltf_value_writer.cpp; meshes, materials and geometry
// made in code: gltf_mesh_writer.cpp.
#include <algorithm>
#include <fstream>
#include <set>

#include "engine/limits.h"
#include "engine/scene.h"
#include "gltf_save.h"

namespace loom {

namespace fs = std::filesystem;
using gltfjson::indexValue;
using gltfjson::Json;

namespace gltfsave {

namespace {

// Relative URIs of buffers and images, and the `.mat` paths of materials, are relative to
// the file: rebase them when saving somewhere else.
void rebasePaths(Json& root, const fs::path& from, const fs::path& to) {
    if (from == to) return;
    auto rebase = [&](Json& holder, const char* key) {
        Json* value = holder.is_object() && holder.contains(key) ? &holder[key] : nullptr;
        if (!value || !value->is_string()) return;
        std::string uri = *value;
        if (uri.rfind("data:", 0) == 0 || uri.find("://") != std::string::npos) return;
        *value = fs::relative(from / uri, to).generic_string();
    };
    for (const char* list : {"buffers", "images", "materials"}) {
        if (!root.contains(list) || !root[list].is_array()) continue;
        for (Json& item : root[list])
            if (std::string(list) != "materials")
                rebase(item, "uri");
            else if (item.is_object() && item.contains("extras"))
                rebase(item["extras"], "material");
    }
}

// The nodes the loader read: those reached from the default scene's roots, depth first.
std::vector<bool> loadedNodes(const Json& nodes, const std::vector<long long>& roots) {
    std::vector<bool> reached(nodes.size(), false);
    std::vector<long long> pending(roots.rbegin(), roots.rend());
    while (!pending.empty()) {
        long long i = pending.back();
        pending.pop_back();
        if (i < 0 || size_t(i) >= nodes.size() || reached[size_t(i)]) continue;
        reached[size_t(i)] = true;
        if (const Json* children = member(nodes[size_t(i)], "children");
            children && children->is_array())
            for (const Json& child : *children) pending.push_back(indexValue(child));
    }
    return reached;
}

std::vector<long long> indexList(const Json* list) {
    std::vector<long long> out;
    if (list && list->is_array())
        for (const Json& item : *list) out.push_back(indexValue(item));
    return out;
}

}  // namespace

// [SECTION] The plan: which source nodes stay, where every node goes
void SceneWriter::refuse(DiagnosticCode code, std::string message) {
    mProblems.push_back(makeDiagnostic(code, Severity::Error, mTarget.string(), "", 0, 0,
                                       "not saved: " + std::move(message)));
    mRefused = true;
}

void SceneWriter::warn(DiagnosticCode code, std::string message) {
    mProblems.push_back(
        makeDiagnostic(code, Severity::Warning, mTarget.string(), "", 0, 0, std::move(message)));
}

// A source node stays when a scene node was loaded from it, or when the loader never read it
// (it is in no scene the editor showed). The first scene node that names a source node is
// saved there; any other, and every node made in code, is appended.
void SceneWriter::plan(const std::vector<bool>& reached) {
    size_t sources = reached.size(), count = 0;
    mOwner.assign(sources, kNoNode);
    for (NodeId id = 0; id < mScene.nodes.size(); ++id) {
        int s = mScene.nodes[id].sourceIndex;
        if (s >= 0 && size_t(s) < sources && mOwner[size_t(s)] == kNoNode) mOwner[size_t(s)] = id;
    }
    mSourceTo.assign(sources, -1);
    for (size_t i = 0; i < sources; ++i)
        if (mOwner[i] != kNoNode || !reached[i]) mSourceTo[i] = (long long)count++;
    for (NodeId id = 0; id < mScene.nodes.size(); ++id) {
        int s = mScene.nodes[id].sourceIndex;
        bool mine = s >= 0 && size_t(s) < sources && mOwner[size_t(s)] == id;
        mFresh.push_back(!mine);
        mOutput.push_back(mine ? mSourceTo[size_t(s)] : (long long)count++);
    }
    mRenumbered =
        count != sources || std::find(mSourceTo.begin(), mSourceTo.end(), -1) != mSourceTo.end();
}

// A list of source node indices, renumbered: deleted nodes dropped; an index the source did
// not have (an error the loader reported) is kept unless the numbers move under it.
Json SceneWriter::remapNodes(const Json& list) const {
    if (!mRenumbered || !list.is_array()) return list;
    Json out = Json::array();
    for (const Json& item : list) {
        long long i = indexValue(item);
        if (i >= 0 && size_t(i) < mSourceTo.size() && mSourceTo[size_t(i)] >= 0)
            out.push_back(mSourceTo[size_t(i)]);
    }
    return out;
}

// A node's children or a scene's roots as the scene holds them (`wanted`): the renumbered
// source list while it holds those in that order (it may hold more: nodes the loader skipped
// as a second parent's), else `wanted`. A scene node the source lists here but the scene holds
// elsewhere (moved under another parent) leaves the list. An empty list is left out, as glTF
// asks.
void SceneWriter::writeNodeList(Json& object, const std::string& key,
                                const std::vector<NodeId>& wanted) {
    std::vector<long long> want;
    for (NodeId id : wanted) want.push_back(mOutput[id]);
    const Json* source = member(object, key);
    Json list = source ? remapNodes(*source) : Json::array();
    std::set<long long> wantSet(want.begin(), want.end());
    std::set<long long> sceneNodes;
    for (NodeId id = 0; id < mScene.nodes.size(); ++id) sceneNodes.insert(mOutput[id]);
    std::vector<long long> kept;
    bool moved = false;
    for (long long i : indexList(&list)) {
        if (wantSet.count(i)) kept.push_back(i);
        if (!wantSet.count(i) && sceneNodes.count(i)) moved = true;
    }
    if (kept != want || moved) {
        // What the scene holds here, then the entries that are no scene node's, as they were.
        Json rebuilt = want;
        for (long long i : indexList(&list))
            if (!wantSet.count(i) && !sceneNodes.count(i)) rebuilt.push_back(i);
        list = std::move(rebuilt);
    }
    if (list.empty())
        object.erase(key);
    else
        slot(object, key) = std::move(list);
}

// [SECTION] Nodes
void SceneWriter::writeNodes() {
    Json& source = mRoot["nodes"];
    Json nodes = Json::array();
    for (size_t i = 0; i < mSourceTo.size(); ++i) {
        if (mSourceTo[i] < 0) continue;
        nodes.push_back(std::move(source[i]));
        Json& node = nodes.back();
        if (mOwner[i] == kNoNode && member(node, "children"))  // a node of another scene
            node["children"] = remapNodes(node["children"]);
    }
    for (NodeId id = 0; id < mScene.nodes.size(); ++id)
        if (mFresh[id]) nodes.push_back(Json::object());
    // Written into `nodes` apart from the root: adding a key to the root moves its members.
    for (NodeId id = 0; id < mScene.nodes.size(); ++id) writeNode(nodes[size_t(mOutput[id])], id);
    mRoot["nodes"] = std::move(nodes);
}

void SceneWriter::writeNode(Json& json, NodeId id) {
    const Node& n = mScene.nodes[id];
    bool fresh = mFresh[id];
    const Json* name = member(json, "name");
    std::string loadedName = fresh ? "" : name && name->is_string() ? name->get<std::string>() : "";
    if (!fresh && loadedName.empty()) loadedName = "Node " + std::to_string(n.sourceIndex);
    if (n.name != loadedName) slot(json, "name") = n.name;
    writeTransform(json, n.local);
    writeShadowFlags(json, n);
    const Json* mesh = member(json, "mesh");
    long long current = mesh ? indexValue(*mesh) : -1;
    long long now = meshFor(n, fresh, current);
    if (now >= 0 && now != current)
        slot(json, "mesh") = now;
    else if (now < 0 && current >= 0)
        json.erase("mesh");
    writeNodeLight(json, n);
    if (fresh)
        writeFreshParts(json, n);
    else
        writeLoadedParts(json, n);
    writeNodeList(json, "children", n.children);
}

// The light a node's KHR_lights_punctual names, made the scene's; a new entry for a node that
// had none; the reference dropped when the scene's node has no light any more.
void SceneWriter::writeNodeLight(Json& json, const Node& n) {
    const Json* ext = member(json, "extensions");
    const Json* ref = ext ? member(*ext, "KHR_lights_punctual") : nullptr;
    const Json* light = ref ? member(*ref, "light") : nullptr;
    long long index = light ? indexValue(*light) : -1;
    const Json* rootExt = member(mRoot, "extensions");
    const Json* khr = rootExt ? member(*rootExt, "KHR_lights_punctual") : nullptr;
    const Json* lights = khr ? member(*khr, "lights") : nullptr;
    if (!lights || !lights->is_array() || index >= (long long)lights->size()) index = -1;
    if (!n.light) {
        const Json* type = index >= 0 ? member((*lights)[size_t(index)], "type") : nullptr;
        static const std::set<std::string> kLoadable{"directional", "point", "spot"};
        if (!type || !type->is_string() || !kLoadable.count(type->get<std::string>())) return;
        json["extensions"].erase("KHR_lights_punctual");  // the editor removed it
        if (json["extensions"].empty()) json.erase("extensions");
        return;
    }
    if (index < 0) {
        // Before the list is taken: adding a key to the root moves its members.
        Json& used = slot(mRoot, "extensionsUsed");
        if (!used.is_array()) used = Json::array();
        if (std::find(used.begin(), used.end(), Json("KHR_lights_punctual")) == used.end())
            used.push_back("KHR_lights_punctual");
        Json& list = slot(slot(slot(mRoot, "extensions"), "KHR_lights_punctual"), "lights");
        if (!list.is_array()) list = Json::array();
        index = (long long)list.size();
        list.push_back({{"name", n.name}});
        slot(slot(json, "extensions"), "KHR_lights_punctual") = {{"light", index}};
    }
    writeLight(mRoot["extensions"]["KHR_lights_punctual"]["lights"][size_t(index)], *n.light);
}

// A new node's camera and behaviours.
void SceneWriter::writeFreshParts(Json& json, const Node& n) {
    if (n.camera) {
        Json& cameras = slot(mRoot, "cameras");
        if (!cameras.is_array()) cameras = Json::array();
        cameras.push_back(cameraEntry(n));
        slot(json, "camera") = cameras.size() - 1;
    }
    if (!n.behaviours.empty()) writeBehaviours(json, n.behaviours);
}

// A loaded node's camera (the glTF camera it names, made the scene's; a new one for a node
// that had none; the reference dropped when the node has none any more) and its behaviours,
// each written only when it differs from what the loader read. Nodes sharing a glTF camera
// share its edits.
void SceneWriter::writeLoadedParts(Json& json, const Node& n) {
    const Json* ref = member(json, "camera");
    long long index = ref ? indexValue(*ref) : -1;
    Json* cameras = mRoot.contains("cameras") ? &mRoot["cameras"] : nullptr;
    if (!cameras || !cameras->is_array() || index >= (long long)cameras->size()) index = -1;
    if (!n.camera && index >= 0) json.erase("camera");  // the editor removed it
    if (n.camera && index >= 0) writeCamera((*cameras)[size_t(index)], *n.camera);
    if (n.camera && index < 0) {
        Json& list = slot(mRoot, "cameras");
        if (!list.is_array()) list = Json::array();
        list.push_back(cameraEntry(n));
        slot(json, "camera") = list.size() - 1;
    }
    if (loadedBehaviours(json) != n.behaviours) writeBehaviours(json, n.behaviours);
}

// [SECTION] Meshes no node draws any more
// The glTF meshes the file's nodes draw.
std::set<long long> SceneWriter::meshesDrawn() const {
    std::set<long long> drawn;
    if (const Json* nodes = member(mRoot, "nodes"); nodes && nodes->is_array())
        for (const Json& node : *nodes)
            if (const Json* mesh = member(node, "mesh"); mesh && indexValue(*mesh) >= 0)
                drawn.insert(indexValue(*mesh));
    return drawn;
}

// A mesh that a node drew when the scene was loaded and none draws now (its nodes deleted, or
// given a copy) leaves the file, and the meshes after it move up. A mesh no node drew before
// stays: an unchanged file saves to its own bytes. Its accessors and bytes stay (glTF allows
// unused accessors; the validators note them, no more).
void SceneWriter::dropMeshesNoLongerDrawn(const std::set<long long>& drawnBefore) {
    Json* meshes = mRoot.contains("meshes") ? &mRoot["meshes"] : nullptr;
    if (!meshes || !meshes->is_array()) return;
    std::set<long long> drawnNow = meshesDrawn();
    std::vector<long long> to(meshes->size());
    long long next = 0;
    for (size_t m = 0; m < meshes->size(); ++m)
        to[m] = drawnBefore.count((long long)m) && !drawnNow.count((long long)m) ? -1 : next++;
    if (next == (long long)meshes->size()) return;  // none gone
    Json kept = Json::array();
    for (size_t m = 0; m < meshes->size(); ++m)
        if (to[m] >= 0) kept.push_back(std::move((*meshes)[m]));
    *meshes = std::move(kept);
    for (Json& node : mRoot["nodes"]) {
        const Json* mesh = member(node, "mesh");
        long long index = mesh ? indexValue(*mesh) : -1;
        if (index >= 0 && size_t(index) < to.size()) node["mesh"] = to[size_t(index)];
    }
}

// [SECTION] Scenes, skins, animations, ambient
void SceneWriter::remapScenesSkinsAnimations() {
    if (Json* scenes = mRoot.contains("scenes") ? &mRoot["scenes"] : nullptr;
        scenes && scenes->is_array())
        for (size_t s = 0; s < scenes->size(); ++s) {
            Json& scene = (*scenes)[s];
            if ((long long)s == mSceneIndex)
                writeNodeList(scene, "nodes", mScene.roots);
            else if (member(scene, "nodes"))
                scene["nodes"] = remapNodes(scene["nodes"]);
        }
    if (!mRenumbered) return;
    if (Json* skins = mRoot.contains("skins") ? &mRoot["skins"] : nullptr;
        skins && skins->is_array())
        for (size_t s = 0; s < skins->size(); ++s) {
            Json& skin = (*skins)[s];
            if (const Json* joints = member(skin, "joints")) {
                Json remapped = remapNodes(*joints);
                if (remapped.size() != joints->size())
                    refuse(DiagnosticCode::GltfUnsupported,
                           "a deleted node is a joint of skin " + std::to_string(s));
                skin["joints"] = std::move(remapped);
            }
            if (const Json* skeleton = member(skin, "skeleton")) {
                Json remapped = remapNodes(Json::array({*skeleton}));
                if (remapped.empty())
                    skin.erase("skeleton");
                else
                    skin["skeleton"] = remapped[0];
            }
        }
    Json* animations = mRoot.contains("animations") ? &mRoot["animations"] : nullptr;
    if (!animations || !animations->is_array()) return;
    Json kept = Json::array();
    for (Json& animation : *animations) {
        Json* channels = animation.contains("channels") ? &animation["channels"] : nullptr;
        if (channels && channels->is_array()) {
            Json left = Json::array();
            for (Json& channel : *channels) {
                Json* target = channel.contains("target") ? &channel["target"] : nullptr;
                const Json* node = target ? member(*target, "node") : nullptr;
                if (node) {
                    Json remapped = remapNodes(Json::array({*node}));
                    if (remapped.empty()) continue;  // its node was deleted
                    (*target)["node"] = remapped[0];
                }
                left.push_back(std::move(channel));
            }
            if (left.empty()) continue;  // glTF wants one channel at least
            *channels = std::move(left);
        }
        kept.push_back(std::move(animation));
    }
    if (kept.empty())
        mRoot.erase("animations");
    else
        *animations = std::move(kept);
}

// Where the loader found the ambient (the scene's extras, the asset's, the root's), or the
// scene's extras when it found none.
void SceneWriter::writeAmbient() {
    std::vector<Json*> holders;
    if (mSceneIndex >= 0) holders.push_back(&mRoot["scenes"][size_t(mSceneIndex)]);
    if (mRoot.contains("asset")) holders.push_back(&mRoot["asset"]);
    holders.push_back(&mRoot);
    Json* holder = holders.front();
    std::vector<float> loaded{0.03f, 0.03f, 0.03f};
    for (Json* h : holders) {
        const Json* extras = member(*h, "extras");
        if (auto v = floatsOf(extras ? member(*extras, "ambient") : nullptr, 3)) {
            holder = h;
            loaded = *v;
            break;
        }
    }
    std::vector<float> now = components(mScene.ambient);
    if (now != loaded) writeFloats(extrasOf(*holder), "ambient", now, loaded);
}

bool SceneWriter::write() {
    Json& nodes = mRoot["nodes"];
    if (!nodes.is_array()) nodes = Json::array();
    const Json* scenes = member(mRoot, "scenes");
    std::vector<long long> roots;
    if (scenes && scenes->is_array() && !scenes->empty()) {
        const Json* index = member(mRoot, "scene");
        mSceneIndex = index ? indexValue(*index) : 0;
        if (mSceneIndex < 0 || size_t(mSceneIndex) >= scenes->size()) mSceneIndex = 0;
        roots = indexList(member((*scenes)[size_t(mSceneIndex)], "nodes"));
    } else {  // no scene: every node that is nobody's child is a root
        std::set<long long> children;
        for (const Json& node : nodes)
            for (long long c : indexList(member(node, "children"))) children.insert(c);
        for (size_t i = 0; i < nodes.size(); ++i)
            if (!children.count((long long)i)) roots.push_back((long long)i);
    }
    plan(loadedNodes(nodes, roots));
    for (NodeId id = 0; id < mScene.nodes.size(); ++id) {
        int m = mScene.nodes[id].sourceMesh;
        if (m >= 0) ++mMeshUsers[m];
    }
    for (size_t i = 0; i < mSourceTo.size(); ++i)
        if (mSourceTo[i] >= 0 && mOwner[i] == kNoNode)
            if (const Json* mesh = member(nodes[i], "mesh")) ++mMeshUsers[indexValue(*mesh)];
    fs::path from = fs::absolute(mScene.path).parent_path().lexically_normal();
    rebasePaths(mRoot, from, fs::absolute(mDir).lexically_normal());
    std::set<long long> drawnBefore = meshesDrawn();
    writeNodes();
    dropMeshesNoLongerDrawn(drawnBefore);
    writeStandIns();
    writeMaterialShadowFlags();
    remapScenesSkinsAnimations();
    writeAmbient();
    return finishBuffer() && !mRefused;
}

}  // namespace gltfsave

// [SECTION] The file
namespace {

void fail(std::vector<Diagnostic>& problems, DiagnosticCode code, const std::string& path,
          const std::string& message) {
    problems.push_back(makeDiagnostic(code, Severity::Error, path, "", 0, 0, message));
}

// Written beside, then renamed: a crash leaves the old file or the new one.
bool writeAtomically(const fs::path& path, std::string_view bytes,
                     std::vector<Diagnostic>& problems) {
    fs::path temporary = fs::path(path).concat(".saving");
    {
        std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
        out.write(bytes.data(), std::streamsize(bytes.size()));
        if (!out.flush()) {
            fail(problems, DiagnosticCode::FileUnreadable, path.string(), "cannot write the file");
            return false;
        }
    }
    std::error_code ec;
    fs::rename(temporary, path, ec);
    if (ec)
        fail(problems, DiagnosticCode::FileUnreadable, path.string(),
             "cannot replace: " + ec.message());
    return !ec;
}

std::optional<Json> readSource(const std::string& path, std::vector<Diagnostic>& problems) {
    std::ifstream in(path, std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::string why;
    std::optional<Json> root =
        in.bad() ? std::nullopt : gltfjson::parse(text, why, limits::kJsonDepth);
    if (root && root->is_object() && root->contains("nodes")) return root;
    fail(problems, DiagnosticCode::GltfParse, path,
         "cannot re-read the scene's source" + (why.empty() ? "" : " (" + why + ")"));
    return std::nullopt;
}

bool writeScene(const Scene& scene, const std::string& path, std::vector<Diagnostic>& problems) {
    if (fs::path(scene.path).extension() != ".gltf" || fs::path(path).extension() != ".gltf") {
        fail(problems, DiagnosticCode::GltfUnsupported, path,
             "scenes are saved from and to .gltf files (this one came from '" + scene.path + "')");
        return false;
    }
    std::optional<Json> root = readSource(scene.path, problems);
    if (!root) return false;
    gltfsave::SceneWriter writer(*root, scene, fs::absolute(path), problems);
    if (!writer.write()) return false;
    std::string why;
    std::optional<std::string> text = gltfjson::write(*root, why);
    if (!text) {
        fail(problems, DiagnosticCode::GltfParse, path, "not saved: " + why);
        return false;
    }
    const std::vector<uint8_t>& bytes = writer.bufferBytes();
    if (!bytes.empty() &&
        !writeAtomically(writer.bufferFile(),
                         {reinterpret_cast<const char*>(bytes.data()), bytes.size()}, problems))
        return false;
    return writeAtomically(path, *text, problems);
}

}  // namespace

// A source whose JSON has other types where a scene has its nodes, meshes and lights is not
// saved over: nlohmann's exceptions become a problem.
bool saveGltfScene(const Scene& scene, const std::string& path, std::vector<Diagnostic>& problems) {
    try {
        return writeScene(scene, path, problems);
    } catch (const Json::exception& e) {
        std::string why = e.what();
        size_t detail = why.find("] ");
        fail(problems, DiagnosticCode::GltfParse, path,
             "not saved: the scene's JSON cannot be updated (" +
                 (detail == std::string::npos ? why : why.substr(detail + 2)) + ")");
        return false;
    }
}

}  // namespace loom
