// The glTF validator's rules across objects, which a table of each object's properties
// cannot say: required extensions are used and drawn, the version is 2.x, min and max are
// declared as they must be, a material's textures have their texture coordinates, rotations
// are unit quaternions.
#include <algorithm>
#include <cmath>
#include <tuple>

#include "gltf/gltf_validate.h"
#include "gltf/gltf_validate_internal.h"

namespace loom::gltf::validator {
namespace {

// The accessor a primitive's attribute names, if it exists.
const Json* attributeAccessor(const Json& document, const Json& primitive, std::string_view name) {
    const Json* attributes = member(primitive, "attributes");
    std::optional<int64_t> index = attributes ? integerMember(*attributes, name) : std::nullopt;
    const Json* accessors = arrayMember(document, "accessors");
    if (!index || !accessors || *index < 0 || uint64_t(*index) >= accessors->size()) return nullptr;
    return &(*accessors)[size_t(*index)];
}

}  // namespace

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

// Every extension the file requires is declared used, and is one Loom draws.
void checkExtensions(const Json& document, Report& report) {
    const std::set<std::string>& kSupported = supportedGltfExtensions();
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
// base color and normal textures: without their coordinates, an error; but not those of a
// material that names a Loom material (extras.material), whose PBR is a stand-in for other
// tools: a warning (what the `.mat` reads is the loader's gltf.missing_attribute).
void checkTexcoords(const Json& document, Report& report) {
    const Json* materials = arrayMember(document, "materials");
    forEachPrimitive(document, [&](const Json& primitive, const std::string& where) {
        std::optional<int64_t> index = integerMember(primitive, "material");
        if (!materials || !index || *index < 0 || uint64_t(*index) >= materials->size()) return;
        const Json& material = (*materials)[size_t(*index)];
        const Json* pbr = member(material, "pbrMetallicRoughness");
        const Json* attributes = member(primitive, "attributes");
        const Json* extras = member(material, "extras");
        const Json* link = extras ? member(*extras, "material") : nullptr;
        bool standIn = link && link->is_string();
        for (auto [holder, slot, drawn] : {std::tuple{pbr, "baseColorTexture", true},
                                           {pbr, "metallicRoughnessTexture", false},
                                           {&material, "normalTexture", true},
                                           {&material, "occlusionTexture", false},
                                           {&material, "emissiveTexture", false}}) {
            const Json* info = holder ? member(*holder, slot) : nullptr;
            if (!info || !info->is_object()) continue;
            // KHR_texture_transform's texCoord, when it has one, overrides the texture's.
            const Json* extensions = member(*info, "extensions");
            const Json* transform =
                extensions ? member(*extensions, "KHR_texture_transform") : nullptr;
            std::optional<int64_t> texCoord =
                transform ? integerMember(*transform, "texCoord") : std::nullopt;
            if (!texCoord) texCoord = integerMember(*info, "texCoord");
            std::string set = "TEXCOORD_" + std::to_string(texCoord.value_or(0));
            if (!attributes || !member(*attributes, set))
                report(DiagnosticCode::GltfTexcoord, !drawn || standIn, where + "/material",
                       std::string(slot) + " of material " + std::to_string(*index) + " reads " +
                           set + ", which the primitive does not have");
        }
    });
}

// A material whose extensions need a tangent space (an anisotropy texture; a clearcoat normal
// map) on a primitive that has no NORMAL and TANGENT, with no normal map to make them from (the
// Khronos validator's MESH_PRIMITIVE_NO_TANGENT_SPACE). Loom draws neither extension: a warning.
void checkTangentSpace(const Json& document, Report& report) {
    const Json* materials = arrayMember(document, "materials");
    forEachPrimitive(document, [&](const Json& primitive, const std::string& where) {
        std::optional<int64_t> index = integerMember(primitive, "material");
        if (!materials || !index || *index < 0 || uint64_t(*index) >= materials->size()) return;
        const Json& material = (*materials)[size_t(*index)];
        const Json* extensions = member(material, "extensions");
        const Json* clearcoat =
            extensions ? member(*extensions, "KHR_materials_clearcoat") : nullptr;
        const Json* anisotropy =
            extensions ? member(*extensions, "KHR_materials_anisotropy") : nullptr;
        std::string needs = anisotropy && member(*anisotropy, "anisotropyTexture")
                                ? "KHR_materials_anisotropy's anisotropyTexture"
                            : clearcoat && member(*clearcoat, "clearcoatNormalTexture")
                                ? "KHR_materials_clearcoat's clearcoatNormalTexture"
                                : "";
        const Json* attributes = member(primitive, "attributes");
        bool given = attributes && member(*attributes, "NORMAL") && member(*attributes, "TANGENT");
        if (needs.empty() || given || member(material, "normalTexture")) return;
        report(DiagnosticCode::GltfMissingAttribute, true, where + "/material",
               "material " + std::to_string(*index) + " needs a tangent space (" + needs +
                   "); the primitive has no NORMAL and TANGENT, nor a normal map to make them");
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

}  // namespace loom::gltf::validator

namespace loom {

const std::set<std::string>& supportedGltfExtensions() {
    static const std::set<std::string> kSupported{
        "KHR_lights_punctual",        "KHR_mesh_quantization", "EXT_meshopt_compression",
        "KHR_draco_mesh_compression", "KHR_texture_transform", "KHR_materials_emissive_strength"};
    return kSupported;
}

bool requiresUnsupportedExtension(const nlohmann::json& document) {
    const auto* required = gltf::validator::arrayMember(document, "extensionsRequired");
    for (size_t i = 0; required && i < required->size(); ++i)
        if ((*required)[i].is_string() &&
            !supportedGltfExtensions().count((*required)[i].get_ref<const std::string&>()))
            return true;
    return false;
}

}  // namespace loom
