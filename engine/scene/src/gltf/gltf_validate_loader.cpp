// Where the glTF loader reports a problem itself (gltf_validate_internal.h, loaderReports):
// the parts of the file it reads, walked as it walks them, so that the validator does not
// tell the same problem a second time.
#include <numbers>

#include "gltf/gltf_accessor.h"
#include "gltf/gltf_validate_internal.h"

namespace loom::gltf::validator {
namespace {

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
    const std::set<std::string>& covered() const { return mCovered; }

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

}  // namespace

std::set<std::string> loaderReports(const Json& document, const tinygltf::Model& model) {
    return LoaderChecks(document, model).covered();
}

}  // namespace loom::gltf::validator
