// The glTF validator's table of the glTF 2.0 schema (gltf_validate_internal.h): a Rule for
// each object Loom reads, with the types, required properties, enums, ranges and indices the
// schema gives it. Properties it does not name are let be, extensions other than
// KHR_lights_punctual, KHR_texture_transform and KHR_materials_emissive_strength too; what Loom
// never reads is `ignored` (its problems are warnings).
#include <numbers>

#include "gltf/gltf_accessor.h"
#include "gltf/gltf_validate_internal.h"

namespace loom::gltf::validator {
namespace {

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

// KHR_texture_transform, on any texture reference.
Rule textureTransform() {
    return object({{"offset", numbers(2)},
                   {"rotation", number()},
                   {"scale", numbers(2)},
                   {"texCoord", integer(0)}});
}

Rule textureInfo(std::vector<Field> more = {}) {
    std::vector<Field> fields{
        {"index", index("/textures"), true},
        {"texCoord", integer(0)},
        {"extensions", object({{"KHR_texture_transform", textureTransform()}})}};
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
                   {"doubleSided", ignored(boolean())},
                   {"extensions", object({{"KHR_materials_emissive_strength",
                                           object({{"emissiveStrength", number(0)}})}})}});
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

}  // namespace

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

}  // namespace loom::gltf::validator
