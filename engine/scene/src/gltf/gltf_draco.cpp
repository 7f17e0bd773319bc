// KHR_draco_mesh_compression (gltf_compression.h): a primitive whose extension names a buffer
// view of Draco bytes and, for each attribute, the Draco attribute that holds it. Decoded with
// libdraco; the points and faces it gives must be what the primitive's accessors say, and
// they are written into a buffer of their own that those accessors then read, as plain data.
//
// What the file claims is checked before libdraco runs: the view's bytes lie in its buffer,
// the accessors exist with a type Loom reads, their data fits the file's decoding budget, the
// triangles the scene's limit. libdraco allocates what its own bitstream says (it checks that
// against the bytes it is given); what it returns is checked against the claims.
#include <draco/compression/decode.h>
#include <nlohmann/json.hpp>

#include <cstring>
#include <map>

#include "engine/limits.h"
#include "gltf/gltf_compression.h"

namespace loom::gltf::compression_detail {
namespace {

using Json = nlohmann::json;

// An index into a list of `size`, or -1.
int indexIn(const Json* value, size_t size) {
    if (!value || !value->is_number_integer()) return -1;
    int64_t v = value->is_number_unsigned()
                    ? int64_t(std::min<uint64_t>(value->get<uint64_t>(), 1u << 31))
                    : value->get<int64_t>();
    return v >= 0 && uint64_t(v) < size ? int(v) : -1;
}

// The bufferView of an accessor whose Draco data did not decode: one no file has.
constexpr int kUndecoded = INT32_MAX;

// One attribute to fill: the accessor, and the Draco attribute's unique id.
struct Target {
    std::string name;
    int accessor = -1;
    uint32_t dracoId = 0;
};

class DracoDecoder {
public:
    explicit DracoDecoder(Decoding& d) : mD(d) {}
    void run();

private:
    bool decodePrimitive(int mesh, int p, const Json& primitive, const Json& ext,
                         const std::string& at);
    bool claims(const std::vector<Target>& targets, int indices, const std::string& at);
    bool write(const draco::Mesh& decoded, const std::vector<Target>& targets, int indices,
               const std::string& at);
    template <typename T>
    bool convertAttribute(const draco::PointAttribute& attribute, size_t points, int components,
                          uint8_t* out);

    Decoding& mD;
    size_t mTriangles = 0;  // claimed by the Draco primitives so far
};

void DracoDecoder::run() {
    const Json* meshes = member(mD.document, "meshes");
    size_t n = meshes && meshes->is_array() ? std::min(meshes->size(), mD.model.meshes.size()) : 0;
    for (size_t m = 0; m < n; ++m) {
        const Json* primitives = member((*meshes)[m], "primitives");
        size_t count = primitives && primitives->is_array()
                           ? std::min(primitives->size(), mD.model.meshes[m].primitives.size())
                           : 0;
        for (size_t p = 0; p < count; ++p) {
            const Json& primitive = (*primitives)[p];
            const Json* extensions = member(primitive, "extensions");
            const Json* ext =
                extensions ? member(*extensions, "KHR_draco_mesh_compression") : nullptr;
            if (!ext) continue;
            std::string at = "/meshes/" + std::to_string(m) + "/primitives/" + std::to_string(p);
            // tinygltf read it without its indices (tinygltfJson): they are given back.
            int indices = indexIn(member(primitive, "indices"), mD.model.accessors.size());
            mD.model.meshes[m].primitives[p].indices = indices;
            if (decodePrimitive(int(m), int(p), primitive, *ext, at)) continue;
            // Not decoded: its accessors hold no data (not the zeros an accessor without a
            // bufferView reads), so the validator does not check them as data either.
            mD.result.failed.insert({int(m), int(p)});
            tinygltf::Primitive& read = mD.model.meshes[m].primitives[p];
            std::vector<int> accessors{read.indices};
            for (const auto& [name, accessor] : read.attributes) accessors.push_back(accessor);
            for (int a : accessors)
                if (a >= 0 && size_t(a) < mD.model.accessors.size() &&
                    mD.model.accessors[size_t(a)].bufferView < 0)
                    mD.model.accessors[size_t(a)].bufferView = kUndecoded;
        }
    }
}

bool DracoDecoder::decodePrimitive(int mesh, int p, const Json& primitive, const Json& ext,
                                   const std::string& at) {
    std::string extAt = at + "/extensions/KHR_draco_mesh_compression";
    if (!ext.is_object()) {
        mD.fail(extAt, "must be an object");
        return false;
    }
    int view = indexIn(member(ext, "bufferView"), mD.model.bufferViews.size());
    if (view < 0) {
        mD.fail(extAt + "/bufferView", "must name one of the file's bufferViews");
        return false;
    }
    const Json* dracoAttributes = member(ext, "attributes");
    const Json* attributes = member(primitive, "attributes");
    if (!dracoAttributes || !dracoAttributes->is_object() || !attributes ||
        !attributes->is_object()) {
        mD.fail(extAt + "/attributes", "must be an object naming the primitive's attributes");
        return false;
    }
    std::vector<Target> targets;
    for (auto it = dracoAttributes->begin(); it != dracoAttributes->end(); ++it) {
        std::string where = extAt + "/attributes/" + it.key();
        const Json& id = it.value();
        if (!id.is_number_integer() || id.get<int64_t>() < 0 ||
            id.get<int64_t>() > int64_t(UINT32_MAX)) {
            mD.fail(where, "must be a Draco attribute id, a whole number from 0 up");
            return false;
        }
        int accessor = indexIn(member(*attributes, it.key().c_str()), mD.model.accessors.size());
        if (accessor < 0) {
            mD.fail(where, "the primitive has no readable " + it.key() + " accessor for it");
            return false;
        }
        targets.push_back({it.key(), accessor, uint32_t(id.get<int64_t>())});
    }
    const tinygltf::Primitive& read = mD.model.meshes[size_t(mesh)].primitives[size_t(p)];
    int mode = read.mode < 0 ? TINYGLTF_MODE_TRIANGLES : read.mode;
    if (mode != TINYGLTF_MODE_TRIANGLES || read.indices < 0) {
        mD.fail(at, "a Draco primitive is drawn as indexed triangles (mode 4, with indices)");
        return false;
    }
    if (!claims(targets, read.indices, at)) return false;
    const tinygltf::BufferView& v = mD.model.bufferViews[size_t(view)];
    const std::vector<unsigned char>* data =
        v.buffer >= 0 && size_t(v.buffer) < mD.model.buffers.size()
            ? &mD.model.buffers[size_t(v.buffer)].data
            : nullptr;
    if (!data || v.byteOffset > data->size() || v.byteLength > data->size() - v.byteOffset) {
        mD.fail(extAt + "/bufferView",
                "bufferView " + std::to_string(view) + " does not lie inside its buffer's data");
        return false;
    }
    draco::DecoderBuffer buffer;
    buffer.Init(reinterpret_cast<const char*>(data->data() + v.byteOffset), v.byteLength);
    draco::Decoder decoder;
    auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
    if (!decoded.ok() || !decoded.value()) {
        mD.fail(extAt, "the Draco data does not decode (" +
                           std::string(decoded.status().error_msg_string()) + ")");
        return false;
    }
    return write(*decoded.value(), targets, read.indices, at);
}

// What the accessors claim: readable types, counts within reason, their bytes within the
// file's budget and the triangles within the scene's, before libdraco allocates anything.
bool DracoDecoder::claims(const std::vector<Target>& targets, int indices, const std::string& at) {
    size_t bytes = 0;
    for (const Target& t : targets) {
        auto layout = accessorLayout(mD.model, t.accessor);
        if (!layout) {
            mD.fail("/accessors/" + std::to_string(t.accessor),
                    "is not of a type a Draco attribute decodes to");
            return false;
        }
        size_t count = mD.model.accessors[size_t(t.accessor)].count;
        if (count > (size_t(1) << 28)) {
            mD.fail("/accessors/" + std::to_string(t.accessor) + "/count", "impossible count");
            return false;
        }
        bytes += count * size_t(layout->first * layout->second);
    }
    const tinygltf::Accessor& index = mD.model.accessors[size_t(indices)];
    bool indexType = index.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
                     index.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ||
                     index.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    if (!indexType || index.type != TINYGLTF_TYPE_SCALAR || index.count % 3 != 0 ||
        index.count > (size_t(1) << 28)) {
        mD.fail("/accessors/" + std::to_string(indices),
                "a Draco primitive's indices are whole triangles of unsigned integers");
        return false;
    }
    if (mTriangles + index.count / 3 > limits::kSceneTriangles) {
        mD.fail(at,
                std::to_string(index.count / 3) + " more triangles would pass the scene's " +
                    "limit of " + std::to_string(limits::kSceneTriangles) + "; not decoded",
                DiagnosticCode::LimitTriangles);
        return false;
    }
    mTriangles += index.count / 3;
    bytes += index.count * size_t(tinygltf::GetComponentSizeInBytes(uint32_t(index.componentType)));
    return mD.take(bytes, at);
}

template <typename T>
bool DracoDecoder::convertAttribute(const draco::PointAttribute& attribute, size_t points,
                                    int components, uint8_t* out) {
    T value[16];
    for (size_t i = 0; i < points; ++i) {
        draco::AttributeValueIndex index = attribute.mapped_index(draco::PointIndex(uint32_t(i)));
        if (index.value() >= attribute.size() ||
            !attribute.ConvertValue<T>(index, int8_t(components), value))
            return false;
        std::memcpy(out + i * sizeof(T) * size_t(components), value,
                    sizeof(T) * size_t(components));
    }
    return true;
}

// The decoded points and faces into a new buffer, a bufferView per accessor.
bool DracoDecoder::write(const draco::Mesh& decoded, const std::vector<Target>& targets,
                         int indices, const std::string& at) {
    size_t points = decoded.num_points(), faces = decoded.num_faces();
    tinygltf::Buffer buffer;
    std::vector<std::pair<int, std::pair<size_t, size_t>>> views;  // accessor -> offset, length
    for (const Target& t : targets) {
        const tinygltf::Accessor& accessor = mD.model.accessors[size_t(t.accessor)];
        std::string where = "/accessors/" + std::to_string(t.accessor);
        if (accessor.count != points) {
            mD.fail(where + "/count", "says " + std::to_string(accessor.count) +
                                          " elements; the Draco data has " +
                                          std::to_string(points) + " points");
            return false;
        }
        const draco::PointAttribute* attribute = decoded.GetAttributeByUniqueId(t.dracoId);
        auto [components, size] = *accessorLayout(mD.model, t.accessor);
        if (!attribute || attribute->num_components() != components) {
            mD.fail(at + "/extensions/KHR_draco_mesh_compression/attributes/" + t.name,
                    "no Draco attribute " + std::to_string(t.dracoId) + " of " +
                        std::to_string(components) + " components");
            return false;
        }
        size_t offset = (buffer.data.size() + 3) / 4 * 4,
               length = points * size_t(components * size);
        buffer.data.resize(offset + length);
        uint8_t* out = buffer.data.data() + offset;
        bool ok = false;
        switch (accessor.componentType) {
            case TINYGLTF_COMPONENT_TYPE_BYTE:
                ok = convertAttribute<int8_t>(*attribute, points, components, out);
                break;
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
                ok = convertAttribute<uint8_t>(*attribute, points, components, out);
                break;
            case TINYGLTF_COMPONENT_TYPE_SHORT:
                ok = convertAttribute<int16_t>(*attribute, points, components, out);
                break;
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
                ok = convertAttribute<uint16_t>(*attribute, points, components, out);
                break;
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
                ok = convertAttribute<uint32_t>(*attribute, points, components, out);
                break;
            default: ok = convertAttribute<float>(*attribute, points, components, out); break;
        }
        if (!ok) {
            mD.fail(where, "the Draco attribute does not convert to the accessor's type");
            return false;
        }
        views.push_back({t.accessor, {offset, length}});
    }
    const tinygltf::Accessor& index = mD.model.accessors[size_t(indices)];
    if (index.count != faces * 3) {
        mD.fail("/accessors/" + std::to_string(indices) + "/count",
                "says " + std::to_string(index.count) + " indices; the Draco data has " +
                    std::to_string(faces) + " triangles");
        return false;
    }
    size_t size = size_t(tinygltf::GetComponentSizeInBytes(uint32_t(index.componentType)));
    size_t offset = (buffer.data.size() + 3) / 4 * 4;
    buffer.data.resize(offset + faces * 3 * size);
    for (size_t f = 0; f < faces; ++f) {
        const draco::Mesh::Face& face = decoded.face(draco::FaceIndex(uint32_t(f)));
        for (size_t c = 0; c < 3; ++c) {
            uint32_t value = face[c].value();
            if (size < 4 && value >= (uint32_t(1) << (8 * size))) {
                mD.fail("/accessors/" + std::to_string(indices) + "/componentType",
                        "index " + std::to_string(value) + " does not fit");
                return false;
            }
            std::memcpy(buffer.data.data() + offset + (f * 3 + c) * size, &value, size);
        }
    }
    views.push_back({indices, {offset, faces * 3 * size}});
    int bufferIndex = int(mD.model.buffers.size());
    mD.model.buffers.push_back(std::move(buffer));
    for (const auto& [accessor, range] : views) {
        tinygltf::BufferView view;
        view.buffer = bufferIndex;
        view.byteOffset = range.first;
        view.byteLength = range.second;
        tinygltf::Accessor& a = mD.model.accessors[size_t(accessor)];
        a.bufferView = int(mD.model.bufferViews.size());
        a.byteOffset = 0;
        a.sparse.isSparse = false;
        mD.model.bufferViews.push_back(view);
        if (accessor != indices) mD.result.fromDraco.insert(accessor);
    }
    return true;
}

}  // namespace

void decodeDraco(Decoding& decoding) {
    DracoDecoder(decoding).run();
}

}  // namespace loom::gltf::compression_detail
