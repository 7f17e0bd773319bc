// The values a save writes into a node and a light (gltf_save.h): each number the source
// holds stays as it is written while the scene's value is still what the loader made of it;
// a key the source lacks is added only when the scene's value is not what its absence means.
#include <algorithm>
#include <cctype>
#include <cstring>
#include <tuple>

#include "gltf_save.h"
#include "gltf_transform.h"

namespace loom::gltfsave {

using gltfjson::floatNumber;
using gltfjson::indexValue;

// [SECTION] Editing JSON the way the source wrote it
// One order for every kind of object, each kind's keys in make_scenes.py's order: a node's
// name, translation, rotation, scale, extras, mesh, camera, extensions, children; a PBR
// stand-in's (gltf_standin_writer.cpp) base colour factor and texture, metallic, roughness; the
// root's asset, scene, scenes, nodes, meshes, ... buffers, extensions, extensionsUsed, cameras; a
// light's name, type, color, intensity, range, spot, extras. A key not listed goes last.
namespace {

// clang-format off
const std::vector<std::string> kKeyOrder = {
    "asset", "scene", "scenes", "name", "type", "color", "intensity", "range", "spot",
    "translation", "rotation", "scale", "matrix", "pbrMetallicRoughness",
    "baseColorFactor", "baseColorTexture", "metallicFactor", "roughnessFactor",
    "nodes", "meshes", "materials", "accessors", "bufferViews", "buffers",
    "extras", "mesh", "camera", "skin", "extensions", "extensionsUsed", "cameras", "children"};
// clang-format on

}  // namespace

const Json* member(const Json& object, const std::string& key) {
    if (!object.is_object()) return nullptr;
    auto it = object.find(key);
    return it == object.end() ? nullptr : &*it;
}

Json& slot(Json& object, const std::string& key) {
    if (object.is_null()) object = Json::object();
    if (!object.is_object() || object.contains(key)) return object[key];  // a non-object throws
    auto rank = [](const std::string& k) {
        return size_t(std::find(kKeyOrder.begin(), kKeyOrder.end(), k) - kKeyOrder.begin());
    };
    size_t mine = rank(key);
    Json rebuilt = Json::object();
    for (auto& [k, v] : object.items()) {
        if (!rebuilt.contains(key) && mine < kKeyOrder.size() && rank(k) > mine &&
            rank(k) < kKeyOrder.size())
            rebuilt[key] = nullptr;
        rebuilt[k] = std::move(v);
    }
    object = std::move(rebuilt);
    return object[key];
}

Json& extrasOf(Json& object) {
    Json& extras = slot(object, "extras");
    if (!extras.is_object()) extras = Json::object();
    return extras;
}

std::string uriOf(const std::string& path) {
    static const char* kHex = "0123456789ABCDEF";
    std::string uri;
    for (unsigned char c : path)
        if (std::isalnum(c) || std::strchr("-._~/", c))
            uri += char(c);
        else
            uri += {'%', kHex[c >> 4], kHex[c & 15]};
    return uri;
}

namespace {

float floatOf(const Json& object, const std::string& key, float fallback) {
    const Json* value = member(object, key);
    std::optional<double> v = value ? gltfjson::numberValue(*value) : std::nullopt;
    return v ? float(*v) : fallback;
}

bool boolOf(const Json* object, const std::string& key, bool fallback) {
    const Json* value = object ? member(*object, key) : nullptr;
    return value && value->is_boolean() ? value->get<bool>() : fallback;
}

void writeFloat(Json& object, const std::string& key, float now, float loaded) {
    if (now != loaded) slot(object, key) = floatNumber(now);
}

std::vector<float> components(glm::quat q) {
    return {q.x, q.y, q.z, q.w};  // glTF's order
}

// What the loader made of the node's transform, for a node that has translation, rotation and
// scale (or none of them).
Transform loadedTransform(const Json& node) {
    Transform t;
    if (auto v = floatsOf(member(node, "translation"), 3))
        t.translation = {(*v)[0], (*v)[1], (*v)[2]};
    if (auto v = floatsOf(member(node, "scale"), 3)) t.scale = {(*v)[0], (*v)[1], (*v)[2]};
    const Json* r = member(node, "rotation");
    if (floatsOf(r, 4)) {
        auto at = [&](size_t i) { return *gltfjson::numberValue((*r)[i]); };
        t.rotation = gltfRotation(at(0), at(1), at(2), at(3));
    }
    return t;
}

bool sameTransform(const Transform& a, const Transform& b) {
    return a.translation == b.translation && a.rotation == b.rotation && a.scale == b.scale;
}

const char* lightType(LightType type) {
    static const char* kType[] = {"directional", "point", "spot"};
    return kType[int(type)];
}

}  // namespace

// `count` numbers as the loader reads them (float32), or nullopt when `array` is not that.
std::optional<std::vector<float>> floatsOf(const Json* array, size_t count) {
    if (!array || !array->is_array() || array->size() != count) return std::nullopt;
    std::vector<float> out;
    for (const Json& item : *array) {
        std::optional<double> v = gltfjson::numberValue(item);
        if (!v) return std::nullopt;
        out.push_back(float(*v));
    }
    return out;
}

// `object[key]` made `now`, where the loader read `loaded`: a number the source holds stays
// as it is written while its value is still the scene's, and an unchanged array the source
// lacks is not added.
void writeFloats(Json& object, const std::string& key, const std::vector<float>& now,
                 const std::vector<float>& loaded) {
    if (now == loaded) return;
    bool fresh = !floatsOf(member(object, key), now.size());
    Json& array = slot(object, key);
    if (fresh) array = Json::array();
    for (size_t i = 0; i < now.size(); ++i)
        if (fresh)
            array.push_back(floatNumber(now[i]));
        else if (now[i] != loaded[i])
            array[i] = floatNumber(now[i]);
}

std::vector<float> components(glm::vec3 v) {
    return {v.x, v.y, v.z};
}

void writeTransform(Json& node, const Transform& now) {
    if (const Json* m = member(node, "matrix"); floatsOf(m, 16)) {
        double values[16];
        for (size_t i = 0; i < 16; ++i) values[i] = *gltfjson::numberValue((*m)[i]);
        if (sameTransform(decomposeGltfMatrix(values), now)) return;
        for (const char* key : {"matrix", "translation", "rotation", "scale"}) node.erase(key);
    }
    Transform loaded = loadedTransform(node);
    writeFloats(node, "translation", components(now.translation), components(loaded.translation));
    writeFloats(node, "rotation", components(now.rotation), components(loaded.rotation));
    writeFloats(node, "scale", components(now.scale), components(loaded.scale));
}

// The node extras the loader reads into every renderer. Renderers that disagree (a node that
// draws several materials, one of which casts no shadows: what a tool that merged nodes leaves)
// are said by their glTF materials' castShadows (writeMaterialShadowFlags), not the node's.
void writeShadowFlags(Json& node, const Node& n) {
    if (n.renderers.empty()) return;
    auto agree = [&](bool MeshRenderer::*flag) {
        for (const MeshRenderer& r : n.renderers)
            if (r.*flag != n.renderers.front().*flag) return false;
        return true;
    };
    const MeshRenderer& first = n.renderers.front();
    for (auto [key, now, same] :
         {std::tuple{"castShadows", first.castShadows, agree(&MeshRenderer::castShadows)},
          std::tuple{"receiveShadows", first.receiveShadows,
                     agree(&MeshRenderer::receiveShadows)}}) {
        if (!same) {
            if (node.contains("extras") && node["extras"].is_object()) {
                node["extras"].erase(key);
                if (node["extras"].empty()) node.erase("extras");
            }
        } else if (now != boolOf(member(node, "extras"), key, true)) {
            extrasOf(node)[key] = now;
        }
    }
}

// A KHR_lights_punctual light made `now`, where the loader read it (tinygltf's defaults for
// what the light lacks, Loom's for its extras).
void writeLight(Json& light, const Light& now) {
    const Json* type = member(light, "type");
    if (!type || !type->is_string() || type->get<std::string>() != lightType(now.type))
        slot(light, "type") = lightType(now.type);
    auto color = floatsOf(member(light, "color"), 3);
    writeFloats(light, "color", components(now.color),
                color ? *color : std::vector<float>{1, 1, 1});
    writeFloat(light, "intensity", now.intensity, floatOf(light, "intensity", 1.0f));
    if (now.range != floatOf(light, "range", 0.0f)) {
        if (now.range > 0.0f)
            slot(light, "range") = floatNumber(now.range);
        else
            light.erase("range");  // 0: infinite, which glTF says by leaving it out
    }
    if (now.type != LightType::Spot) {
        light.erase("spot");
    } else {
        const Json* spot = member(light, "spot");
        float inner = spot ? floatOf(*spot, "innerConeAngle", 0.0f) : 0.0f;
        float outer = spot ? floatOf(*spot, "outerConeAngle", 0.7853981634f) : 0.7853981634f;
        if (now.innerConeAngle != inner || now.outerConeAngle != outer) {
            Json& cone = slot(light, "spot");
            if (!cone.is_object()) cone = Json::object();
            writeFloat(cone, "innerConeAngle", now.innerConeAngle, inner);
            writeFloat(cone, "outerConeAngle", now.outerConeAngle, outer);
        }
    }
    const Json* extras = member(light, "extras");
    if (now.castShadows != boolOf(extras, "castShadows", true))
        extrasOf(light)["castShadows"] = now.castShadows;
    const Json* resolution = extras ? member(*extras, "shadowResolution") : nullptr;
    long long loadedResolution = resolution ? indexValue(*resolution) : -1;
    if (loadedResolution < 1 || loadedResolution > 16384) loadedResolution = 1024;
    if (now.shadowResolution != loadedResolution)
        extrasOf(light)["shadowResolution"] = now.shadowResolution;
    float bias = extras ? floatOf(*extras, "shadowBias", 1.0f) : 1.0f;
    if (now.shadowBias != bias) extrasOf(light)["shadowBias"] = floatNumber(now.shadowBias);
}

// What the loader made of a glTF camera (its defaults, and tinygltf's, for what it lacks).
Camera loadedCamera(const Json& camera) {
    Camera c;
    const Json* type = member(camera, "type");
    c.perspective = !(type && type->is_string() && type->get<std::string>() == "orthographic");
    const Json* values = member(camera, c.perspective ? "perspective" : "orthographic");
    Json none = Json::object();
    const Json& v = values && values->is_object() ? *values : none;
    if (c.perspective) {
        float yfov = floatOf(v, "yfov", 0.0f), znear = floatOf(v, "znear", 0.0f);
        float zfar = floatOf(v, "zfar", 0.0f);
        if (yfov > 0.0f) c.yfov = yfov;
        c.aspectRatio = std::max(floatOf(v, "aspectRatio", 0.0f), 0.0f);
        if (znear > 0.0f) c.znear = znear;
        c.zfar = zfar > znear ? zfar : 0.0f;
    } else {
        c.xmag = floatOf(v, "xmag", 0.0f);
        c.ymag = floatOf(v, "ymag", 0.0f);
        c.znear = floatOf(v, "znear", 0.0f);
        c.zfar = floatOf(v, "zfar", 0.0f);
    }
    return c;
}

void writeCamera(Json& camera, const Camera& now) {
    Camera loaded = loadedCamera(camera);
    if (loaded == now) return;
    const char* kind = now.perspective ? "perspective" : "orthographic";
    if (loaded.perspective != now.perspective) {  // another kind: its values anew
        camera.erase(loaded.perspective ? "perspective" : "orthographic");
        slot(camera, "type") = kind;
        loaded = Camera{now.perspective, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f};
    }
    Json& v = slot(camera, kind);
    if (!v.is_object()) v = Json::object();
    writeFloat(v, "znear", now.znear, loaded.znear);
    if (!now.perspective) {
        writeFloat(v, "xmag", now.xmag, loaded.xmag);
        writeFloat(v, "ymag", now.ymag, loaded.ymag);
        writeFloat(v, "zfar", now.zfar, loaded.zfar);
        return;
    }
    writeFloat(v, "yfov", now.yfov, loaded.yfov);
    // 0 is glTF's leaving them out: an infinite far plane, the viewport's aspect.
    for (auto [key, value, before] :
         {std::tuple{"zfar", now.zfar, loaded.zfar},
          std::tuple{"aspectRatio", now.aspectRatio, loaded.aspectRatio}})
        if (value <= 0.0f)
            v.erase(key);
        else
            writeFloat(v, key, value, before);
}

// `value` with its number texts as plain numbers, as the loader sees it.
static nlohmann::json plainJson(const Json& value) {
    if (value.is_binary()) return *gltfjson::numberValue(value);
    if (value.is_array()) {
        nlohmann::json array = nlohmann::json::array();
        for (const Json& item : value) array.push_back(plainJson(item));
        return array;
    }
    if (value.is_object()) {
        nlohmann::json object = nlohmann::json::object();
        for (const auto& [key, item] : value.items()) object[key] = plainJson(item);
        return object;
    }
    return nlohmann::json::parse(value.dump());
}

// What the loader made of a node's `extras.behaviours` (items without a string type skipped).
std::vector<BehaviourSpec> loadedBehaviours(const Json& node) {
    std::vector<BehaviourSpec> specs;
    const Json* extras = member(node, "extras");
    const Json* list = extras ? member(*extras, "behaviours") : nullptr;
    if (!list || !list->is_array()) return specs;
    for (const Json& item : *list) {
        const Json* type = member(item, "type");
        if (!item.is_object() || !type || !type->is_string()) continue;
        BehaviourSpec spec{type->get<std::string>(), plainJson(item)};
        spec.parameters.erase("type");
        specs.push_back(std::move(spec));
    }
    return specs;
}

void writeBehaviours(Json& node, const std::vector<BehaviourSpec>& now) {
    if (now.empty()) {
        if (!member(node, "extras")) return;
        node["extras"].erase("behaviours");
        if (node["extras"].empty()) node.erase("extras");
        return;
    }
    Json& list = extrasOf(node)["behaviours"] = Json::array();
    for (const BehaviourSpec& spec : now) {
        Json item = {{"type", spec.type}};
        if (spec.parameters.is_object())
            for (const auto& [key, value] : spec.parameters.items()) item[key] = Json(value);
        list.push_back(std::move(item));
    }
}

Json cameraEntry(const Node& n) {
    const Camera& c = *n.camera;
    Json camera = {{"name", n.name}, {"type", c.perspective ? "perspective" : "orthographic"}};
    Json& p = camera[c.perspective ? "perspective" : "orthographic"];
    if (c.perspective) {
        p = {{"yfov", floatNumber(c.yfov)}, {"znear", floatNumber(c.znear)}};
        if (c.zfar > c.znear) p["zfar"] = floatNumber(c.zfar);
        if (c.aspectRatio > 0.0f) p["aspectRatio"] = floatNumber(c.aspectRatio);
    } else {
        p = {{"xmag", floatNumber(c.xmag)},
             {"ymag", floatNumber(c.ymag)},
             {"znear", floatNumber(c.znear)},
             {"zfar", floatNumber(c.zfar)}};
    }
    return camera;
}

}  // namespace loom::gltfsave
