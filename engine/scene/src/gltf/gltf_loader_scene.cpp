// The glTF loader's scene graph (gltf_loader_internal.h): the default scene's nodes depth
// first, their transforms, extras (shadows, behaviours), KHR_lights_punctual lights and
// cameras; the ambient light; the lights past the shadow-map budget.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/limits.h"
#include "gltf/gltf_loader_internal.h"
#include "gltf_transform.h"

namespace loom::gltf {
namespace {

nlohmann::json toJson(const tinygltf::Value& v) {
    if (v.IsBool()) return v.Get<bool>();
    if (v.IsInt()) return v.Get<int>();
    if (v.IsReal()) return v.Get<double>();
    if (v.IsString()) return v.Get<std::string>();
    if (v.IsArray()) {
        nlohmann::json array = nlohmann::json::array();
        for (size_t i = 0; i < v.ArrayLen(); ++i) array.push_back(toJson(v.Get(int(i))));
        return array;
    }
    if (v.IsObject()) {
        nlohmann::json object = nlohmann::json::object();
        for (const auto& [key, value] : v.Get<tinygltf::Value::Object>())
            object[key] = toJson(value);
        return object;
    }
    return nullptr;
}

}  // namespace

// [SECTION] Nodes
std::vector<int> GltfReader::sceneRoots() {
    if (mModel.scenes.empty()) {
        // No scene: every node that is nobody's child is a root.
        std::vector<bool> isChild(mModel.nodes.size(), false);
        for (const auto& node : mModel.nodes)
            for (int child : node.children)
                if (child >= 0 && size_t(child) < isChild.size()) isChild[size_t(child)] = true;
        std::vector<int> roots;
        for (size_t i = 0; i < isChild.size(); ++i)
            if (!isChild[i]) roots.push_back(int(i));
        return roots;
    }
    int index = mModel.defaultScene < 0 ? 0 : mModel.defaultScene;
    if (size_t(index) >= mModel.scenes.size()) {
        error(DiagnosticCode::GltfBadNode,
              "the default scene " + std::to_string(index) + " does not exist; using scene 0");
        index = 0;
    }
    return mModel.scenes[size_t(index)].nodes;
}

// Depth first with an explicit stack: a file can nest nodes deeper than the call stack.
void GltfReader::readHierarchy(Scene& scene, const std::vector<int>& roots) {
    std::vector<bool> reached(mModel.nodes.size(), false);
    std::vector<std::pair<int, NodeId>> pending;
    for (auto it = roots.rbegin(); it != roots.rend(); ++it) pending.push_back({*it, kNoNode});
    while (!pending.empty()) {
        auto [index, parent] = pending.back();
        pending.pop_back();
        if (index < 0 || size_t(index) >= mModel.nodes.size()) {
            error(DiagnosticCode::GltfBadNode, "node " + std::to_string(index) +
                                                   " does not exist (" +
                                                   std::to_string(mModel.nodes.size()) + " nodes)");
            continue;
        }
        if (reached[size_t(index)]) {
            error(DiagnosticCode::GltfBadNode,
                  "node " + std::to_string(index) + " has two parents or is its own ancestor");
            continue;
        }
        reached[size_t(index)] = true;
        NodeId id = scene.add(readNode(index), parent);
        const auto& children = mModel.nodes[size_t(index)].children;
        for (auto it = children.rbegin(); it != children.rend(); ++it) pending.push_back({*it, id});
    }
}

Node GltfReader::readNode(int index) {
    const tinygltf::Node& gltf = mModel.nodes[size_t(index)];
    Node node;
    node.name = gltf.name.empty() ? "Node " + std::to_string(index) : gltf.name;
    node.sourceIndex = index;
    node.local = localTransform(gltf, index);
    if (gltf.mesh >= 0 && size_t(gltf.mesh) < mModel.meshes.size()) {
        node.renderers = renderersFor(gltf.mesh);
        node.sourceMesh = gltf.mesh;
    } else if (gltf.mesh >= 0 || gltf.mesh < -1)
        error(DiagnosticCode::GltfBadMesh, "node \"" + node.name + "\" uses mesh " +
                                               std::to_string(gltf.mesh) + ", but the file has " +
                                               std::to_string(mModel.meshes.size()));
    if (gltf.camera != -1) node.camera = cameraFor(gltf.camera, index);
    node.light = lightFor(gltf, index);
    readNodeExtras(gltf.extras, index, node);
    return node;
}

Transform GltfReader::localTransform(const tinygltf::Node& gltf, int index) {
    Transform t;
    if (gltf.matrix.size() == 16) {
        double m[16];
        std::copy(gltf.matrix.begin(), gltf.matrix.end(), m);
        return decomposeGltfMatrix(m);
    }
    bool ok = (gltf.matrix.empty() || gltf.matrix.size() == 16) &&
              (gltf.translation.empty() || gltf.translation.size() == 3) &&
              (gltf.rotation.empty() || gltf.rotation.size() == 4) &&
              (gltf.scale.empty() || gltf.scale.size() == 3);
    if (!ok)
        error(DiagnosticCode::GltfBadNode,
              "node " + std::to_string(index) + " has a transform of the wrong length");
    if (gltf.translation.size() == 3) t.translation = toVec3(gltf.translation);
    if (gltf.scale.size() == 3) t.scale = toVec3(gltf.scale);
    if (gltf.rotation.size() == 4) {
        const auto& r = gltf.rotation;  // glTF: x, y, z, w
        t.rotation = gltfRotation(r[0], r[1], r[2], r[3]);
    }
    return t;
}

void GltfReader::readNodeExtras(const tinygltf::Value& extras, int index, Node& node) {
    for (const char* key : {"castShadows", "receiveShadows"}) {
        const tinygltf::Value* flag = extra(extras, key);
        if (!flag) continue;
        if (!flag->IsBool()) {
            warning(DiagnosticCode::GltfBadExtras,
                    "node " + std::to_string(index) + ": extras." + key + " must be a boolean");
            continue;
        }
        for (MeshRenderer& r : node.renderers)
            (std::string(key) == "castShadows" ? r.castShadows : r.receiveShadows) =
                flag->Get<bool>();
    }
    if (const tinygltf::Value* list = extra(extras, "behaviours"))
        readBehaviours(*list, index, node);
}

void GltfReader::readBehaviours(const tinygltf::Value& list, int index, Node& node) {
    std::string what = "node " + std::to_string(index) + ": extras.behaviours";
    if (!list.IsArray()) {
        warning(DiagnosticCode::GltfBadExtras, what + " must be an array");
        return;
    }
    for (size_t i = 0; i < list.ArrayLen(); ++i) {
        nlohmann::json item = toJson(list.Get(int(i)));
        if (!item.is_object() || !item.contains("type") || !item["type"].is_string()) {
            warning(DiagnosticCode::GltfBadExtras,
                    what + "[" + std::to_string(i) + "] needs a string \"type\"");
            continue;
        }
        BehaviourSpec spec{item["type"].get<std::string>(), item};
        spec.parameters.erase("type");
        node.behaviours.push_back(std::move(spec));
    }
}

// [SECTION] Lights and cameras
std::optional<Light> GltfReader::lightFor(const tinygltf::Node& gltf, int index) {
    auto ext = gltf.extensions.find("KHR_lights_punctual");
    if (ext == gltf.extensions.end()) return std::nullopt;
    const tinygltf::Value* ref = extra(ext->second, "light");
    int light = ref && ref->IsNumber() ? ref->GetNumberAsInt() : -1;
    if (light < 0 || size_t(light) >= mModel.lights.size()) {
        error(DiagnosticCode::GltfBadLight,
              "node " + std::to_string(index) + " uses a light that does not exist");
        return std::nullopt;
    }
    const tinygltf::Light& source = mModel.lights[size_t(light)];
    Light out;
    if (source.type == "directional")
        out.type = LightType::Directional;
    else if (source.type == "point")
        out.type = LightType::Point;
    else if (source.type == "spot")
        out.type = LightType::Spot;
    else {
        error(DiagnosticCode::GltfBadLight,
              "light " + std::to_string(light) + " has unknown type \"" + source.type + "\"");
        return std::nullopt;
    }
    if (source.color.size() == 3)
        out.color = toVec3(source.color);
    else if (!source.color.empty())
        error(DiagnosticCode::GltfBadLight,
              "light " + std::to_string(light) + ": color needs three numbers");
    out.intensity = float(source.intensity);
    out.range = float(source.range);
    out.innerConeAngle = float(source.spot.innerConeAngle);
    out.outerConeAngle = float(source.spot.outerConeAngle);
    validateLight(out, light);
    readLightExtras(source.extras, light, out);
    return out;
}

// Reports what KHR_lights_punctual forbids and repairs it, so the light still draws.
void GltfReader::validateLight(Light& light, int index) {
    std::string what = "light " + std::to_string(index);
    if (!(light.intensity >= 0.0f)) {
        error(DiagnosticCode::GltfBadLight, what + ": intensity must not be negative");
        light.intensity = 0.0f;
    }
    if (!(light.range >= 0.0f)) {
        error(DiagnosticCode::GltfBadLight, what + ": range must not be negative");
        light.range = 0.0f;
    }
    if (light.type != LightType::Spot) return;
    constexpr float kHalfPi = std::numbers::pi_v<float> / 2.0f;
    float inner = light.innerConeAngle, outer = light.outerConeAngle;
    if (!(inner >= 0.0f && inner < outer && outer <= kHalfPi + 1e-6f)) {
        error(DiagnosticCode::GltfBadLight,
              what + ": cone angles must satisfy 0 <= inner < outer <= pi/2 (inner " +
                  std::to_string(inner) + ", outer " + std::to_string(outer) + ")");
        light.outerConeAngle = std::clamp(std::isfinite(outer) ? outer : kHalfPi, 0.01f, kHalfPi);
        light.innerConeAngle =
            std::clamp(std::isfinite(inner) ? inner : 0.0f, 0.0f, light.outerConeAngle * 0.99f);
    }
}

void GltfReader::readLightExtras(const tinygltf::Value& extras, int index, Light& light) {
    std::string what = "light " + std::to_string(index) + ": extras.";
    if (const tinygltf::Value* v = extra(extras, "castShadows")) {
        if (v->IsBool())
            light.castShadows = v->Get<bool>();
        else
            warning(DiagnosticCode::GltfBadExtras, what + "castShadows must be a boolean");
    }
    if (const tinygltf::Value* v = extra(extras, "shadowResolution")) {
        double r = v->IsNumber() ? v->GetNumberAsDouble() : 0.0;
        if (r >= 1.0 && r <= 16384.0 && r == std::floor(r))
            light.shadowResolution = int(r);
        else
            warning(DiagnosticCode::GltfBadExtras,
                    what + "shadowResolution must be a whole number from 1 to 16384");
    }
    if (const tinygltf::Value* v = extra(extras, "shadowBias")) {
        if (v->IsNumber())
            light.shadowBias = float(v->GetNumberAsDouble());
        else
            warning(DiagnosticCode::GltfBadExtras, what + "shadowBias must be a number");
    }
}

std::optional<Camera> GltfReader::cameraFor(int index, int nodeIndex) {
    if (index < 0 || size_t(index) >= mModel.cameras.size()) {
        error(DiagnosticCode::GltfBadNode, "node " + std::to_string(nodeIndex) + " uses camera " +
                                               std::to_string(index) + ", which does not exist");
        return std::nullopt;
    }
    const tinygltf::Camera& gltf = mModel.cameras[size_t(index)];
    Camera camera;
    camera.perspective = gltf.type != "orthographic";
    if (camera.perspective) {
        const auto& p = gltf.perspective;
        if (p.yfov > 0.0) camera.yfov = float(p.yfov);
        camera.aspectRatio = float(std::max(p.aspectRatio, 0.0));
        if (p.znear > 0.0) camera.znear = float(p.znear);
        camera.zfar = p.zfar > p.znear ? float(p.zfar) : 0.0f;
    } else {
        const auto& o = gltf.orthographic;
        camera.xmag = float(o.xmag);
        camera.ymag = float(o.ymag);
        camera.znear = float(o.znear);
        camera.zfar = float(o.zfar);
    }
    return camera;
}

// [SECTION] Scene
void GltfReader::readAmbient(Scene& scene) {
    std::vector<const tinygltf::Value*> holders;
    int index = std::max(mModel.defaultScene, 0);
    if (size_t(index) < mModel.scenes.size()) holders.push_back(&mModel.scenes[index].extras);
    holders.push_back(&mModel.asset.extras);
    holders.push_back(&mModel.extras);
    for (const tinygltf::Value* holder : holders) {
        const tinygltf::Value* ambient = extra(*holder, "ambient");
        if (!ambient) continue;
        bool ok = ambient->IsArray() && ambient->ArrayLen() == 3;
        for (int i = 0; ok && i < 3; ++i) ok = ambient->Get(i).IsNumber();
        if (!ok) {
            warning(DiagnosticCode::GltfBadExtras, "extras.ambient must be [r, g, b]");
            continue;
        }
        for (int i = 0; i < 3; ++i) scene.ambient[i] = float(ambient->Get(i).GetNumberAsDouble());
        return;
    }
}

std::unique_ptr<Scene> GltfReader::read() {
    auto scene = std::make_unique<Scene>();
    scene->path = mPath;
    readHierarchy(*scene, sceneRoots());
    readAmbient(*scene);
    limitShadows(*scene);
    return scene;
}

// Lights past the scene's shadow-map budget, in node order, draw without shadows (the
// renderer keeps the budget; the file keeps what it says).
void GltfReader::limitShadows(const Scene& scene) {
    size_t bytes = 0;
    for (const Node& node : scene.nodes) {
        if (!node.light || !node.light->castShadows) continue;
        size_t need = shadowMapBytes(*node.light);
        if (bytes + need <= limits::kShadowMapBytes) {
            bytes += need;
            continue;
        }
        warning(DiagnosticCode::LimitShadowLights,
                "light '" + node.name + "': its shadow map would pass the scene's " +
                    std::to_string(limits::kShadowMapBytes >> 20) +
                    " MiB of shadow maps; it draws without shadows");
    }
}

}  // namespace loom::gltf
