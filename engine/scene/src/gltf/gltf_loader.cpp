// glTF 2.0 scenes (.gltf, .glb) through tinygltf, with images decoded by OpenImageIO.
// Every index and byte range in the file is checked before it is used: a broken file gives
// diagnostics and as much of the scene as could be read, never a crash.
#include <tiny_gltf.h>

#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

#include "engine/assets.h"
#include "engine/content_file.h"
#include "engine/limits.h"
#include "engine/project.h"
#include "engine/scene.h"
#include "gltf/gltf_accessor.h"
#include "gltf/gltf_validate.h"
#include "gltf_transform.h"

namespace loom {
namespace fs = std::filesystem;

namespace {

// [SECTION] tinygltf glue
// The callbacks' state: where problems go, and the only files tinygltf may open — the
// buffer and image URIs that resolved inside the project root (docs/project.md).
struct LoadContext {
    std::string file;
    std::string_view text;  // the JSON, for the line of a reference
    std::vector<Diagnostic>* problems = nullptr;
    // The files tinygltf may open: the path it joins (base dir + '/' + URI) -> the checked
    // path, lexically normal, which is the one opened (the system would take a `..` after a
    // symlink from where the symlink leads).
    std::map<std::string, std::string> allowed;
    std::set<std::string> refused;  // URIs as tinygltf decodes them
};

bool decodeGltfImage(tinygltf::Image* image, const int index, std::string*, std::string*, int, int,
                     const unsigned char* bytes, int size, void* user) {
    auto& state = *static_cast<LoadContext*>(user);
    std::string name = state.file + "#image" + std::to_string(index);
    auto decoded = decodeImage(bytes, size_t(std::max(size, 0)), name, *state.problems);
    // Returning false would make tinygltf drop the whole file; an undecodable image only
    // costs its texture, so it stays empty and the problem is already recorded.
    if (!decoded) return true;
    image->width = decoded->width;
    image->height = decoded->height;
    image->component = 4;
    image->bits = 8;
    image->pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
    image->image = std::move(decoded->rgba);
    return true;
}

// tinygltf's file system: only files that checkReferences allowed exist, under the path it
// checked; nothing is written; no `~` or `$VAR` expansion.
bool isAllowed(const LoadContext& state, const std::string& path) {
    return std::any_of(state.allowed.begin(), state.allowed.end(),
                       [&](const auto& entry) { return entry.second == path; });
}

bool allowedFileExists(const std::string& path, void* user) {
    std::error_code ec;
    return isAllowed(*static_cast<LoadContext*>(user), path) && fs::is_regular_file(path, ec);
}

std::string checkedFilePath(const std::string& path, void* user) {
    const auto& allowed = static_cast<LoadContext*>(user)->allowed;
    auto it = allowed.find(path);
    return it == allowed.end() ? std::string() : it->second;
}

bool readAllowedFile(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                     void* user) {
    auto& state = *static_cast<LoadContext*>(user);
    if (!isAllowed(state, path)) return false;
    std::optional<std::string> bytes =
        readContentFile(path, limits::kSceneFileBytes, "file", *state.problems);
    if (!bytes) {
        *err = "see above";
        return false;
    }
    out->assign(bytes->begin(), bytes->end());
    return true;
}

bool writeNothing(std::string*, const std::string&, const std::vector<unsigned char>&, void*) {
    return false;
}

// What tinygltf makes of a URI before it opens the file.
std::string decodeUri(const std::string& uri) {
    auto hex = [](char c) {
        if (c >= '0' && c <= '9') return c - '0';
        if (c >= 'a' && c <= 'f') return c - 'a' + 10;
        if (c >= 'A' && c <= 'F') return c - 'A' + 10;
        return 0;
    };
    std::string decoded;
    for (size_t i = 0; i < uri.size(); ++i) {
        if (uri[i] == '+') {
            decoded += ' ';
        } else if (uri[i] == '%' && uri.size() > i + 2) {
            decoded += char((hex(uri[i + 1]) << 4) | hex(uri[i + 2]));
            i += 2;
        } else {
            decoded += uri[i];
        }
    }
    return decoded;
}

// Every external buffer and image URI in the document resolves inside the project root, or
// is refused (path.*) and never opened.
void checkReferences(const nlohmann::json& document, LoadContext& state) {
    std::string base = fs::path(state.file).parent_path().string();
    for (const char* list : {"buffers", "images"}) {
        auto it = document.find(list);
        if (it == document.end() || !it->is_array()) continue;
        for (const nlohmann::json& entry : *it) {
            auto uri = entry.is_object() ? entry.find("uri") : entry.end();
            if (uri == entry.end() || !uri->is_string()) continue;
            const std::string& text = uri->get_ref<const std::string&>();
            if (text.rfind("data:", 0) == 0) continue;
            std::string decoded = decodeUri(text);
            ResolvedReference r = resolveReference(decoded, state.file);
            if (!r.refused) {
                state.allowed[base.empty() ? decoded : base + "/" + decoded] = r.path;
                continue;
            }
            state.refused.insert(decoded);
            TextSpot at = findString(state.text, text);
            state.problems->push_back(makeDiagnostic(*r.refused, Severity::Error, state.file,
                                                     state.text, at.line, at.column,
                                                     std::string(list) + ": " + r.why));
        }
    }
}

bool isBinaryGltf(const std::string& path, std::string_view bytes) {
    if (bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0) return true;
    std::string ext = fs::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return ext == ".glb";
}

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

const tinygltf::Value* extra(const tinygltf::Value& extras, const std::string& key) {
    if (!extras.IsObject() || !extras.Has(key)) return nullptr;
    return &extras.Get(key);
}

glm::vec3 toVec3(const std::vector<double>& v) {
    return glm::vec3(v[0], v[1], v[2]);
}

glm::vec3 safeNormal(glm::dvec3 n) {
    double length = glm::length(n);
    return length > 0.0 ? glm::vec3(n / length) : glm::vec3(0.0f, 0.0f, 1.0f);
}

// Which optional attributes a primitive supplied in readable form.
struct AttributesRead {
    bool normals = false;
    bool tangents = false;
    bool uv0 = false;
};

// [SECTION] Loader
class GltfReader {
public:
    GltfReader(const std::string& path, std::string_view text, const tinygltf::Model& model,
               AssetCache& assets, std::vector<Diagnostic>& problems)
        : mPath(path), mText(text), mModel(model), mAssets(assets), mProblems(problems) {}

    std::unique_ptr<Scene> read();

private:
    void report(DiagnosticCode code, Severity severity, std::string message) {
        mProblems.push_back(makeDiagnostic(code, severity, mPath, {}, 0, 0, std::move(message)));
    }
    void error(DiagnosticCode code, std::string message) {
        report(code, Severity::Error, std::move(message));
    }
    void warning(DiagnosticCode code, std::string message) {
        report(code, Severity::Warning, std::move(message));
    }
    // At the line of the first `"text"` in the file, quoting it.
    void errorAt(DiagnosticCode code, std::string_view text, std::string message) {
        TextSpot at = findString(mText, text);
        mProblems.push_back(makeDiagnostic(code, Severity::Error, mPath, mText, at.line, at.column,
                                           std::move(message)));
    }

    // Accessors (gltf_accessor.h)
    std::optional<std::vector<double>> readAccessor(int index, int components,
                                                    const std::string& what);
    std::optional<std::vector<uint32_t>> readIndices(const tinygltf::Primitive& primitive,
                                                     size_t vertexCount, const std::string& what);

    // Meshes
    const std::vector<MeshRenderer>& renderersFor(int meshIndex);
    std::shared_ptr<Mesh> buildPrimitive(const tinygltf::Primitive& primitive,
                                         const std::string& what);
    size_t triangleCount(const tinygltf::Primitive& primitive, int mode) const;
    std::optional<AttributesRead> readAttributes(const tinygltf::Primitive& primitive, Mesh& mesh,
                                                 const std::string& what);
    std::optional<std::vector<double>> attribute(const tinygltf::Primitive& primitive,
                                                 const std::string& name, int components,
                                                 size_t count, const std::string& what);
    bool toTriangleList(int mode, std::vector<uint32_t>& indices, const std::string& what);

    // Materials and textures
    std::shared_ptr<Material> materialFor(int index);
    std::shared_ptr<Material> defaultMaterial();
    std::shared_ptr<Material> linkedMaterial(const tinygltf::Material& gltf, int index);
    std::shared_ptr<Material> pbrMaterial(const tinygltf::Material& gltf, int index);
    std::shared_ptr<Texture> textureFor(int textureIndex, ColorSpace colorSpace);

    // Nodes
    void readHierarchy(Scene& scene, const std::vector<int>& roots);
    Node readNode(int index);
    Transform localTransform(const tinygltf::Node& gltf, int index);
    void readNodeExtras(const tinygltf::Value& extras, int index, Node& node);
    void readBehaviours(const tinygltf::Value& list, int index, Node& node);
    std::optional<Light> lightFor(const tinygltf::Node& gltf, int index);
    void validateLight(Light& light, int index);
    void readLightExtras(const tinygltf::Value& extras, int index, Light& light);
    std::optional<Camera> cameraFor(int index, int nodeIndex);
    std::vector<int> sceneRoots();
    void readAmbient(Scene& scene);
    void limitShadows(const Scene& scene);

    std::string mPath;
    std::string_view mText;  // the JSON, for the line of a reference
    const tinygltf::Model& mModel;
    AssetCache& mAssets;
    std::vector<Diagnostic>& mProblems;
    std::map<int, std::vector<MeshRenderer>> mRenderers;
    std::map<int, std::shared_ptr<Material>> mMaterials;
    std::map<std::pair<int, ColorSpace>, std::shared_ptr<Texture>> mTextures;
    std::shared_ptr<Material> mDefaultMaterial;
    size_t mTriangles = 0;  // in the meshes read so far, against limits::kSceneTriangles
};

// [SECTION] Reading accessors
std::optional<std::vector<double>> GltfReader::readAccessor(int index, int components,
                                                            const std::string& what) {
    gltf::AccessorProblem problem;
    std::optional<std::vector<double>> values =
        gltf::readFloats(mModel, index, components, problem);
    if (!values)
        error(DiagnosticCode::GltfBadAccessor,
              what + ": accessor " + std::to_string(index) + ": " + problem.why);
    return values;
}

std::optional<std::vector<uint32_t>> GltfReader::readIndices(const tinygltf::Primitive& primitive,
                                                             size_t vertexCount,
                                                             const std::string& what) {
    if (primitive.indices < 0) {
        std::vector<uint32_t> indices;
        for (size_t i = 0; i < vertexCount; ++i) indices.push_back(uint32_t(i));
        return indices;
    }
    int type = size_t(primitive.indices) < mModel.accessors.size()
                   ? mModel.accessors[size_t(primitive.indices)].componentType
                   : 0;
    if (!gltf::isIndexComponentType(type)) {
        error(DiagnosticCode::GltfBadAccessor, what + ": indices accessor " +
                                                   std::to_string(primitive.indices) +
                                                   " must hold unsigned integers");
        return std::nullopt;
    }
    gltf::AccessorProblem problem;
    std::optional<std::vector<uint32_t>> indices =
        gltf::readIndices(mModel, primitive.indices, problem);
    if (!indices) {
        error(
            DiagnosticCode::GltfBadAccessor,
            what + " indices: accessor " + std::to_string(primitive.indices) + ": " + problem.why);
        return std::nullopt;
    }
    for (uint32_t index : *indices) {
        if (index >= vertexCount) {
            error(DiagnosticCode::GltfBadAccessor, what + ": index " + std::to_string(index) +
                                                       " is out of range (" +
                                                       std::to_string(vertexCount) + " vertices)");
            return std::nullopt;
        }
    }
    return indices;
}

// [SECTION] Meshes
const std::vector<MeshRenderer>& GltfReader::renderersFor(int meshIndex) {
    if (auto it = mRenderers.find(meshIndex); it != mRenderers.end()) return it->second;
    std::vector<MeshRenderer>& renderers = mRenderers[meshIndex];
    const tinygltf::Mesh& gltf = mModel.meshes[size_t(meshIndex)];
    std::string name = gltf.name.empty() ? "Mesh " + std::to_string(meshIndex) : gltf.name;
    for (size_t p = 0; p < gltf.primitives.size(); ++p) {
        std::string what = "mesh \"" + name + "\" primitive " + std::to_string(p);
        std::shared_ptr<Mesh> mesh = buildPrimitive(gltf.primitives[p], what);
        if (!mesh) continue;
        mesh->name = gltf.primitives.size() > 1 ? name + "/" + std::to_string(p) : name;
        renderers.push_back({mesh, materialFor(gltf.primitives[p].material), true, true, int(p)});
    }
    return renderers;
}

std::shared_ptr<Mesh> GltfReader::buildPrimitive(const tinygltf::Primitive& primitive,
                                                 const std::string& what) {
    int mode = primitive.mode < 0 ? TINYGLTF_MODE_TRIANGLES : primitive.mode;
    if (mode >= TINYGLTF_MODE_POINTS && mode <= TINYGLTF_MODE_LINE_STRIP) {
        warning(DiagnosticCode::GltfUnsupported,
                what + ": points and lines are not drawn; the primitive is skipped");
        return nullptr;
    }
    if (mode > TINYGLTF_MODE_TRIANGLE_FAN) {
        error(DiagnosticCode::GltfBadMesh, what + ": unknown mode " + std::to_string(mode));
        return nullptr;
    }
    size_t triangles = triangleCount(primitive, mode);
    if (mTriangles + triangles > limits::kSceneTriangles) {
        error(DiagnosticCode::LimitTriangles,
              what + ": " + std::to_string(triangles) + " more triangles would pass the scene's " +
                  "limit of " + std::to_string(limits::kSceneTriangles) + "; skipped");
        return nullptr;
    }
    mTriangles += triangles;
    auto mesh = std::make_shared<Mesh>();
    auto read = readAttributes(primitive, *mesh, what);
    if (!read) return nullptr;
    auto indices = readIndices(primitive, mesh->vertices.size(), what);
    if (!indices || !toTriangleList(mode, *indices, what)) return nullptr;
    mesh->indices = std::move(*indices);
    // glTF 2.0 §3.7.2.1: without normals, given tangents are ignored as well.
    if (!read->normals) mesh->generateNormals();
    if ((!read->normals || !read->tangents) && read->uv0) mesh->generateTangents();
    mesh->computeBounds();
    mesh->revision = 0;
    return mesh;
}

// What the primitive's accessors claim, before anything is read.
size_t GltfReader::triangleCount(const tinygltf::Primitive& primitive, int mode) const {
    auto count = [&](int accessor) -> size_t {
        return accessor >= 0 && size_t(accessor) < mModel.accessors.size()
                   ? mModel.accessors[size_t(accessor)].count
                   : 0;
    };
    auto position = primitive.attributes.find("POSITION");
    size_t elements = primitive.indices >= 0                   ? count(primitive.indices)
                      : position != primitive.attributes.end() ? count(position->second)
                                                               : 0;
    if (mode == TINYGLTF_MODE_TRIANGLES) return elements / 3;
    return elements > 2 ? elements - 2 : 0;
}

std::optional<AttributesRead> GltfReader::readAttributes(const tinygltf::Primitive& primitive,
                                                         Mesh& mesh, const std::string& what) {
    if (!primitive.attributes.count("POSITION")) {
        error(DiagnosticCode::GltfBadMesh, what + " has no POSITION attribute");
        return std::nullopt;
    }
    auto positions = attribute(primitive, "POSITION", 3, 0, what);
    if (!positions) return std::nullopt;
    size_t count = positions->size() / 3;
    if (count == 0) {
        warning(DiagnosticCode::GltfBadMesh, what + " has no vertices");
        return std::nullopt;
    }
    mesh.vertices.resize(count);
    for (size_t i = 0; i < count; ++i)
        mesh.vertices[i].position = glm::make_vec3(&(*positions)[i * 3]);
    auto normals = attribute(primitive, "NORMAL", 3, count, what);
    auto tangents = attribute(primitive, "TANGENT", 4, count, what);
    auto uv0 = attribute(primitive, "TEXCOORD_0", 2, count, what);
    auto uv1 = attribute(primitive, "TEXCOORD_1", 2, count, what);
    for (size_t i = 0; i < count; ++i) {
        Vertex& v = mesh.vertices[i];
        if (normals) v.normal = safeNormal(glm::make_vec3(&(*normals)[i * 3]));
        if (tangents) v.tangent = glm::make_vec4(&(*tangents)[i * 4]);
        if (uv0) v.uv0 = glm::make_vec2(&(*uv0)[i * 2]);
        if (uv1) v.uv1 = glm::make_vec2(&(*uv1)[i * 2]);
    }
    return AttributesRead{normals.has_value(), tangents.has_value(), uv0.has_value()};
}

std::optional<std::vector<double>> GltfReader::attribute(const tinygltf::Primitive& primitive,
                                                         const std::string& name, int components,
                                                         size_t count, const std::string& what) {
    auto it = primitive.attributes.find(name);
    if (it == primitive.attributes.end()) return std::nullopt;
    auto values = readAccessor(it->second, components, what + " " + name);
    if (values && count != 0 && values->size() != count * size_t(components)) {
        error(DiagnosticCode::GltfBadAccessor,
              what + " " + name + " has " + std::to_string(values->size() / components) +
                  " elements, POSITION has " + std::to_string(count));
        return std::nullopt;
    }
    return values;
}

bool GltfReader::toTriangleList(int mode, std::vector<uint32_t>& indices, const std::string& what) {
    std::vector<uint32_t> list;
    const size_t n = indices.size();
    if (mode == TINYGLTF_MODE_TRIANGLES) {
        if (n % 3 != 0)
            warning(DiagnosticCode::GltfBadMesh,
                    what + ": " + std::to_string(n) + " indices is not a multiple of 3");
        list.assign(indices.begin(), indices.begin() + ptrdiff_t(n - n % 3));
    }
    // The orders below are glTF 2.0 §3.7.2.1's, so every triangle keeps its winding.
    for (size_t i = 0; mode == TINYGLTF_MODE_TRIANGLE_STRIP && i + 2 < n; ++i) {
        uint32_t a = indices[i], b = indices[i + 1 + i % 2], c = indices[i + 2 - i % 2];
        if (a != b && b != c && a != c) list.insert(list.end(), {a, b, c});
    }
    for (size_t i = 1; mode == TINYGLTF_MODE_TRIANGLE_FAN && i + 1 < n; ++i)
        list.insert(list.end(), {indices[i], indices[i + 1], indices[0]});
    if (list.empty()) {
        warning(DiagnosticCode::GltfBadMesh, what + " has no triangles");
        return false;
    }
    indices = std::move(list);
    return true;
}

// [SECTION] Materials and textures
std::shared_ptr<Material> GltfReader::materialFor(int index) {
    if (index < 0) return defaultMaterial();
    if (auto it = mMaterials.find(index); it != mMaterials.end()) return it->second;
    std::shared_ptr<Material>& material = mMaterials[index];
    if (size_t(index) >= mModel.materials.size()) {
        error(DiagnosticCode::GltfBadMesh, "material " + std::to_string(index) + " does not exist");
        return material = defaultMaterial();
    }
    const tinygltf::Material& gltf = mModel.materials[size_t(index)];
    material = linkedMaterial(gltf, index);
    if (!material) material = pbrMaterial(gltf, index);
    return material;
}

std::shared_ptr<Material> GltfReader::defaultMaterial() {
    if (mDefaultMaterial) return mDefaultMaterial;
    mDefaultMaterial = std::make_shared<Material>();
    mDefaultMaterial->name = "Default";
    mDefaultMaterial->effect = mAssets.builtinEffect("Default");
    return mDefaultMaterial;
}

// A Loom material named in `extras.material`, or nullptr to map the glTF material instead.
std::shared_ptr<Material> GltfReader::linkedMaterial(const tinygltf::Material& gltf, int index) {
    const tinygltf::Value* link = extra(gltf.extras, "material");
    if (!link) return nullptr;
    std::string what = "material " + std::to_string(index);
    if (!link->IsString()) {
        warning(DiagnosticCode::GltfBadExtras, what + ": extras.material must be a path string");
        return nullptr;
    }
    const std::string& target = link->Get<std::string>();
    ResolvedReference resolved = resolveReference(target, mPath);
    if (resolved.refused) {
        errorAt(*resolved.refused, target, what + ": extras.material " + resolved.why);
        return nullptr;
    }
    fs::path file = resolved.path;
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) {
        error(DiagnosticCode::GltfMissingMaterial,
              what + ": material file " + file.string() + " not found; using the default");
        return nullptr;
    }
    return mAssets.material(file.string());
}

std::shared_ptr<Material> GltfReader::pbrMaterial(const tinygltf::Material& gltf, int index) {
    auto material = std::make_shared<Material>();
    material->name = gltf.name.empty() ? "Material " + std::to_string(index) : gltf.name;
    material->effect = mAssets.builtinEffect("Default");
    if (gltf.alphaMode == "BLEND") {
        // Until a transparent built-in exists, blended materials draw opaque.
        auto transparent = mAssets.builtinEffect("DefaultTransparent");
        if (transparent && transparent->effect) material->effect = transparent;
    }
    const auto& pbr = gltf.pbrMetallicRoughness;
    if (pbr.baseColorFactor.size() == 4)
        material->setColor("_Color", glm::vec4(pbr.baseColorFactor[0], pbr.baseColorFactor[1],
                                               pbr.baseColorFactor[2], pbr.baseColorFactor[3]));
    if (auto texture = textureFor(pbr.baseColorTexture.index, ColorSpace::Srgb))
        material->setTexture("_MainTex", texture);
    if (auto texture = textureFor(gltf.normalTexture.index, ColorSpace::Linear))
        material->setTexture("_BumpMap", texture);
    if (gltf.emissiveFactor.size() == 3)
        material->setColor("_Emission", glm::vec4(toVec3(gltf.emissiveFactor), 1.0f));
    material->setFloat("_Roughness", float(pbr.roughnessFactor));
    return material;
}

std::shared_ptr<Texture> GltfReader::textureFor(int textureIndex, ColorSpace colorSpace) {
    if (textureIndex < 0) return nullptr;
    auto key = std::make_pair(textureIndex, colorSpace);
    if (auto it = mTextures.find(key); it != mTextures.end()) return it->second;
    std::shared_ptr<Texture>& texture = mTextures[key];
    int source = size_t(textureIndex) < mModel.textures.size()
                     ? mModel.textures[size_t(textureIndex)].source
                     : -1;
    if (source < 0 || size_t(source) >= mModel.images.size()) {
        error(DiagnosticCode::TextureNotFound,
              "texture " + std::to_string(textureIndex) + " has no image");
        return nullptr;
    }
    const tinygltf::Image& image = mModel.images[size_t(source)];
    // Images that failed to load or decode were reported when the file was read.
    if (image.width <= 0 || image.height <= 0 ||
        image.image.size() != size_t(image.width) * size_t(image.height) * 4)
        return nullptr;
    texture = std::make_shared<Texture>();
    texture->path = mPath + "#image" + std::to_string(source);
    texture->colorSpace = colorSpace;
    texture->faces.push_back(Image{image.width, image.height, image.image});
    return texture;
}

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

// tinygltf reports several problems in one string, a line each. A missing image file comes
// as two lines ("File not found : x.png", "Failed to load external 'uri' for image[0] ...");
// they become one texture.not_found, as the image only costs its texture. A URI that was
// refused is already reported (path.*): what tinygltf says of it is dropped.
void reportTinyGltf(const std::string& text, Severity severity, const LoadContext& state) {
    std::vector<std::string> lines;
    std::istringstream stream(text);
    for (std::string line; std::getline(stream, line);)
        if (!line.empty()) lines.push_back(line);
    auto missingImage = [&](size_t i) {
        return i < lines.size() && lines[i].find("for image[") != std::string::npos &&
               lines[i].find("Failed to load external") != std::string::npos;
    };
    auto report = [&](DiagnosticCode code, Severity s, std::string message) {
        state.problems->push_back(
            makeDiagnostic(code, s, state.file, {}, 0, 0, std::move(message)));
    };
    const std::string kNotFound = "File not found : ";
    for (size_t i = 0; i < lines.size(); ++i) {
        bool notFound = lines[i].rfind(kNotFound, 0) == 0;
        if (notFound && state.refused.count(lines[i].substr(kNotFound.size()))) {
            i += missingImage(i + 1);
        } else if (lines[i].find(" : see above") != std::string::npos) {
            i += missingImage(i + 1);
        } else if (notFound && missingImage(i + 1)) {
            report(DiagnosticCode::TextureNotFound, Severity::Error,
                   lines[i + 1] + ": " + lines[i]);
            ++i;
        } else if (missingImage(i)) {
            report(DiagnosticCode::TextureNotFound, Severity::Error, lines[i]);
        } else {
            report(DiagnosticCode::GltfParse, severity, lines[i]);
        }
    }
}

// The JSON of a .gltf file, or the JSON chunk of a .glb one (empty when there is none).
std::string_view gltfJson(const std::string& path, const std::string& bytes) {
    if (!isBinaryGltf(path, bytes)) return bytes;
    if (bytes.size() < 20 || bytes.compare(16, 4, "JSON") != 0) return {};
    uint32_t length = 0;
    std::memcpy(&length, bytes.data() + 12, 4);
    return std::string_view(bytes).substr(20, length);
}

// The JSON before tinygltf sees it: not nested past the limit (tinygltf's reader recurses),
// and every file it names inside the project. A document nlohmann cannot read is left to
// tinygltf, which says why.
bool checkDocument(LoadContext& state, nlohmann::json& document) {
    if (std::optional<TextPosition> at = jsonTooDeep(state.text, limits::kJsonDepth)) {
        state.problems->push_back(makeDiagnostic(DiagnosticCode::LimitDepth, Severity::Error,
                                                 state.file, state.text, at->line, at->column,
                                                 "arrays and objects nest deeper than " +
                                                     std::to_string(limits::kJsonDepth) +
                                                     " levels"));
        return false;
    }
    document = nlohmann::json::parse(state.text, nullptr, /*allow_exceptions=*/false);
    if (document.is_object()) checkReferences(document, state);
    return true;
}

bool parseModel(const std::string& path, const std::string& bytes, tinygltf::Model& model,
                nlohmann::json& document, std::vector<Diagnostic>& problems) {
    size_t before = problems.size();
    LoadContext state{path, gltfJson(path, bytes), &problems, {}, {}};
    if (!checkDocument(state, document)) return false;
    tinygltf::TinyGLTF parser;
    parser.SetImageLoader(&decodeGltfImage, &state);
    parser.SetFsCallbacks(
        {&allowedFileExists, &checkedFilePath, &readAllowedFile, &writeNothing, &state});
    std::string err, warn, base = fs::path(path).parent_path().string();
    auto data = reinterpret_cast<const unsigned char*>(bytes.data());
    bool ok = false;
    try {
        if (isBinaryGltf(path, bytes))
            ok = parser.LoadBinaryFromMemory(&model, &err, &warn, data, unsigned(bytes.size()),
                                             base);
        else
            ok = parser.LoadASCIIFromString(&model, &err, &warn, bytes.data(),
                                            unsigned(bytes.size()), base);
    } catch (const std::exception& e) {  // tinygltf's JSON library may throw
        err += std::string("glTF parser failed: ") + e.what();
        ok = false;
    }
    reportTinyGltf(warn, Severity::Warning, state);
    reportTinyGltf(err, Severity::Error, state);
    if (!ok && !hasErrors({problems.begin() + long(before), problems.end()}))
        problems.push_back(makeDiagnostic(DiagnosticCode::GltfParse, Severity::Error, path, {}, 0,
                                          0, "not a readable glTF file"));
    return ok;
}

}  // namespace

std::unique_ptr<Scene> loadGltfScene(const std::string& path, AssetCache& assets,
                                     std::vector<Diagnostic>& problems) {
    if (!checkOpenedFile(path, problems)) return nullptr;
    std::optional<std::string> bytes =
        readContentFile(path, limits::kSceneFileBytes, "glTF file", problems);
    if (!bytes) return nullptr;
    tinygltf::Model model;
    nlohmann::json document;  // the raw JSON, as tinygltf read it (null if unreadable)
    bool parsed = parseModel(path, *bytes, model, document, problems);
    validateGltf(path, document, parsed ? &model : nullptr, problems);  // docs/gltf.md
    if (!parsed) return nullptr;
    return GltfReader(path, gltfJson(path, *bytes), model, assets, problems).read();
}

}  // namespace loom
