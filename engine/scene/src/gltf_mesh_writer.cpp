// Saving meshes and materials (gltf_save.h): a node's primitives get the `.mat` its renderers
// draw with; a new node draws its source mesh, or a copy of it with other materials; geometry
// made in code is written as a new buffer, `<scene stem>.editor.bin`, beside the file.
#include <glm/geometric.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>

#include "engine/content_file.h"
#include "engine/limits.h"
#include "engine/material.h"
#include "gltf_save.h"

namespace loom::gltfsave {

namespace fs = std::filesystem;
using gltfjson::floatNumber;
using gltfjson::indexValue;

namespace {

constexpr int kFloat = 5126, kUnsignedShort = 5123, kUnsignedInt = 5125;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;

// As the asset cache keys its materials.
std::string assetKey(const fs::path& path) {
    std::error_code ec;
    fs::path canonical = fs::weakly_canonical(fs::absolute(path), ec);
    return ec ? path.string() : canonical.string();
}

bool isMatFile(const std::shared_ptr<Material>& material) {
    return material && !material->path.empty() && fs::path(material->path).extension() == ".mat";
}

Json& arrayAt(Json& root, const std::string& key) {
    Json& list = slot(root, key);
    if (!list.is_array()) list = Json::array();
    return list;
}

}  // namespace

// [SECTION] Materials
std::string SceneWriter::linkedMaterial(long long index) const {
    const Json* materials = member(mRoot, "materials");
    if (index < 0 || !materials || !materials->is_array() || size_t(index) >= materials->size())
        return "";
    const Json* extras = member((*materials)[size_t(index)], "extras");
    const Json* link = extras ? member(*extras, "material") : nullptr;
    return link && link->is_string() ? assetKey(mDir / link->get<std::string>()) : "";
}

// A glTF material that names `material`'s file: the first there is, or a new one.
long long SceneWriter::materialIndexFor(const Material& material) {
    std::string key = assetKey(material.path);
    const Json* materials = member(mRoot, "materials");
    size_t count = materials && materials->is_array() ? materials->size() : 0;
    for (size_t i = 0; i < count; ++i)
        if (linkedMaterial((long long)i) == key) return (long long)i;
    std::string name =
        material.name.empty() ? fs::path(material.path).stem().string() : material.name;
    std::string relative = fs::relative(key, fs::absolute(mDir)).generic_string();
    Json& list = arrayAt(mRoot, "materials");
    list.push_back({{"name", name}, {"extras", {{"material", relative}}}});
    return (long long)list.size() - 1;
}

// A primitive drawn with another `.mat` than its glTF material names points at one that
// names it. A material made in code (or mapped from glTF PBR) leaves the primitive as it is.
void SceneWriter::retarget(Json& primitive, const MeshRenderer& r) {
    if (!isMatFile(r.material)) return;
    const Json* current = member(primitive, "material");
    if (current && linkedMaterial(indexValue(*current)) == assetKey(r.material->path)) return;
    long long index = materialIndexFor(*r.material);
    slot(primitive, "material") = index;
}

// Whether some renderer drawn with the primitive's glTF material casts shadows
// (writeMaterialShadowFlags).
void SceneWriter::noteCaster(const Json& primitive, const MeshRenderer& r) {
    const Json* index = member(primitive, "material");
    if (index && indexValue(*index) >= 0) mMaterialCasts[indexValue(*index)] |= r.castShadows;
}

// A glTF material none of whose objects casts shadows says so in its extras (castShadows:
// false), beside the nodes' own flags: a tool that merges the nodes into one, as gltfpack does,
// drops the nodes' extras but keeps the materials' (docs/gltf.md). The loader reads it first and
// a node's flag over it. Written only where it changes, so an unchanged scene keeps its bytes.
void SceneWriter::writeMaterialShadowFlags() {
    if (!mRoot.contains("materials") || !mRoot["materials"].is_array()) return;
    Json& materials = mRoot["materials"];
    for (auto [index, casts] : mMaterialCasts) {
        if (size_t(index) >= materials.size() || !materials[size_t(index)].is_object()) continue;
        Json& entry = materials[size_t(index)];
        const Json* extras = member(entry, "extras");
        const Json* flag = extras ? member(*extras, "castShadows") : nullptr;
        bool written = flag && flag->is_boolean() && !flag->get<bool>();
        if (casts == !written) continue;
        if (!casts) {
            extrasOf(entry)["castShadows"] = false;
        } else {
            entry["extras"].erase("castShadows");
            if (entry["extras"].empty()) entry.erase("extras");
        }
    }
}

// [SECTION] Meshes
long long SceneWriter::meshFor(const Node& n, bool fresh, long long current) {
    if (n.renderers.empty()) return current;
    const Json* meshes = member(mRoot, "meshes");
    long long source = n.sourceMesh;
    if (source < 0 || !meshes || !meshes->is_array() || size_t(source) >= meshes->size())
        source = -1;
    Json built = source >= 0 ? (*meshes)[size_t(source)] : Json::object();
    if (source < 0) {
        std::string name = n.renderers.front().mesh ? n.renderers.front().mesh->name : "";
        built = {{"name", name.empty() ? n.name : name}, {"primitives", Json::array()}};
    }
    Json& primitives = built["primitives"];
    for (const MeshRenderer& r : n.renderers) {
        if (source >= 0 && r.sourcePrimitive >= 0 &&
            size_t(r.sourcePrimitive) < primitives.size()) {
            Json& primitive = primitives[size_t(r.sourcePrimitive)];
            if (r.mesh && r.mesh->revision != 0) writePlainly(primitive, r, n);
            retarget(primitive, r);
            noteCaster(primitive, r);
        } else if (r.mesh) {
            if (std::optional<Json> primitive = geometryPrimitive(r, n)) {
                noteCaster(*primitive, r);
                primitives.push_back(std::move(*primitive));
            }
        }
    }
    if (primitives.empty()) return -1;
    // The lists are taken again: a material or a buffer added to the root moved them.
    Json& list = arrayAt(mRoot, "meshes");
    if (source >= 0 && built == list[size_t(source)]) return source;
    if (source >= 0 && !fresh && mMeshUsers[source] == 1) {
        list[size_t(source)] = std::move(built);  // only this node draws it: edited in place
        return source;
    }
    list.push_back(std::move(built));
    return (long long)list.size() - 1;
}

// A loaded primitive whose vertices changed since the load (Mesh::revision): its geometry is
// written anew, plainly, into the editor buffer, and a compression extension that held the old
// one is dropped (its bytes stay in their buffer, unused). An unedited primitive, compressed or
// not, keeps the accessors and bytes it had.
void SceneWriter::writePlainly(Json& primitive, const MeshRenderer& r, const Node& n) {
    std::optional<Json> plain = geometryPrimitive(r, n);
    if (!plain) return;
    primitive["attributes"] = (*plain)["attributes"];
    slot(primitive, "indices") = (*plain)["indices"];
    primitive.erase("mode");  // a triangle list now
    if (primitive.contains("extensions") && primitive["extensions"].is_object()) {
        primitive["extensions"].erase("KHR_draco_mesh_compression");
        if (primitive["extensions"].empty()) primitive.erase("extensions");
    }
}

// A primitive of geometry made in code, drawn with the renderer's `.mat` (or the default).
std::optional<Json> SceneWriter::geometryPrimitive(const MeshRenderer& r, const Node& n) {
    const Mesh& mesh = *r.mesh;
    if (mesh.vertices.empty() || mesh.indices.size() < 3) {
        warn(DiagnosticCode::GltfBadMesh,
             "node '" + n.name + "': mesh '" + mesh.name + "' has no triangles; not saved");
        return std::nullopt;
    }
    if (*std::max_element(mesh.indices.begin(), mesh.indices.end()) >= mesh.vertices.size()) {
        refuse(DiagnosticCode::GltfBadAccessor,
               "node '" + n.name + "': mesh '" + mesh.name + "' has an index past its vertices");
        return std::nullopt;
    }
    auto it = mGeometry.find(&mesh);
    if (it == mGeometry.end()) {
        GeometryAccessors written;
        written.attributes = geometryAttributes(mesh);
        std::vector<uint32_t> wide(mesh.indices.begin(),
                                   mesh.indices.end() - std::ptrdiff_t(mesh.indices.size() % 3));
        bool narrow = mesh.vertices.size() <= 65536;
        std::vector<uint16_t> small(wide.begin(), wide.end());
        long long view = narrow ? bufferView(small.data(), small.size() * 2, kElementArrayBuffer)
                                : bufferView(wide.data(), wide.size() * 4, kElementArrayBuffer);
        written.indices =
            accessor(view, narrow ? kUnsignedShort : kUnsignedInt, wide.size(), "SCALAR");
        it = mGeometry.emplace(&mesh, std::move(written)).first;
    }
    Json primitive = {{"attributes", it->second.attributes}, {"indices", it->second.indices}};
    if (isMatFile(r.material)) primitive["material"] = materialIndexFor(*r.material);
    return primitive;
}

// POSITION (with the min and max glTF asks of it), NORMAL, TANGENT and TEXCOORD_0, a
// bufferView each. Tangents that are not unit vectors with w = +-1 are left out: the loader
// makes them again from the UVs.
Json SceneWriter::geometryAttributes(const Mesh& mesh) {
    size_t count = mesh.vertices.size();
    std::vector<float> positions, normals, tangents, uvs;
    glm::vec3 low = mesh.vertices[0].position, high = low;
    bool tangentsValid = true;
    for (const Vertex& v : mesh.vertices) {
        low = glm::min(low, v.position);
        high = glm::max(high, v.position);
        float length = glm::length(v.normal);
        glm::vec3 n = length > 0.0f ? v.normal / length : glm::vec3(0, 0, 1);
        glm::vec3 t(v.tangent);
        tangentsValid = tangentsValid && std::abs(glm::length(t) - 1.0f) < 1e-3f &&
                        std::abs(v.tangent.w) == 1.0f;
        positions.insert(positions.end(), {v.position.x, v.position.y, v.position.z});
        normals.insert(normals.end(), {n.x, n.y, n.z});
        tangents.insert(tangents.end(), {v.tangent.x, v.tangent.y, v.tangent.z, v.tangent.w});
        uvs.insert(uvs.end(), {v.uv0.x, v.uv0.y});
    }
    auto floats = [&](const std::vector<float>& values, const char* type) {
        long long view = bufferView(values.data(), values.size() * 4, kArrayBuffer);
        return accessor(view, kFloat, count, type);
    };
    Json attributes = {{"POSITION", floats(positions, "VEC3")}};
    Json& position = mRoot["accessors"][size_t(attributes["POSITION"].get<long long>())];
    position["min"] = {floatNumber(low.x), floatNumber(low.y), floatNumber(low.z)};
    position["max"] = {floatNumber(high.x), floatNumber(high.y), floatNumber(high.z)};
    attributes["NORMAL"] = floats(normals, "VEC3");
    if (tangentsValid) attributes["TANGENT"] = floats(tangents, "VEC4");
    attributes["TEXCOORD_0"] = floats(uvs, "VEC2");
    return attributes;
}

// [SECTION] The editor buffer
long long SceneWriter::accessor(long long view, int componentType, size_t count, const char* type) {
    Json& accessors = arrayAt(mRoot, "accessors");
    accessors.push_back(
        {{"bufferView", view}, {"componentType", componentType}, {"count", count}, {"type", type}});
    return (long long)accessors.size() - 1;
}

long long SceneWriter::bufferView(const void* data, size_t size, int target) {
    if (!openBuffer()) return -1;
    while (mBuffer.bytes.size() % 4 != 0) mBuffer.bytes.push_back(0);  // aligned for floats
    size_t offset = mBuffer.bytes.size();
    mBuffer.bytes.resize(offset + size);
    std::memcpy(mBuffer.bytes.data() + offset, data, size);
    Json& views = arrayAt(mRoot, "bufferViews");
    views.push_back({{"buffer", mBuffer.index},
                     {"byteOffset", offset},
                     {"byteLength", size},
                     {"target", target}});
    return (long long)views.size() - 1;
}

std::string SceneWriter::bufferName() const {
    return mTarget.stem().string() + ".editor.bin";
}

// The buffer the file already names `<stem>.editor.bin` (an earlier save's), its bytes kept
// so what the earlier save wrote stays where its accessors say; else a new one.
bool SceneWriter::openBuffer() {
    if (mBuffer.index >= 0) return true;
    if (mRefused) return false;
    std::string uri = uriOf(bufferName());
    Json& buffers = arrayAt(mRoot, "buffers");
    for (size_t i = 0; i < buffers.size(); ++i) {
        const Json* at = member(buffers[i], "uri");
        if (!at || !at->is_string() || at->get<std::string>() != uri) continue;
        long long length = indexValue(buffers[i].value("byteLength", Json(-1)));
        std::vector<Diagnostic> why;
        auto bytes = readContentFile(bufferFile(), limits::kSceneFileBytes, "buffer", why);
        if (!bytes || length < 0 || bytes->size() < size_t(length)) {
            refuse(DiagnosticCode::FileUnreadable,
                   bufferFile().string() + " is shorter than the file says, or unreadable");
            return false;
        }
        mBuffer.bytes.assign(bytes->begin(), bytes->begin() + length);
        mBuffer.index = (long long)i;
        return true;
    }
    mBuffer.index = (long long)buffers.size();
    buffers.push_back({{"uri", uri}, {"byteLength", 0}});
    return true;
}

bool SceneWriter::finishBuffer() {
    if (mBuffer.index < 0) return true;
    if (mBuffer.bytes.size() > limits::kSceneFileBytes) {
        refuse(DiagnosticCode::LimitFileSize, bufferFile().string() + " would pass the limit of " +
                                                  std::to_string(limits::kSceneFileBytes) +
                                                  " bytes");
        return false;
    }
    mRoot["buffers"][size_t(mBuffer.index)]["byteLength"] = mBuffer.bytes.size();
    return true;
}

}  // namespace loom::gltfsave
