// Creating, duplicating and deleting scene nodes, and the undo history (scene_edit.h).
#include "engine/scene_edit.h"

#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <functional>

#include "gltf_transform.h"

namespace loom {

// [SECTION] What Create makes (the meshes: mesh.cpp)
namespace {

Light lightOf(LightType type) {
    Light light;
    light.type = type;
    light.intensity = type == LightType::Directional ? 2.0f : 10.0f;
    light.range = type == LightType::Directional ? 0.0f : 10.0f;
    light.innerConeAngle = 0.35f;
    light.outerConeAngle = 0.6f;
    return light;
}

}  // namespace

const char* createKindName(CreateKind kind) {
    switch (kind) {
        case CreateKind::PointLight: return "Point Light";
        case CreateKind::SpotLight: return "Spot Light";
        case CreateKind::DirectionalLight: return "Directional Light";
        case CreateKind::Cube: return "Cube";
        case CreateKind::Sphere: return "Sphere";
        case CreateKind::Plane: return "Plane";
        case CreateKind::Empty: return "Empty";
    }
    return "Node";
}

std::string uniqueName(const Scene& scene, const std::string& base) {
    if (scene.find(base) == kNoNode) return base;
    for (int n = 2;; ++n) {
        std::string name = base + " " + std::to_string(n);
        if (scene.find(name) == kNoNode) return name;
    }
}

// [SECTION] Creating
NodeId createNode(Scene& scene, AssetCache& assets, CreateKind kind, glm::vec3 position) {
    Node node;
    node.name = uniqueName(scene, createKindName(kind));
    node.local.translation = position;
    const glm::quat down = glm::angleAxis(glm::radians(-90.0f), glm::vec3(1, 0, 0));
    std::shared_ptr<Mesh> mesh;
    switch (kind) {
        case CreateKind::PointLight: node.light = lightOf(LightType::Point); break;
        case CreateKind::SpotLight:
            node.light = lightOf(LightType::Spot);
            node.local.rotation = down;
            break;
        case CreateKind::DirectionalLight:
            node.light = lightOf(LightType::Directional);
            // As a sun: 50 degrees up, from the side (Unity's default directional light).
            node.local.rotation = glm::quat(glm::radians(glm::vec3(-50.0f, -30.0f, 0.0f)));
            break;
        case CreateKind::Cube: mesh = makeCube(1.0f); break;
        case CreateKind::Sphere: mesh = makeSphere(0.5f, 24, 48); break;
        case CreateKind::Plane: mesh = makePlane(10.0f); break;
        case CreateKind::Empty: break;
    }
    if (mesh) {
        MeshRenderer renderer;
        renderer.mesh = mesh;
        renderer.material = std::make_shared<Material>();
        renderer.material->name = "Default";
        renderer.material->effect = assets.builtinEffect("Default");
        node.renderers.push_back(renderer);
    }
    return scene.add(std::move(node));
}

// [SECTION] Duplicating and deleting
static std::string copyName(const Scene& scene, const std::string& name) {
    for (int n = 1;; ++n) {
        std::string copy = name + " (" + std::to_string(n) + ")";
        if (scene.find(copy) == kNoNode) return copy;
    }
}

NodeId duplicateNode(Scene& scene, NodeId node) {
    if (node >= scene.nodes.size()) return kNoNode;
    // Copies the subtree depth first; each copy is a new node for saving.
    std::function<NodeId(NodeId, NodeId)> copy = [&](NodeId from, NodeId parent) {
        Node n = scene.node(from);
        n.sourceIndex = -1;  // saved as a new glTF node; sourceMesh and sourcePrimitive stay
        std::vector<NodeId> children = n.children;
        NodeId id = scene.add(std::move(n), parent);
        for (NodeId child : children) copy(child, id);
        return id;
    };
    const NodeId parent = scene.node(node).parent;
    NodeId top = copy(node, parent);
    scene.node(top).name = copyName(scene, scene.node(node).name);
    // Beside the original in its parent's list (or the roots), not at the end.
    std::vector<NodeId>& siblings = parent == kNoNode ? scene.roots : scene.node(parent).children;
    siblings.pop_back();
    auto at = std::find(siblings.begin(), siblings.end(), node);
    siblings.insert(at == siblings.end() ? at : at + 1, top);
    return top;
}

void deleteNode(Scene& scene, NodeId node) {
    if (node >= scene.nodes.size()) return;
    std::vector<bool> gone(scene.nodes.size(), false);
    std::function<void(NodeId)> mark = [&](NodeId id) {
        gone[id] = true;
        for (NodeId child : scene.node(id).children) mark(child);
    };
    mark(node);
    std::vector<NodeId> remap(scene.nodes.size(), kNoNode);
    std::vector<Node> kept;
    for (NodeId id = 0; id < scene.nodes.size(); ++id)
        if (!gone[id]) remap[id] = NodeId(kept.size()), kept.push_back(std::move(scene.nodes[id]));
    auto remapList = [&](std::vector<NodeId>& ids) {
        std::vector<NodeId> out;
        for (NodeId id : ids)
            if (id < remap.size() && remap[id] != kNoNode) out.push_back(remap[id]);
        ids = std::move(out);
    };
    for (Node& n : kept) {
        n.parent = n.parent < remap.size() ? remap[n.parent] : kNoNode;
        remapList(n.children);
    }
    remapList(scene.roots);
    scene.nodes = std::move(kept);
}

bool reparentNode(Scene& scene, NodeId node, NodeId parent) {
    if (node >= scene.nodes.size() || (parent != kNoNode && parent >= scene.nodes.size()))
        return false;
    for (NodeId up = parent; up != kNoNode; up = scene.node(up).parent)
        if (up == node) return false;  // under itself or a child of its own
    glm::mat4 world = scene.worldMatrix(node);
    glm::mat4 parentWorld = parent == kNoNode ? glm::mat4(1.0f) : scene.worldMatrix(parent);
    glm::mat4 local = glm::inverse(parentWorld) * world;
    double values[16];
    for (int i = 0; i < 16; ++i) values[i] = double(local[i / 4][i % 4]);
    NodeId old = scene.node(node).parent;
    std::vector<NodeId>& from = old == kNoNode ? scene.roots : scene.node(old).children;
    from.erase(std::remove(from.begin(), from.end(), node), from.end());
    std::vector<NodeId>& to = parent == kNoNode ? scene.roots : scene.node(parent).children;
    to.push_back(node);
    Node& n = scene.node(node);
    n.parent = parent;
    n.local = decomposeGltfMatrix(values);
    return true;
}

// [SECTION] The preview scene
PreviewScene makePreviewScene() {
    PreviewScene p;
    p.scene.ambient = glm::vec3(0.08f);
    Node ball;
    ball.name = "Preview";
    ball.renderers.push_back({makeSphere(1.0f, 24, 32), nullptr, false, false});
    p.ball = p.scene.add(std::move(ball));
    Node light;
    light.name = "Light";
    light.local.translation = {-2.0f, 3.0f, 3.0f};
    light.local.rotation =
        glm::quatLookAt(glm::normalize(glm::vec3(2.0f, -3.0f, -3.0f)), glm::vec3(0, 1, 0));
    Light sun;
    sun.type = LightType::Directional;
    sun.intensity = 3.0f;
    sun.castShadows = false;
    light.light = sun;
    p.scene.add(std::move(light));
    Node camera;
    camera.name = "Camera";
    camera.local.translation = {0.0f, 0.0f, 3.2f};
    camera.camera = Camera();
    p.camera = p.scene.add(std::move(camera));
    return p;
}

// [SECTION] Undo history
SceneState SceneState::of(const Scene& scene) {
    return {scene.nodes, scene.roots, scene.ambient};
}

void SceneState::applyTo(Scene& scene) const {
    scene.nodes = nodes;
    scene.roots = roots;
    scene.ambient = ambient;
}

bool SceneState::matches(const Scene& scene) const {
    return scene.ambient == ambient && scene.roots == roots && scene.nodes == nodes;
}

SceneHistory::SceneHistory(const Scene& scene) : mCurrent(SceneState::of(scene)) {}

bool SceneHistory::record(const Scene& scene, const std::string& what) {
    if (mCurrent.matches(scene)) return false;
    Step step{what, std::move(mCurrent), SceneState::of(scene), mNextSerial++};
    mCurrent = step.after;
    mUndo.push_back(std::move(step));
    if (mUndo.size() > kMaxSteps) mUndo.erase(mUndo.begin());
    mRedo.clear();
    return true;
}

void SceneHistory::recordOutside(const Scene& scene, const std::string& what,
                                 std::function<void()> undo, std::function<void()> redo) {
    record(scene);
    Step step{what, mCurrent, mCurrent, mNextSerial++, std::move(undo), std::move(redo)};
    mUndo.push_back(std::move(step));
    if (mUndo.size() > kMaxSteps) mUndo.erase(mUndo.begin());
    mRedo.clear();
}

unsigned SceneHistory::topStep() const {
    for (auto it = mUndo.rbegin(); it != mUndo.rend(); ++it)
        if (!it->undoOutside) return it->serial;
    return 0;
}

bool SceneHistory::undo(Scene& scene) {
    record(scene);  // an edit not recorded yet is a step of its own, undone first
    if (mUndo.empty()) return false;
    if (mUndo.back().undoOutside)
        mUndo.back().undoOutside();
    else
        mUndo.back().before.applyTo(scene);
    mCurrent = mUndo.back().before;
    mRedo.push_back(std::move(mUndo.back()));
    mUndo.pop_back();
    return true;
}

bool SceneHistory::redo(Scene& scene) {
    if (record(scene)) return false;  // an edit since the undo: it dropped what was undone
    if (mRedo.empty()) return false;
    if (mRedo.back().redoOutside)
        mRedo.back().redoOutside();
    else
        mRedo.back().after.applyTo(scene);
    mCurrent = mRedo.back().after;
    mUndo.push_back(std::move(mRedo.back()));
    mRedo.pop_back();
    return true;
}

}  // namespace loom
