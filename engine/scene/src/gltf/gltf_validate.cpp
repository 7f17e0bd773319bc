// glTF validation in the Khronos validator's classes (docs/gltf.md): the raw JSON against a
// table of the glTF 2.0 schema (types, required properties, enums, ranges, references), a few
// rules across objects (the scene, texture coordinates, min/max, extensions, versions), and
// the accessor data as tinygltf read it (non-finite values, min/max, unit vectors).
// Every access to the JSON is checked first (is_xxx, find): nothing here throws on content.
#include "gltf/gltf_validate.h"

#include "gltf/gltf_accessor.h"

#include <tiny_gltf.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <set>
#include <string_view>

namespace loom {
namespace {

using Json = nlohmann::json;
constexpr double kInf = std::numeric_limits<double>::infinity();

// [SECTION] The schema
// A table of what glTF 2.0 allows where (the parts of its JSON schema an engine cares
// about); properties it does not name are let be, extensions other than
// KHR_lights_punctual too.
enum class Type { Boolean, Integer, Number, String, Object, Array };

struct Field;
struct Rule {
    Type type = Type::Object;
    std::string_view target;  // Integer: an index into this array
    DiagnosticCode badIndex = DiagnosticCode::GltfReference;
    std::vector<Field> fields;               // Object: its properties
    std::shared_ptr<const Rule> element;     // Array: each element; Object: each value
    size_t minItems = 0;                     // Array, Object with `element`
    size_t length = 0;                       // Array: exactly this many (0: any)
    std::vector<int> codes;                  // Integer: the values allowed (empty: any)
    std::vector<std::string_view> names;     // String: the values allowed (empty: any)
    double minimum = -kInf, maximum = kInf;  // Integer, Number
    bool aboveMinimum = false;               // the minimum itself is not allowed
    int multipleOf = 0;                      // Integer
    bool ignored = false;                    // Loom never reads it: its problems are warnings
};

struct Field {
    std::string_view name;
    Rule rule;
    bool required = false;
};

Rule boolean() {
    return {.type = Type::Boolean};
}
Rule string() {
    return {.type = Type::String};
}
Rule names(std::vector<std::string_view> allowed) {
    return {.type = Type::String, .names = std::move(allowed)};
}
Rule integer(double minimum = -kInf, double maximum = kInf) {
    return {.type = Type::Integer, .minimum = minimum, .maximum = maximum};
}
Rule codes(std::vector<int> allowed) {
    return {.type = Type::Integer, .codes = std::move(allowed)};
}
Rule number(double minimum = -kInf, double maximum = kInf) {
    return {.type = Type::Number, .minimum = minimum, .maximum = maximum};
}
Rule positive() {
    return {.type = Type::Number, .minimum = 0, .aboveMinimum = true};
}
Rule index(std::string_view target, DiagnosticCode bad = DiagnosticCode::GltfReference) {
    return {.type = Type::Integer, .target = target, .badIndex = bad, .minimum = 0};
}
Rule object(std::vector<Field> fields) {
    return {.type = Type::Object, .fields = std::move(fields)};
}
Rule arrayOf(Rule element, size_t length = 0) {
    return {.type = Type::Array,
            .element = std::make_shared<const Rule>(std::move(element)),
            .minItems = 1,
            .length = length};
}
Rule numbers(size_t length, double minimum = -kInf, double maximum = kInf) {
    return arrayOf(number(minimum, maximum), length);
}
// An object whose every value follows `element` (mesh attributes).
Rule mapOf(Rule element) {
    return {.type = Type::Object,
            .element = std::make_shared<const Rule>(std::move(element)),
            .minItems = 1};
}
Rule ignored(Rule rule) {
    rule.ignored = true;
    return rule;
}

Rule textureInfo(std::vector<Field> more = {}) {
    std::vector<Field> fields{{"index", index("/textures"), true}, {"texCoord", integer(0)}};
    fields.insert(fields.end(), more.begin(), more.end());
    return object(std::move(fields));
}

Rule materialRule() {
    Rule pbr = object({{"baseColorFactor", numbers(4, 0, 1)},
                       {"baseColorTexture", textureInfo()},
                       {"metallicFactor", ignored(number(0, 1))},
                       {"roughnessFactor", number(0, 1)},
                       {"metallicRoughnessTexture", ignored(textureInfo())}});
    return object({{"name", string()},
                   {"pbrMetallicRoughness", pbr},
                   {"normalTexture", textureInfo({{"scale", number()}})},
                   {"occlusionTexture", ignored(textureInfo({{"strength", number(0, 1)}}))},
                   {"emissiveTexture", ignored(textureInfo())},
                   {"emissiveFactor", numbers(3, 0, 1)},
                   {"alphaMode", names({"OPAQUE", "MASK", "BLEND"})},
                   {"alphaCutoff", ignored(number(0))},
                   {"doubleSided", ignored(boolean())}});
}

Rule accessorRule() {
    Rule sparse = object(
        {{"count", integer(1), true},
         {"indices",
          object({{"bufferView", index("/bufferViews"), true},
                  {"byteOffset", integer(0)},
                  {"componentType",
                   codes({gltf::kIndexComponentTypes.begin(), gltf::kIndexComponentTypes.end()}),
                   true}}),
          true},
         {"values",
          object({{"bufferView", index("/bufferViews"), true}, {"byteOffset", integer(0)}}),
          true}});
    return object(
        {{"name", string()},
         {"bufferView", index("/bufferViews")},
         {"byteOffset", integer(0)},
         {"componentType", codes({gltf::kComponentTypes.begin(), gltf::kComponentTypes.end()}),
          true},
         {"normalized", boolean()},
         {"count", integer(1), true},
         {"type", names({"SCALAR", "VEC2", "VEC3", "VEC4", "MAT2", "MAT3", "MAT4"}), true},
         {"max", arrayOf(number())},
         {"min", arrayOf(number())},
         {"sparse", sparse}});
}

Rule bufferViewRule() {
    Rule stride = integer(4, 252);
    stride.multipleOf = 4;
    return object({{"name", string()},
                   {"buffer", index("/buffers"), true},
                   {"byteOffset", integer(0)},
                   {"byteLength", integer(1), true},
                   {"byteStride", stride},
                   {"target", ignored(codes({34962, 34963}))}});
}

Rule nodeRule() {
    Rule light = object({{"light", index("/extensions/KHR_lights_punctual/lights"), true}});
    return object({{"name", string()},
                   {"camera", index("/cameras")},
                   {"children", arrayOf(index("/nodes"))},
                   {"skin", ignored(index("/skins"))},
                   {"matrix", numbers(16)},
                   {"mesh", index("/meshes")},
                   {"rotation", numbers(4, -1, 1)},
                   {"scale", numbers(3)},
                   {"translation", numbers(3)},
                   {"weights", ignored(arrayOf(number()))},
                   {"extensions", object({{"KHR_lights_punctual", light}})}});
}

Rule meshRule() {
    Rule primitive = object({{"attributes", mapOf(index("/accessors")), true},
                             {"indices", index("/accessors")},
                             {"material", index("/materials")},
                             {"mode", codes({0, 1, 2, 3, 4, 5, 6})},
                             {"targets", ignored(arrayOf(mapOf(index("/accessors"))))}});
    return object({{"name", string()},
                   {"primitives", arrayOf(primitive), true},
                   {"weights", ignored(arrayOf(number()))}});
}

Rule cameraRule() {
    Rule perspective = object({{"aspectRatio", positive()},
                               {"yfov", positive(), true},
                               {"zfar", positive()},
                               {"znear", positive(), true}});
    Rule orthographic = object({{"xmag", number(), true},
                                {"ymag", number(), true},
                                {"zfar", positive(), true},
                                {"znear", number(0), true}});
    return object({{"name", string()},
                   {"type", names({"perspective", "orthographic"}), true},
                   {"perspective", perspective},
                   {"orthographic", orthographic}});
}

Rule textureRule() {
    return object({{"name", string()},
                   {"sampler", ignored(index("/samplers"))},
                   {"source", index("/images")}});
}

Rule imageRule() {
    return object({{"name", string()},
                   {"uri", string()},
                   {"mimeType", ignored(names({"image/jpeg", "image/png"}))},
                   {"bufferView", index("/bufferViews")}});
}

Rule samplerRule() {
    std::vector<int> wraps{33071, 33648, 10497};
    return object({{"name", string()},
                   {"magFilter", codes({9728, 9729})},
                   {"minFilter", codes({9728, 9729, 9984, 9985, 9986, 9987})},
                   {"wrapS", codes(wraps)},
                   {"wrapT", codes(wraps)}});
}

Rule skinRule() {
    return object({{"name", string()},
                   {"inverseBindMatrices", index("/accessors")},
                   {"skeleton", index("/nodes")},
                   {"joints", arrayOf(index("/nodes")), true}});
}

Rule animationRule() {
    // A channel's sampler indexes its own animation's samplers: only its type is checked.
    Rule target = object({{"node", index("/nodes")},
                          {"path", names({"translation", "rotation", "scale", "weights"}), true}});
    Rule channel = object({{"sampler", integer(0), true}, {"target", target, true}});
    Rule sampler = object({{"input", index("/accessors"), true},
                           {"interpolation", names({"LINEAR", "STEP", "CUBICSPLINE"})},
                           {"output", index("/accessors"), true}});
    return object({{"name", string()},
                   {"channels", arrayOf(channel), true},
                   {"samplers", arrayOf(sampler), true}});
}

Rule lightRule() {
    constexpr double kHalfPi = std::numbers::pi / 2;
    return object({{"name", string()},
                   {"type", names({"directional", "point", "spot"}), true},
                   {"color", numbers(3, 0, 1)},
                   {"intensity", number(0)},
                   {"range", positive()},
                   {"spot", object({{"innerConeAngle", number(0, kHalfPi)},
                                    {"outerConeAngle", number(0, kHalfPi)}})}});
}

const Rule& documentRule() {
    static const Rule rule = object(
        {{"asset",
          object({{"version", string(), true},
                  {"minVersion", string()},
                  {"generator", string()},
                  {"copyright", string()}}),
          true},
         {"scene", index("/scenes", DiagnosticCode::GltfScene)},
         {"scenes", arrayOf(object({{"name", string()}, {"nodes", arrayOf(index("/nodes"))}}))},
         {"nodes", arrayOf(nodeRule())},
         {"meshes", arrayOf(meshRule())},
         {"accessors", arrayOf(accessorRule())},
         {"bufferViews", arrayOf(bufferViewRule())},
         {"buffers",
          arrayOf(
              object({{"name", string()}, {"uri", string()}, {"byteLength", integer(1), true}}))},
         {"materials", arrayOf(materialRule())},
         {"textures", arrayOf(textureRule())},
         {"images", arrayOf(imageRule())},
         {"samplers", ignored(arrayOf(samplerRule()))},
         {"cameras", arrayOf(cameraRule())},
         {"skins", ignored(arrayOf(skinRule()))},
         {"animations", ignored(arrayOf(animationRule()))},
         {"extensionsUsed", arrayOf(string())},
         {"extensionsRequired", arrayOf(string())},
         {"extensions",
          object({{"KHR_lights_punctual", object({{"lights", arrayOf(lightRule()), true}})}})}});
    return rule;
}

// [SECTION] JSON helpers
const Json* member(const Json& object, std::string_view key) {
    if (!object.is_object()) return nullptr;
    auto it = object.find(key);
    return it == object.end() ? nullptr : &*it;
}

const Json* arrayMember(const Json& object, std::string_view key) {
    const Json* value = member(object, key);
    return value && value->is_array() ? value : nullptr;
}

std::optional<int64_t> asInteger(const Json& value) {
    if (value.is_number_unsigned()) {
        uint64_t u = value.get<uint64_t>();
        return u > uint64_t(std::numeric_limits<int64_t>::max())
                   ? std::numeric_limits<int64_t>::max()
                   : int64_t(u);
    }
    if (value.is_number_integer()) return value.get<int64_t>();
    return std::nullopt;
}

std::optional<int64_t> integerMember(const Json& object, std::string_view key) {
    const Json* value = member(object, key);
    return value ? asInteger(*value) : std::nullopt;
}

std::optional<double> numberMember(const Json& object, std::string_view key) {
    const Json* value = member(object, key);
    if (!value || !value->is_number()) return std::nullopt;
    return value->get<double>();
}

// The value at a pointer made of plain keys and indices ("/extensions/KHR_lights_punctual").
const Json* at(const Json& document, std::string_view pointer) {
    const Json* value = &document;
    while (value && pointer.size() > 1) {
        size_t end = pointer.find('/', 1);
        std::string_view key = pointer.substr(1, end == std::string_view::npos ? end : end - 1);
        if (value->is_array()) {
            size_t i = 0;
            for (char c : key) i = i * 10 + size_t(c - '0');
            value = i < value->size() ? &(*value)[i] : nullptr;
        } else {
            value = member(*value, key);
        }
        pointer = end == std::string_view::npos ? std::string_view{} : pointer.substr(end);
    }
    return value;
}

std::string escapeKey(std::string_view key) {
    std::string out;
    for (char c : key) out += c == '~' ? "~0" : c == '/' ? "~1" : std::string(1, c);
    return out;
}

std::string typeName(const Json& value) {
    if (value.is_number_integer()) return "an integer";
    if (value.is_number()) return "a number";
    if (value.is_boolean()) return "a boolean";
    if (value.is_string()) return "a string";
    if (value.is_array()) return "an array";
    if (value.is_object()) return "an object";
    return "null";
}

std::string numberText(double value) {
    Json json = value;
    if (value == std::floor(value) && std::abs(value) < 1e15) json = int64_t(value);
    return json.dump();
}

// Components per element of an accessor type, 0 for an unknown type.
int componentsOfType(std::string_view type) {
    static const std::map<std::string_view, int> kComponents{
        {"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4},
        {"MAT2", 4},   {"MAT3", 9}, {"MAT4", 16}};
    auto it = kComponents.find(type);
    return it == kComponents.end() ? 0 : it->second;
}

int componentsOf(const Json& accessor) {
    const Json* type = member(accessor, "type");
    return type && type->is_string() ? componentsOfType(type->get_ref<const std::string&>()) : 0;
}

// [SECTION] What the loader reports itself
// The places where GltfReader, on the parts of the file it reads (the default scene's nodes,
// their meshes, lights, materials and the accessors they use), already reports a value's
// problem in its own words (gltf.bad_node, gltf.bad_mesh, ...): the validator says nothing
// there. It mirrors the loader's rules; tinygltf's reading of the JSON (an integer property of
// another type is absent, an array with one bad element is empty) is why they look at types.
// An accessor it does not mirror: it asks the loader's decoder (gltf_accessor.h), on
// tinygltf's model, what it refuses and where.
class LoaderChecks {
public:
    LoaderChecks(const Json& document, const tinygltf::Model& model);
    bool covers(const std::string& pointer) const { return mCovered.count(pointer) > 0; }

private:
    size_t count(std::string_view list) const;
    std::vector<int64_t> integers(const Json& object, std::string_view key) const;
    bool outOfRange(std::optional<int64_t> index, std::string_view list) const;
    void cover(const std::string& pointer) { mCovered.insert(pointer); }
    std::vector<int64_t> sceneRoots();
    void readNodes(std::vector<int64_t> pending);
    void readNode(int64_t index, std::vector<int64_t>& pending);
    void readTransform(const Json& node, const std::string& where);
    void readNodeLight(const Json& node, const std::string& where);
    void readLight(int64_t index);
    void readSpot(const Json& light, const std::string& where);
    void readMesh(int64_t index);
    void readPrimitive(const Json& primitive, const std::string& where);
    void readAccessor(int64_t index);
    void readMaterial(int64_t index);
    void readTexture(const Json& info, const std::string& where);

    const Json& mDocument;
    const tinygltf::Model& mModel;  // tinygltf's reading of mDocument
    std::set<std::string> mCovered;
    std::set<int64_t> mNodes, mMeshes, mAccessors, mMaterials, mLights;
};

LoaderChecks::LoaderChecks(const Json& document, const tinygltf::Model& model)
    : mDocument(document), mModel(model) {
    readNodes(sceneRoots());
}

size_t LoaderChecks::count(std::string_view list) const {
    const Json* array = at(mDocument, list);
    return array && array->is_array() ? array->size() : 0;
}

// An integer array as tinygltf reads it: empty unless every element is an integer.
std::vector<int64_t> LoaderChecks::integers(const Json& object, std::string_view key) const {
    std::vector<int64_t> out;
    const Json* array = arrayMember(object, key);
    for (size_t i = 0; array && i < array->size(); ++i) {
        std::optional<int64_t> v = asInteger((*array)[i]);
        if (!v) return {};
        out.push_back(*v);
    }
    return out;
}

bool LoaderChecks::outOfRange(std::optional<int64_t> index, std::string_view list) const {
    return index && (*index < 0 || uint64_t(*index) >= count(list));
}

std::vector<int64_t> LoaderChecks::sceneRoots() {
    if (count("/scenes") == 0) {  // every node that is nobody's child
        std::set<int64_t> children;
        for (size_t i = 0; i < count("/nodes"); ++i)
            for (int64_t child : integers(mDocument["nodes"][i], "children"))
                children.insert(child);
        std::vector<int64_t> roots;
        for (size_t i = 0; i < count("/nodes"); ++i)
            if (!children.count(int64_t(i))) roots.push_back(int64_t(i));
        return roots;
    }
    int64_t scene = std::max<int64_t>(integerMember(mDocument, "scene").value_or(-1), 0);
    if (uint64_t(scene) >= count("/scenes")) {
        cover("/scene");
        scene = 0;
    }
    std::string where = "/scenes/" + std::to_string(scene) + "/nodes/";
    std::vector<int64_t> roots = integers(mDocument["scenes"][size_t(scene)], "nodes");
    for (size_t i = 0; i < roots.size(); ++i)
        if (outOfRange(roots[i], "/nodes")) cover(where + std::to_string(i));
    return roots;
}

void LoaderChecks::readNodes(std::vector<int64_t> pending) {
    while (!pending.empty()) {
        int64_t index = pending.back();
        pending.pop_back();
        if (!outOfRange(index, "/nodes") && mNodes.insert(index).second) readNode(index, pending);
    }
}

void LoaderChecks::readNode(int64_t index, std::vector<int64_t>& pending) {
    const Json& node = mDocument["nodes"][size_t(index)];
    std::string where = "/nodes/" + std::to_string(index);
    std::vector<int64_t> children = integers(node, "children");
    for (size_t i = 0; i < children.size(); ++i) {
        if (outOfRange(children[i], "/nodes")) cover(where + "/children/" + std::to_string(i));
        pending.push_back(children[i]);
    }
    std::optional<int64_t> mesh = integerMember(node, "mesh");
    if (mesh && *mesh != -1 && outOfRange(mesh, "/meshes")) cover(where + "/mesh");
    if (mesh && !outOfRange(mesh, "/meshes")) readMesh(*mesh);
    std::optional<int64_t> camera = integerMember(node, "camera");
    if (camera && *camera != -1 && outOfRange(camera, "/cameras")) cover(where + "/camera");
    readTransform(node, where);
    readNodeLight(node, where);
}

// The loader reports a translation, rotation, scale or matrix of the wrong length.
void LoaderChecks::readTransform(const Json& node, const std::string& where) {
    auto length = [&](std::string_view key) {
        const Json* array = arrayMember(node, key);
        for (size_t i = 0; array && i < array->size(); ++i)
            if (!(*array)[i].is_number()) return size_t(0);
        return array ? array->size() : 0;
    };
    if (length("matrix") == 16) return;
    for (auto [key, size] : {std::pair<std::string_view, size_t>{"matrix", 16},
                             {"translation", 3},
                             {"rotation", 4},
                             {"scale", 3}})
        if (length(key) != 0 && length(key) != size) cover(where + "/" + std::string(key));
}

void LoaderChecks::readNodeLight(const Json& node, const std::string& where) {
    const Json* extensions = member(node, "extensions");
    const Json* ext = extensions ? member(*extensions, "KHR_lights_punctual") : nullptr;
    if (!ext) return;
    const Json* light = member(*ext, "light");
    std::optional<int64_t> index;
    if (light && light->is_number()) index = int64_t(light->get<double>());
    if (!index || outOfRange(index, "/extensions/KHR_lights_punctual/lights")) {
        cover(where + "/extensions/KHR_lights_punctual");
        cover(where + "/extensions/KHR_lights_punctual/light");
        return;
    }
    readLight(*index);
}

void LoaderChecks::readLight(int64_t index) {
    if (!mLights.insert(index).second) return;
    const Json& light =
        *at(mDocument, "/extensions/KHR_lights_punctual/lights/" + std::to_string(index));
    std::string where = "/extensions/KHR_lights_punctual/lights/" + std::to_string(index);
    const Json* type = member(light, "type");
    // Both arms string_view: with `: ""` the arms' common type is a temporary std::string.
    std::string_view name = type && type->is_string()
                                ? std::string_view(type->get_ref<const std::string&>())
                                : std::string_view();
    if (name != "directional" && name != "point" && name != "spot") return cover(where + "/type");
    const Json* color = arrayMember(light, "color");
    if (color && color->size() != 3) cover(where + "/color");
    for (std::string_view key : {"intensity", "range"})
        if (numberMember(light, key).value_or(0) < 0) cover(where + "/" + std::string(key));
    if (name == "spot") readSpot(light, where);
}

void LoaderChecks::readSpot(const Json& light, const std::string& where) {
    const Json* spot = member(light, "spot");
    double inner = spot ? numberMember(*spot, "innerConeAngle").value_or(0) : 0;
    double outer = spot ? numberMember(*spot, "outerConeAngle").value_or(std::numbers::pi / 4)
                        : std::numbers::pi / 4;
    if (inner >= 0 && inner < outer && outer <= std::numbers::pi / 2 + 1e-6) return;
    cover(where + "/spot/innerConeAngle");
    cover(where + "/spot/outerConeAngle");
}

void LoaderChecks::readMesh(int64_t index) {
    if (!mMeshes.insert(index).second) return;
    std::string where = "/meshes/" + std::to_string(index) + "/primitives/";
    const Json* primitives = arrayMember(mDocument["meshes"][size_t(index)], "primitives");
    for (size_t p = 0; primitives && p < primitives->size(); ++p)
        readPrimitive((*primitives)[p], where + std::to_string(p));
}

// Triangle primitives: their attributes, indices and material (points and lines are skipped).
void LoaderChecks::readPrimitive(const Json& primitive, const std::string& where) {
    int64_t mode = integerMember(primitive, "mode").value_or(4);
    if (mode > 6) cover(where + "/mode");
    if (mode >= 0 && mode <= 3) return;
    const Json* attributes = member(primitive, "attributes");
    for (const char* name : {"POSITION", "NORMAL", "TANGENT", "TEXCOORD_0", "TEXCOORD_1"}) {
        const Json* value = attributes ? member(*attributes, name) : nullptr;
        if (!value || !value->is_number_integer()) continue;
        if (outOfRange(asInteger(*value), "/accessors"))
            cover(where + "/attributes/" + name);
        else
            readAccessor(*asInteger(*value));
    }
    std::optional<int64_t> indices = integerMember(primitive, "indices");
    if (indices && *indices >= 0 && outOfRange(indices, "/accessors")) cover(where + "/indices");
    if (indices && !outOfRange(indices, "/accessors")) readAccessor(*indices);
    std::optional<int64_t> material = integerMember(primitive, "material");
    if (material && *material >= 0 && outOfRange(material, "/materials"))
        cover(where + "/material");
    if (material && !outOfRange(material, "/materials")) readMaterial(*material);
}

// What the loader's decoder refuses in an accessor (gltf_accessor.h) the loader reports.
void LoaderChecks::readAccessor(int64_t index) {
    if (!mAccessors.insert(index).second) return;
    gltf::AccessorProblem problem;
    if (!gltf::AccessorData::open(mModel, int(index), problem)) cover(problem.pointer);
}

// A glTF material mapped to the default one (no extras.material): its base color and
// normal textures.
void LoaderChecks::readMaterial(int64_t index) {
    if (!mMaterials.insert(index).second) return;
    const Json& material = mDocument["materials"][size_t(index)];
    const Json* extras = member(material, "extras");
    const Json* link = extras ? member(*extras, "material") : nullptr;
    if (link && link->is_string()) return;
    std::string where = "/materials/" + std::to_string(index);
    const Json* pbr = member(material, "pbrMetallicRoughness");
    const Json* base = pbr ? member(*pbr, "baseColorTexture") : nullptr;
    if (base) readTexture(*base, where + "/pbrMetallicRoughness/baseColorTexture");
    if (const Json* normal = member(material, "normalTexture"))
        readTexture(*normal, where + "/normalTexture");
}

void LoaderChecks::readTexture(const Json& info, const std::string& where) {
    std::optional<int64_t> index = integerMember(info, "index");
    if (!index || *index < 0) return;
    if (outOfRange(index, "/textures")) return cover(where + "/index");
    std::optional<int64_t> source = integerMember(mDocument["textures"][size_t(*index)], "source");
    if (outOfRange(source, "/images")) cover("/textures/" + std::to_string(*index) + "/source");
}

// [SECTION] Reporting
class Report {
public:
    Report(const std::string& path, std::vector<Diagnostic>& problems, const LoaderChecks* loader)
        : mPath(path), mProblems(problems), mLoader(loader) {}

    // `ignored`: the value is one Loom never reads, so the problem is a warning.
    void operator()(DiagnosticCode code, bool ignored, const std::string& pointer,
                    const std::string& message) {
        add(code, ignored ? Severity::Warning : Severity::Error, pointer, message);
    }
    void add(DiagnosticCode code, Severity severity, const std::string& pointer,
             const std::string& message) {
        if (mLoader && mLoader->covers(pointer)) return;
        mProblems.push_back(makeDiagnostic(code, severity, mPath, {}, 0, 0,
                                           (pointer.empty() ? "/" : pointer) + ": " + message));
    }

private:
    const std::string& mPath;
    std::vector<Diagnostic>& mProblems;
    const LoaderChecks* mLoader;
};

// [SECTION] Walking the schema
class SchemaCheck {
public:
    SchemaCheck(const Json& document, Report& report) : mDocument(document), mReport(report) {}
    void check(const Rule& rule, const Json& value, const std::string& where, bool ignored);

private:
    bool hasType(const Rule& rule, const Json& value) const;
    void checkObject(const Rule& rule, const Json& value, const std::string& where, bool ignored);
    void checkArray(const Rule& rule, const Json& value, const std::string& where, bool ignored);
    void checkNumber(const Rule& rule, const Json& value, const std::string& where, bool ignored);
    void checkIndex(const Rule& rule, int64_t index, const std::string& where, bool ignored);
    void checkName(const Rule& rule, const std::string& value, const std::string& where,
                   bool ignored);
    size_t count(std::string_view list);

    const Json& mDocument;
    Report& mReport;
    std::map<std::string_view, size_t> mCounts;
};

void SchemaCheck::check(const Rule& rule, const Json& value, const std::string& where,
                        bool ignored) {
    static const std::map<Type, const char*> kNames{
        {Type::Boolean, "a boolean"}, {Type::Integer, "an integer"}, {Type::Number, "a number"},
        {Type::String, "a string"},   {Type::Object, "an object"},   {Type::Array, "an array"}};
    ignored = ignored || rule.ignored;
    if (!hasType(rule, value))
        return mReport(DiagnosticCode::GltfType, ignored, where,
                       std::string("must be ") + kNames.at(rule.type) + ", not " + typeName(value));
    if (rule.type == Type::Object) checkObject(rule, value, where, ignored);
    if (rule.type == Type::Array) checkArray(rule, value, where, ignored);
    if (rule.type == Type::Integer || rule.type == Type::Number)
        checkNumber(rule, value, where, ignored);
    if (rule.type == Type::String)
        checkName(rule, value.get_ref<const std::string&>(), where, ignored);
}

bool SchemaCheck::hasType(const Rule& rule, const Json& value) const {
    switch (rule.type) {
        case Type::Boolean: return value.is_boolean();
        case Type::Integer: return value.is_number_integer();
        case Type::Number: return value.is_number();
        case Type::String: return value.is_string();
        case Type::Object: return value.is_object();
        case Type::Array: return value.is_array();
    }
    return false;
}

void SchemaCheck::checkObject(const Rule& rule, const Json& value, const std::string& where,
                              bool ignored) {
    for (const Field& field : rule.fields) {
        const Json* property = member(value, field.name);
        if (property)
            check(field.rule, *property, where + "/" + std::string(field.name), ignored);
        else if (field.required)
            mReport(DiagnosticCode::GltfRequired, ignored || field.rule.ignored, where,
                    "'" + std::string(field.name) + "' is required");
    }
    if (!rule.element) return;
    if (value.size() < rule.minItems)
        mReport(DiagnosticCode::GltfRequired, true, where, "must not be empty");
    for (auto it = value.begin(); it != value.end(); ++it)
        check(*rule.element, it.value(), where + "/" + escapeKey(it.key()), ignored);
}

void SchemaCheck::checkArray(const Rule& rule, const Json& value, const std::string& where,
                             bool ignored) {
    if (rule.length && value.size() != rule.length)
        return mReport(DiagnosticCode::GltfType, ignored, where,
                       "must have " + std::to_string(rule.length) + " elements, not " +
                           std::to_string(value.size()));
    // An empty list draws what it holds, nothing: a warning.
    if (value.size() < rule.minItems)
        return mReport(DiagnosticCode::GltfRequired, true, where, "must not be empty");
    for (size_t i = 0; i < value.size(); ++i)
        check(*rule.element, value[i], where + "/" + std::to_string(i), ignored);
}

void SchemaCheck::checkNumber(const Rule& rule, const Json& value, const std::string& where,
                              bool ignored) {
    std::optional<int64_t> integer = asInteger(value);
    if (!rule.target.empty() && integer) return checkIndex(rule, *integer, where, ignored);
    double v = value.get<double>();
    if (!rule.codes.empty() &&
        std::find(rule.codes.begin(), rule.codes.end(), v) == rule.codes.end()) {
        std::string allowed;
        for (int code : rule.codes) allowed += (allowed.empty() ? "" : ", ") + std::to_string(code);
        return mReport(DiagnosticCode::GltfEnum, ignored, where,
                       "is " + numberText(v) + ", not one of " + allowed);
    }
    if (v < rule.minimum || (rule.aboveMinimum && v <= rule.minimum))
        return mReport(DiagnosticCode::GltfRange, ignored, where,
                       "is " + numberText(v) + ", must be " +
                           (rule.aboveMinimum ? "above " : "at least ") + numberText(rule.minimum));
    if (v > rule.maximum)
        return mReport(DiagnosticCode::GltfRange, ignored, where,
                       "is " + numberText(v) + ", must be at most " + numberText(rule.maximum));
    // Loom reads unaligned strides as well as aligned ones: a warning.
    if (rule.multipleOf && integer && *integer % rule.multipleOf != 0)
        mReport(DiagnosticCode::GltfRange, true, where,
                "is " + numberText(v) + ", not a multiple of " + std::to_string(rule.multipleOf));
}

void SchemaCheck::checkIndex(const Rule& rule, int64_t index, const std::string& where,
                             bool ignored) {
    std::string_view list = rule.target.substr(rule.target.rfind('/') + 1);
    if (index < 0)
        return mReport(rule.badIndex, ignored, where,
                       "is " + std::to_string(index) + ", an index must not be negative");
    size_t size = count(rule.target);
    if (uint64_t(index) >= size)
        mReport(rule.badIndex, ignored, where,
                "names " + std::string(list) + "[" + std::to_string(index) + "], but there " +
                    (size == 1 ? "is 1" : "are " + std::to_string(size)));
}

void SchemaCheck::checkName(const Rule& rule, const std::string& value, const std::string& where,
                            bool ignored) {
    if (rule.names.empty() ||
        std::find(rule.names.begin(), rule.names.end(), value) != rule.names.end())
        return;
    std::string allowed;
    for (std::string_view name : rule.names)
        allowed += (allowed.empty() ? "\"" : ", \"") + std::string(name) + "\"";
    mReport(DiagnosticCode::GltfEnum, ignored, where,
            "is \"" + value + "\", not one of " + allowed);
}

size_t SchemaCheck::count(std::string_view list) {
    auto it = mCounts.find(list);
    if (it != mCounts.end()) return it->second;
    const Json* array = at(mDocument, list);
    return mCounts[list] = array && array->is_array() ? array->size() : 0;
}

// [SECTION] Rules across objects
// Calls `visit(primitive, "/meshes/m/primitives/p")` for every primitive object.
void forEachPrimitive(const Json& document,
                      const std::function<void(const Json&, const std::string&)>& visit) {
    const Json* meshes = arrayMember(document, "meshes");
    for (size_t m = 0; meshes && m < meshes->size(); ++m) {
        const Json* primitives = arrayMember((*meshes)[m], "primitives");
        for (size_t p = 0; primitives && p < primitives->size(); ++p)
            if ((*primitives)[p].is_object())
                visit((*primitives)[p],
                      "/meshes/" + std::to_string(m) + "/primitives/" + std::to_string(p));
    }
}

// The accessor a primitive's attribute names, if it exists.
const Json* attributeAccessor(const Json& document, const Json& primitive, std::string_view name) {
    const Json* attributes = member(primitive, "attributes");
    std::optional<int64_t> index = attributes ? integerMember(*attributes, name) : std::nullopt;
    const Json* accessors = arrayMember(document, "accessors");
    if (!index || !accessors || *index < 0 || uint64_t(*index) >= accessors->size()) return nullptr;
    return &(*accessors)[size_t(*index)];
}

// Every extension the file requires is declared used, and is one Loom draws.
void checkExtensions(const Json& document, Report& report) {
    static const std::set<std::string> kSupported{"KHR_lights_punctual", "KHR_mesh_quantization"};
    const Json* required = arrayMember(document, "extensionsRequired");
    const Json* used = arrayMember(document, "extensionsUsed");
    for (size_t i = 0; required && i < required->size(); ++i) {
        if (!(*required)[i].is_string()) continue;
        const std::string& name = (*required)[i].get_ref<const std::string&>();
        std::string where = "/extensionsRequired/" + std::to_string(i);
        if (!used || std::find(used->begin(), used->end(), (*required)[i]) == used->end())
            report(DiagnosticCode::GltfRequired, false, where,
                   "'" + name + "' is required but not in extensionsUsed");
        if (!kSupported.count(name))
            report(DiagnosticCode::GltfUnsupported, false, where,
                   "the file requires '" + name + "', which Loom does not support");
    }
}

void checkVersion(const Json& document, Report& report) {
    const Json* asset = member(document, "asset");
    const Json* version = asset ? member(*asset, "version") : nullptr;
    if (!version || !version->is_string()) return;
    const std::string& text = version->get_ref<const std::string&>();
    size_t dot = text.find('.');
    bool digits = dot != std::string::npos && dot > 0 && dot + 1 < text.size() &&
                  text.find_first_not_of("0123456789.") == std::string::npos &&
                  text.find('.', dot + 1) == std::string::npos;
    if (!digits)
        report(DiagnosticCode::GltfType, false, "/asset/version",
               "is \"" + text + "\", not a version like \"2.0\"");
    else if (text.substr(0, dot) != "2")
        report(DiagnosticCode::GltfUnsupported, false, "/asset/version",
               "glTF " + text + " is not glTF 2.x");
}

// min and max hold one value per component; POSITION accessors must have both.
void checkBoundsDeclared(const Json& document, Report& report) {
    const Json* accessors = arrayMember(document, "accessors");
    for (size_t i = 0; accessors && i < accessors->size(); ++i) {
        int components = componentsOf((*accessors)[i]);
        for (const char* key : {"min", "max"}) {
            const Json* bound = arrayMember((*accessors)[i], key);
            if (bound && components && bound->size() != size_t(components))
                report(DiagnosticCode::GltfBounds, true,
                       "/accessors/" + std::to_string(i) + "/" + key,
                       "has " + std::to_string(bound->size()) + " values for " +
                           std::to_string(components) + " components");
        }
    }
    forEachPrimitive(document, [&](const Json& primitive, const std::string& where) {
        const Json* position = attributeAccessor(document, primitive, "POSITION");
        if (position && (!arrayMember(*position, "min") || !arrayMember(*position, "max")))
            report(DiagnosticCode::GltfBounds, true, where + "/attributes/POSITION",
                   "a POSITION accessor must have min and max");
    });
}

// Every texture of a primitive's material has its TEXCOORD_n in the primitive. Loom draws
// base color and normal textures: without their coordinates, an error.
void checkTexcoords(const Json& document, Report& report) {
    const Json* materials = arrayMember(document, "materials");
    forEachPrimitive(document, [&](const Json& primitive, const std::string& where) {
        std::optional<int64_t> index = integerMember(primitive, "material");
        if (!materials || !index || *index < 0 || uint64_t(*index) >= materials->size()) return;
        const Json& material = (*materials)[size_t(*index)];
        const Json* pbr = member(material, "pbrMetallicRoughness");
        const Json* attributes = member(primitive, "attributes");
        for (auto [holder, slot, drawn] : {std::tuple{pbr, "baseColorTexture", true},
                                           {pbr, "metallicRoughnessTexture", false},
                                           {&material, "normalTexture", true},
                                           {&material, "occlusionTexture", false},
                                           {&material, "emissiveTexture", false}}) {
            const Json* info = holder ? member(*holder, slot) : nullptr;
            if (!info || !info->is_object()) continue;
            std::string set =
                "TEXCOORD_" + std::to_string(integerMember(*info, "texCoord").value_or(0));
            if (!attributes || !member(*attributes, set))
                report(DiagnosticCode::GltfTexcoord, !drawn, where + "/material",
                       std::string(slot) + " of material " + std::to_string(*index) + " reads " +
                           set + ", which the primitive does not have");
        }
    });
}

// Node rotations are unit quaternions (Loom normalizes them: a warning).
void checkRotations(const Json& document, Report& report) {
    const Json* nodes = arrayMember(document, "nodes");
    for (size_t i = 0; nodes && i < nodes->size(); ++i) {
        const Json* rotation = arrayMember((*nodes)[i], "rotation");
        if (!rotation || rotation->size() != 4) continue;
        double sum = 0;
        for (const Json& v : *rotation)
            sum += v.is_number() ? v.get<double>() * v.get<double>() : 0;
        if (std::abs(std::sqrt(sum) - 1.0) > 0.00769)
            report(DiagnosticCode::GltfNonUnit, true, "/nodes/" + std::to_string(i) + "/rotation",
                   "the quaternion's length is " + numberText(std::sqrt(sum)) + ", not 1");
    }
}

// [SECTION] Accessor data
// Read with the loader's decoder (gltf_accessor.h), one element at a time: what it cannot
// open, the loader or the schema says why.
using gltf::AccessorData;

// What one pass over an accessor's elements found.
struct AccessorStats {
    size_t nonFinite = 0;
    size_t firstNonFinite = 0;  // element
    double firstBad = 0;
    std::vector<double> min, max;  // per component, of the finite values
    size_t notUnit = 0, badSign = 0;
};

// How a mesh uses an accessor: the first attribute naming it.
struct AccessorUse {
    std::string pointer;   // "/meshes/0/primitives/0/attributes/NORMAL"
    std::string semantic;  // "NORMAL"
};

// `unit`: the xyz of every element must be unit length; `sign`: its w 1 or -1.
void addElement(const AccessorData& r, const double* v, size_t i, bool unit, bool sign,
                AccessorStats& s) {
    double length = 0;
    for (int c = 0; c < r.components; ++c) {
        if (!std::isfinite(v[c])) {
            if (s.nonFinite++ == 0) s.firstNonFinite = i, s.firstBad = v[c];
            continue;
        }
        s.min[size_t(c)] = std::min(s.min[size_t(c)], v[c]);
        s.max[size_t(c)] = std::max(s.max[size_t(c)], v[c]);
        double n = r.normalized ? gltf::normalizedValue(v[c], r.componentType) : v[c];
        if (c < 3) length += n * n;
        if (c == 3 && sign && n != 1.0 && n != -1.0) ++s.badSign;
    }
    if (unit && std::isfinite(length) && std::abs(std::sqrt(length) - 1.0) > 0.00674) ++s.notUnit;
}

AccessorStats gather(const AccessorData& r, const std::string& semantic) {
    AccessorStats s;
    s.min.assign(size_t(r.components), kInf);
    s.max.assign(size_t(r.components), -kInf);
    bool unit =
        (semantic == "NORMAL" && r.components == 3) || (semantic == "TANGENT" && r.components == 4);
    bool sign = semantic == "TANGENT" && r.components == 4;
    std::vector<double> v(size_t(r.components));
    for (size_t i = 0; i < r.count; ++i) {
        r.readStored(i, v.data());
        addElement(r, v.data(), i, unit, sign, s);
    }
    return s;
}

std::map<size_t, AccessorUse> attributeUses(const Json& document) {
    std::map<size_t, AccessorUse> uses;
    forEachPrimitive(document, [&](const Json& primitive, const std::string& where) {
        const Json* attributes = member(primitive, "attributes");
        if (!attributes || !attributes->is_object()) return;
        for (auto it = attributes->begin(); it != attributes->end(); ++it) {
            std::optional<int64_t> index = asInteger(it.value());
            if (index && *index >= 0)
                uses.emplace(size_t(*index),
                             AccessorUse{where + "/attributes/" + escapeKey(it.key()), it.key()});
        }
    });
    return uses;
}

class DataCheck {
public:
    DataCheck(const Json& document, const tinygltf::Model& model, Report& report)
        : mDocument(document), mModel(model), mReport(report), mUses(attributeUses(document)) {}
    void run();

private:
    void reportFinite(size_t index, const AccessorStats& stats);
    void reportBound(size_t index, const AccessorData& r, const AccessorStats& stats, bool isMax);
    void reportUnit(const AccessorUse& use, size_t count, const AccessorStats& stats);

    const Json& mDocument;
    const tinygltf::Model& mModel;
    Report& mReport;
    std::map<size_t, AccessorUse> mUses;
};

void DataCheck::run() {
    const Json* accessors = arrayMember(mDocument, "accessors");
    size_t count = std::min(mModel.accessors.size(), accessors ? accessors->size() : 0);
    for (size_t i = 0; i < count; ++i) {
        gltf::AccessorProblem problem;
        std::optional<AccessorData> reader = AccessorData::open(mModel, int(i), problem);
        if (!reader) continue;
        auto use = mUses.find(i);
        AccessorStats stats = gather(*reader, use != mUses.end() ? use->second.semantic : "");
        reportFinite(i, stats);
        reportBound(i, *reader, stats, false);
        reportBound(i, *reader, stats, true);
        if (use != mUses.end()) reportUnit(use->second, reader->count, stats);
    }
}

// NaN and infinity: an error in what a mesh draws, a warning elsewhere (animations, skins).
void DataCheck::reportFinite(size_t index, const AccessorStats& s) {
    if (s.nonFinite == 0) return;
    std::string value = std::isnan(s.firstBad) ? "NaN" : s.firstBad > 0 ? "+infinity" : "-infinity";
    mReport(DiagnosticCode::GltfNonFinite, !mUses.count(index),
            "/accessors/" + std::to_string(index),
            "element " + std::to_string(s.firstNonFinite) + " is " + value + " (" +
                std::to_string(s.nonFinite) + (s.nonFinite == 1 ? " value" : " values") +
                " not finite)");
}

// The declared min or max is the data's, compared as the data's type (float32 for floats,
// the stored integers for normalized ones, as the Khronos validator does).
void DataCheck::reportBound(size_t index, const AccessorData& r, const AccessorStats& s,
                            bool isMax) {
    const Json* bound = arrayMember(mDocument["accessors"][index], isMax ? "max" : "min");
    if (!bound || bound->size() != size_t(r.components)) return;
    bool isFloat = r.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT;
    for (size_t c = 0; c < size_t(r.components); ++c) {
        const Json& declared = (*bound)[c];
        double actual = isMax ? s.max[c] : s.min[c];
        if (!declared.is_number() || !std::isfinite(actual)) continue;
        double want = isFloat ? double(float(declared.get<double>())) : declared.get<double>();
        if (want == actual) continue;
        return mReport(
            DiagnosticCode::GltfBounds, true,
            "/accessors/" + std::to_string(index) + (isMax ? "/max/" : "/min/") + std::to_string(c),
            std::string(isMax ? "max" : "min") + " is " + numberText(want) + ", the data's " +
                (isMax ? "maximum" : "minimum") + " is " + numberText(actual));
    }
}

// Normals and tangents are unit vectors, a tangent's w is 1 or -1 (Loom normalizes: warnings).
void DataCheck::reportUnit(const AccessorUse& use, size_t count, const AccessorStats& s) {
    std::string of = " of " + std::to_string(count) + " ";
    std::string what = use.semantic == "NORMAL" ? "normals" : "tangents";
    if (s.notUnit)
        mReport(DiagnosticCode::GltfNonUnit, true, use.pointer,
                std::to_string(s.notUnit) + of + what + " are not unit length");
    if (s.badSign)
        mReport(DiagnosticCode::GltfNonUnit, true, use.pointer,
                std::to_string(s.badSign) + of + "tangents have a w other than 1 or -1");
}

void validate(const std::string& path, const Json& document, const tinygltf::Model* model,
              std::vector<Diagnostic>& problems) {
    std::optional<LoaderChecks> loader;
    if (model) loader.emplace(document, *model);
    Report report(path, problems, model ? &*loader : nullptr);
    SchemaCheck(document, report).check(documentRule(), document, "", false);
    checkExtensions(document, report);
    checkVersion(document, report);
    checkBoundsDeclared(document, report);
    checkTexcoords(document, report);
    checkRotations(document, report);
    if (model) DataCheck(document, *model, report).run();
}

}  // namespace

void validateGltf(const std::string& path, const nlohmann::json& document,
                  const tinygltf::Model* model, std::vector<Diagnostic>& problems) {
    if (!document.is_object()) return;
    try {
        validate(path, document, model, problems);
    } catch (const std::exception& e) {  // a bug, not the content: say so and go on
        problems.push_back(makeDiagnostic(DiagnosticCode::GltfParse, Severity::Warning, path, {}, 0,
                                          0, std::string("validation stopped: ") + e.what()));
    }
}

}  // namespace loom
