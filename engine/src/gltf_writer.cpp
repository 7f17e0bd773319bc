// Saving a scene back to glTF: the source file's JSON, updated with what the editor can
// change (names, transforms, lights, shadow flags, material assignments), written
// atomically. Meshes, buffers and images are referenced, not rewritten.
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/scene.h"

namespace loom {

namespace fs = std::filesystem;
using Json = nlohmann::json;

namespace {

void fail(std::vector<Diagnostic>& problems, DiagnosticCode code, const std::string& path,
          const std::string& message) {
    problems.push_back(makeDiagnostic(code, Severity::Error, path, "", 0, 0, message));
}

void writeTransform(Json& node, const Transform& t) {
    node.erase("matrix");
    node["translation"] = {t.translation.x, t.translation.y, t.translation.z};
    node["rotation"] = {t.rotation.x, t.rotation.y, t.rotation.z, t.rotation.w};
    node["scale"] = {t.scale.x, t.scale.y, t.scale.z};
}

void writeLight(Json& light, const Light& l) {
    static const char* kType[] = {"directional", "point", "spot"};
    light["type"] = kType[int(l.type)];
    light["color"] = {l.color.r, l.color.g, l.color.b};
    light["intensity"] = l.intensity;
    if (l.range > 0.0f)
        light["range"] = l.range;
    else
        light.erase("range");
    if (l.type == LightType::Spot)
        light["spot"] = {{"innerConeAngle", l.innerConeAngle},
                         {"outerConeAngle", l.outerConeAngle}};
    else
        light.erase("spot");
    Json& extras = light["extras"];
    if (!extras.is_object()) extras = Json::object();
    extras["castShadows"] = l.castShadows;
    extras["shadowResolution"] = l.shadowResolution;
    extras["shadowBias"] = l.shadowBias;
}

// The `.mat` a primitive uses, written as the glTF material's `extras.material`.
void writeMaterial(Json& root, Json& primitive, const Material& material, const fs::path& dir) {
    if (material.path.empty() || fs::path(material.path).extension() != ".mat") return;
    std::string relative = fs::relative(material.path, dir).generic_string();
    Json& materials = root["materials"];
    if (!materials.is_array()) materials = Json::array();
    int index = primitive.value("material", -1);
    if (index < 0 || size_t(index) >= materials.size()) {
        index = int(materials.size());
        materials.push_back({{"name", material.name}});
        primitive["material"] = index;
    }
    Json& extras = materials[size_t(index)]["extras"];
    if (!extras.is_object()) extras = Json::object();
    extras["material"] = relative;
}

void writeNode(Json& root, Json& node, const Node& n, const fs::path& dir) {
    node["name"] = n.name;
    writeTransform(node, n.local);
    if (!n.renderers.empty()) {
        Json& extras = node["extras"];
        if (!extras.is_object()) extras = Json::object();
        extras["castShadows"] = n.renderers.front().castShadows;
        extras["receiveShadows"] = n.renderers.front().receiveShadows;
        int mesh = node.value("mesh", -1);
        if (mesh >= 0 && root.contains("meshes") && size_t(mesh) < root["meshes"].size()) {
            Json& primitives = root["meshes"][size_t(mesh)]["primitives"];
            for (const MeshRenderer& r : n.renderers)
                if (r.material && r.sourcePrimitive >= 0 &&
                    size_t(r.sourcePrimitive) < primitives.size())
                    writeMaterial(root, primitives[size_t(r.sourcePrimitive)], *r.material, dir);
        }
    }
    if (n.light) {
        auto& ext = node["extensions"]["KHR_lights_punctual"];
        int index = ext.is_object() ? ext.value("light", -1) : -1;
        Json& lights = root["extensions"]["KHR_lights_punctual"]["lights"];
        if (index >= 0 && lights.is_array() && size_t(index) < lights.size())
            writeLight(lights[size_t(index)], *n.light);
    }
}

// Relative URIs of buffers and images are relative to the file: rebase them when saving
// somewhere else.
void rebaseUris(Json& root, const fs::path& from, const fs::path& to) {
    if (from == to) return;
    for (const char* key : {"buffers", "images"}) {
        if (!root.contains(key) || !root[key].is_array()) continue;
        for (Json& item : root[key]) {
            if (!item.contains("uri") || !item["uri"].is_string()) continue;
            std::string uri = item["uri"];
            if (uri.rfind("data:", 0) == 0 || uri.find("://") != std::string::npos) continue;
            item["uri"] = fs::relative(from / uri, to).generic_string();
        }
    }
}

}  // namespace

static bool writeScene(const Scene& scene, const std::string& path,
                       std::vector<Diagnostic>& problems) {
    if (fs::path(scene.path).extension() != ".gltf" || fs::path(path).extension() != ".gltf") {
        fail(problems, DiagnosticCode::GltfUnsupported, path,
             "scenes are saved from and to .gltf files (this one came from '" + scene.path + "')");
        return false;
    }
    std::ifstream in(scene.path, std::ios::binary);
    Json root = Json::parse(in, nullptr, false);
    if (root.is_discarded() || !root.is_object() || !root.contains("nodes")) {
        fail(problems, DiagnosticCode::GltfParse, scene.path, "cannot re-read the scene's source");
        return false;
    }
    fs::path sourceDir = fs::absolute(scene.path).parent_path();
    fs::path targetDir = fs::absolute(path).parent_path();
    Json& nodes = root["nodes"];
    for (const Node& n : scene.nodes)
        if (n.sourceIndex >= 0 && size_t(n.sourceIndex) < nodes.size())
            writeNode(root, nodes[size_t(n.sourceIndex)], n, targetDir);
    Json& extras = root["scenes"][size_t(root.value("scene", 0))]["extras"];
    if (!extras.is_object()) extras = Json::object();
    extras["ambient"] = {scene.ambient.r, scene.ambient.g, scene.ambient.b};
    rebaseUris(root, sourceDir.lexically_normal(), targetDir.lexically_normal());

    std::string text = root.dump(2) + '\n';
    fs::path temporary = fs::path(path).concat(".saving");
    {
        std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
        out << text;
        if (!out.flush()) {
            fail(problems, DiagnosticCode::FileUnreadable, path, "cannot write the scene");
            return false;
        }
    }
    std::error_code ec;
    fs::rename(temporary, path, ec);
    if (ec) fail(problems, DiagnosticCode::FileUnreadable, path, "cannot replace: " + ec.message());
    return !ec;
}

// A source whose JSON has other types where a scene has its nodes, meshes and lights (or a
// name that is not UTF-8) is not saved over: nlohmann's exceptions become a problem.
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
