// The glTF loader's meshes and materials (gltf_loader_internal.h): a mesh's primitives as
// Loom meshes (their attributes and indices read by gltf_accessor.h, strips and fans as
// triangle lists, normals and tangents made when missing), their materials mapped to the
// Default effect or linked to a Loom material (extras.material), and their textures.
#include <glm/gtc/type_ptr.hpp>

#include <cmath>
#include <filesystem>

#include "engine/limits.h"
#include "gltf/gltf_accessor.h"
#include "gltf/gltf_loader_internal.h"

namespace loom::gltf {
namespace fs = std::filesystem;
namespace {

glm::vec3 safeNormal(glm::dvec3 n) {
    double length = glm::length(n);
    return length > 0.0 ? glm::vec3(n / length) : glm::vec3(0.0f, 0.0f, 1.0f);
}

}  // namespace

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
        if (mUndecoded.count({meshIndex, int(p)})) continue;  // its decoding failed, and said so
        std::string what = "mesh \"" + name + "\" primitive " + std::to_string(p);
        std::shared_ptr<Mesh> mesh = buildPrimitive(gltf.primitives[p], what);
        if (!mesh) continue;
        mesh->name = gltf.primitives.size() > 1 ? name + "/" + std::to_string(p) : name;
        std::shared_ptr<Material> material = materialFor(gltf.primitives[p].material);
        checkMaterialReads(gltf.primitives[p], *material, what);
        if (!material->path.empty()) applyStandInTransform(gltf.primitives[p].material, *mesh);
        renderers.push_back({mesh, material, castsWith(gltf.primitives[p].material), true, int(p)});
    }
    return renderers;
}

// A glTF material's extras.castShadows: false says no object drawn with it casts shadows. Loom
// writes it beside the nodes' own flags (gltf_mesh_writer.cpp), so that a tool that merges the
// nodes into one (gltfpack) keeps it; a node's extras.castShadows, read after, wins.
bool GltfReader::castsWith(int materialIndex) {
    if (materialIndex < 0 || size_t(materialIndex) >= mModel.materials.size()) return true;
    const tinygltf::Value* flag =
        extra(mModel.materials[size_t(materialIndex)].extras, "castShadows");
    if (!flag) return true;
    if (flag->IsBool()) return flag->Get<bool>();
    if (mBadCastFlags.insert(materialIndex).second)
        warning(DiagnosticCode::GltfBadExtras, "material " + std::to_string(materialIndex) +
                                                   ": extras.castShadows must be a boolean");
    return true;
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
    // Without TEXCOORD_0 the tangents are still made, perpendicular to the normal: a shader that
    // builds a tangent frame (the Default effect's, for its flat default normal map) would
    // otherwise orthogonalise the default +X tangent against a +X normal into NaN and draw the
    // face black (a pillar whose UVs an optimizer dropped did).
    if (!read->normals || !read->tangents) mesh->generateTangents();
    mesh->computeBounds();
    mesh->revision = 0;
    return mesh;
}

// A Loom material (a `.mat`, effect or graph) reads what its effect's programs name
// (Effect::vertexInputsRead); a primitive without it draws with zeros, flat where the material
// has texture. Tangents are made from TEXCOORD_0 when missing; without it too they are only
// made perpendicular to the normal, pointing nowhere the material meant (an anisotropic
// highlight turns), so a primitive with neither lacks them. (glTF's own materials are the
// validator's: gltf.texcoord.)
void GltfReader::checkMaterialReads(const tinygltf::Primitive& primitive, const Material& material,
                                    const std::string& what) {
    if (material.path.empty() || !material.effect || !material.effect->effect) return;
    auto has = [&](const char* name) { return primitive.attributes.count(name) != 0; };
    for (const std::string& attribute : material.effect->effect->vertexInputsRead()) {
        bool missing = attribute == "TANGENT" ? !has("TANGENT") && !has("TEXCOORD_0")
                                              : !has(attribute.c_str());
        if (!missing) continue;
        std::string file = fs::path(material.path).filename().string();
        warning(DiagnosticCode::GltfMissingAttribute,
                what + ": material \"" + file + "\" reads " + attribute +
                    ", which the primitive does not have" +
                    (attribute == "TANGENT"
                         ? " (nor TEXCOORD_0 to make it from); it draws with tangents that are "
                           "only perpendicular to the normal"
                         : "; it draws with zeros there"));
    }
}

// A Loom material's glTF stand-in (docs/gltf.md) has no texture transform of Loom's making: one
// there is how a tool says it stored the UVs (gltfpack's quantization writes the dequantizing
// KHR_texture_transform on the material's textures). The `.mat` samples UV0 itself, so the
// transform of the stand-in's base colour texture (or, without one, its normal map) is applied
// to the mesh's UV0, and the `.mat` sees the coordinates it was made for.
void GltfReader::applyStandInTransform(int materialIndex, Mesh& mesh) {
    if (materialIndex < 0 || size_t(materialIndex) >= mModel.materials.size()) return;
    const tinygltf::Material& gltf = mModel.materials[size_t(materialIndex)];
    const tinygltf::ExtensionMap* extensions =
        &gltf.pbrMetallicRoughness.baseColorTexture.extensions;
    if (gltf.pbrMetallicRoughness.baseColorTexture.index < 0)
        extensions = &gltf.normalTexture.extensions;
    if (!extensions->count("KHR_texture_transform")) return;
    Material transform;
    setUvTransform(transform, "_T", 0, *extensions);
    auto m = std::get_if<glm::vec4>(&transform.values["_TUV"]);
    auto o = std::get_if<glm::vec4>(&transform.values["_TUVOffset"]);
    if (!m || !o || o->z != 0.0f) return;  // a transform of the second set: not UV0's
    for (Vertex& v : mesh.vertices)
        v.uv0 = glm::vec2(m->x * v.uv0.x + m->y * v.uv0.y + o->x,
                          m->z * v.uv0.x + m->w * v.uv0.y + o->y);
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
    return AttributesRead{normals.has_value(), tangents.has_value()};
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
    setUvTransform(*material, "_MainTex", pbr.baseColorTexture.texCoord,
                   pbr.baseColorTexture.extensions);
    setUvTransform(*material, "_BumpMap", gltf.normalTexture.texCoord,
                   gltf.normalTexture.extensions);
    if (pbr.baseColorFactor.size() == 4)
        material->setColor("_Color", glm::vec4(pbr.baseColorFactor[0], pbr.baseColorFactor[1],
                                               pbr.baseColorFactor[2], pbr.baseColorFactor[3]));
    if (auto texture = textureFor(pbr.baseColorTexture.index, ColorSpace::Srgb))
        material->setTexture("_MainTex", texture);
    if (auto texture = textureFor(gltf.normalTexture.index, ColorSpace::Linear))
        material->setTexture("_BumpMap", texture);
    if (gltf.emissiveFactor.size() == 3) {
        // KHR_materials_emissive_strength scales the factor past 1.
        float strength = 1.0f;
        auto ext = gltf.extensions.find("KHR_materials_emissive_strength");
        const tinygltf::Value* v =
            ext != gltf.extensions.end() ? extra(ext->second, "emissiveStrength") : nullptr;
        if (v && v->IsNumber() && v->GetNumberAsDouble() >= 0.0)
            strength = float(v->GetNumberAsDouble());
        material->setColor("_Emission", glm::vec4(toVec3(gltf.emissiveFactor) * strength, 1.0f));
    }
    material->setFloat("_Roughness", float(pbr.roughnessFactor));
    return material;
}

// KHR_texture_transform on a texture the Default effect samples, and its UV set (the
// extension's texCoord over the texture's own): `<texture>UV` holds the 2 x 2 matrix
// rotation x scale, `<texture>UVOffset` the offset and the set. What is not a number of the
// right shape is left at its default (the validator says so: gltf.type).
void GltfReader::setUvTransform(Material& material, const std::string& texture, int texCoord,
                                const tinygltf::ExtensionMap& extensions) {
    glm::vec2 offset(0.0f), scale(1.0f);
    float rotation = 0.0f;
    auto ext = extensions.find("KHR_texture_transform");
    const tinygltf::Value* transform = ext != extensions.end() ? &ext->second : nullptr;
    auto pair = [&](const char* key, glm::vec2& out) {
        const tinygltf::Value* v = transform ? extra(*transform, key) : nullptr;
        if (v && v->IsArray() && v->ArrayLen() == 2 && v->Get(0).IsNumber() && v->Get(1).IsNumber())
            out = glm::vec2(v->Get(0).GetNumberAsDouble(), v->Get(1).GetNumberAsDouble());
    };
    pair("offset", offset);
    pair("scale", scale);
    if (const tinygltf::Value* v = transform ? extra(*transform, "rotation") : nullptr;
        v && v->IsNumber())
        rotation = float(v->GetNumberAsDouble());
    if (const tinygltf::Value* v = transform ? extra(*transform, "texCoord") : nullptr;
        v && v->IsInt())
        texCoord = v->GetNumberAsInt();
    if (!transform && texCoord <= 0) return;  // the effect's defaults: UV0 as it is
    float c = std::cos(rotation), s = std::sin(rotation);
    // T * R * S with R = (cos sin; -sin cos): the UVs turn counter-clockwise, as the Khronos
    // sample viewer, three.js and Cesium read the extension.
    material.setVector(texture + "UV",
                       glm::vec4(c * scale.x, s * scale.y, -s * scale.x, c * scale.y));
    material.setVector(texture + "UVOffset", glm::vec4(offset, texCoord == 1 ? 1.0f : 0.0f, 0.0f));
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

}  // namespace loom::gltf
