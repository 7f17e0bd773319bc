// glTF accessors decoded for the loader and the validator alike (gltf_accessor.h). Every
// index and byte range comes from the file: each is checked, without multiplying first,
// before a byte is read or a value allocated.
#include "gltf/gltf_accessor.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cstring>

namespace loom::gltf {
namespace {

// More elements than this in one accessor is a broken count, not a mesh.
constexpr size_t kMaxElements = size_t(1) << 28;

std::string accessorPointer(int index) {
    return "/accessors/" + std::to_string(index);
}

// One component as stored, of a type isComponentType() accepted.
double readComponent(const uint8_t* p, int componentType) {
    auto load = [p](auto value) {
        std::memcpy(&value, p, sizeof(value));
        return double(value);
    };
    switch (componentType) {
        case TINYGLTF_COMPONENT_TYPE_BYTE: return load(int8_t{});
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return load(uint8_t{});
        case TINYGLTF_COMPONENT_TYPE_SHORT: return load(int16_t{});
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return load(uint16_t{});
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return load(uint32_t{});
        default: return load(float{});
    }
}

// Element `i` of an accessor or a sparse block lives at `first + i * stride`.
struct ElementSpan {
    const uint8_t* first = nullptr;
    size_t stride = 0;
};

// `count` elements of `elementSize` bytes from `byteOffset` in bufferView `viewIndex`, the
// view's byteStride apart (`viewStride`) or packed (a sparse block's). `at`: the pointer of
// what names the view ("/accessors/2", "/accessors/2/sparse/values").
std::optional<ElementSpan> span(const tinygltf::Model& model, int viewIndex, size_t byteOffset,
                                size_t count, size_t elementSize, bool viewStride,
                                const std::string& at, AccessorProblem& problem) {
    std::string view = "bufferView " + std::to_string(viewIndex);
    std::string viewAt = "/bufferViews/" + std::to_string(viewIndex);
    if (viewIndex < 0 || size_t(viewIndex) >= model.bufferViews.size()) {
        problem = {at + "/bufferView", view + " does not exist"};
        return std::nullopt;
    }
    const tinygltf::BufferView& v = model.bufferViews[size_t(viewIndex)];
    if (v.buffer < 0 || size_t(v.buffer) >= model.buffers.size()) {
        problem = {viewAt + "/buffer", view + " names a missing buffer"};
        return std::nullopt;
    }
    const std::vector<unsigned char>& data = model.buffers[size_t(v.buffer)].data;
    if (v.byteOffset > data.size() || v.byteLength > data.size() - v.byteOffset) {
        problem = {viewAt, view + " runs past the end of its buffer"};
        return std::nullopt;
    }
    size_t stride = viewStride && v.byteStride != 0 ? v.byteStride : elementSize;
    if (stride < elementSize) {
        problem = {viewAt + "/byteStride",
                   "byteStride " + std::to_string(stride) + " is smaller than an element"};
        return std::nullopt;
    }
    bool fits = byteOffset <= v.byteLength &&
                (count == 0 || (elementSize <= v.byteLength - byteOffset &&
                                (count - 1) <= (v.byteLength - byteOffset - elementSize) / stride));
    if (!fits) {
        problem = {at, std::to_string(count) + " elements at offset " + std::to_string(byteOffset) +
                           " do not fit in " + view + " (" + std::to_string(v.byteLength) +
                           " bytes)"};
        return std::nullopt;
    }
    return ElementSpan{data.data() + v.byteOffset + byteOffset, stride};
}

}  // namespace

bool isComponentType(int componentType) {
    return std::find(kComponentTypes.begin(), kComponentTypes.end(), componentType) !=
           kComponentTypes.end();
}

bool isIndexComponentType(int componentType) {
    return std::find(kIndexComponentTypes.begin(), kIndexComponentTypes.end(), componentType) !=
           kIndexComponentTypes.end();
}

double normalizedValue(double stored, int componentType) {
    switch (componentType) {
        case TINYGLTF_COMPONENT_TYPE_BYTE: return std::max(stored / 127.0, -1.0);
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return stored / 255.0;
        case TINYGLTF_COMPONENT_TYPE_SHORT: return std::max(stored / 32767.0, -1.0);
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return stored / 65535.0;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return stored / 4294967295.0;
        default: return stored;
    }
}

// [SECTION] Opening
std::optional<AccessorData> AccessorData::open(const tinygltf::Model& model, int index,
                                               AccessorProblem& problem, int components) {
    if (index < 0 || size_t(index) >= model.accessors.size()) {
        problem = {"", "it does not exist"};
        return std::nullopt;
    }
    const tinygltf::Accessor& accessor = model.accessors[size_t(index)];
    std::string at = accessorPointer(index);
    AccessorData r;
    r.count = accessor.count;
    r.componentType = accessor.componentType;
    r.components = tinygltf::GetNumComponentsInType(uint32_t(accessor.type));
    r.normalized = accessor.normalized;
    if (!isComponentType(r.componentType)) {
        problem = {at + "/componentType",
                   "invalid component type " + std::to_string(r.componentType)};
        return std::nullopt;
    }
    if (r.components <= 0 || (components != 0 && r.components != components)) {
        problem = {at + "/type", std::to_string(r.components) + " components, expected " +
                                     (components != 0 ? std::to_string(components) : "1 to 16")};
        return std::nullopt;
    }
    if (r.count > kMaxElements) {
        problem = {at + "/count", "impossible count " + std::to_string(r.count)};
        return std::nullopt;
    }
    r.mComponentSize = size_t(tinygltf::GetComponentSizeInBytes(uint32_t(r.componentType)));
    if (!r.openBase(model, accessor, index, problem)) return std::nullopt;
    if (accessor.sparse.isSparse && !r.openSparse(model, accessor, index, problem))
        return std::nullopt;
    return r;
}

bool AccessorData::openBase(const tinygltf::Model& model, const tinygltf::Accessor& accessor,
                            int index, AccessorProblem& problem) {
    if (accessor.bufferView < 0) return true;
    auto elements =
        span(model, accessor.bufferView, accessor.byteOffset, count,
             mComponentSize * size_t(components), true, accessorPointer(index), problem);
    if (!elements) return false;
    mFirst = elements->first;
    mStride = elements->stride;
    return true;
}

// glTF 2.0 §3.6.2.3: at least one substitution, at unsigned indices below the count, the
// indices and the values packed in their bufferViews.
bool AccessorData::openSparse(const tinygltf::Model& model, const tinygltf::Accessor& accessor,
                              int index, AccessorProblem& problem) {
    const auto& sparse = accessor.sparse;
    std::string at = accessorPointer(index) + "/sparse";
    int indexType = sparse.indices.componentType;
    if (sparse.count < 1 || !isIndexComponentType(indexType)) {
        problem = {at + (sparse.count < 1 ? "/count" : "/indices/componentType"),
                   "malformed sparse block"};
        return false;
    }
    size_t n = size_t(sparse.count);
    size_t indexSize = size_t(tinygltf::GetComponentSizeInBytes(uint32_t(indexType)));
    size_t elementSize = mComponentSize * size_t(components);
    auto indices =
        span(model, sparse.indices.bufferView, size_t(std::max(sparse.indices.byteOffset, 0)), n,
             indexSize, false, at + "/indices", problem);
    auto values = indices ? span(model, sparse.values.bufferView,
                                 size_t(std::max(sparse.values.byteOffset, 0)), n, elementSize,
                                 false, at + "/values", problem)
                          : std::nullopt;
    if (!values) return false;
    for (size_t i = 0; i < n; ++i) {
        double target = readComponent(indices->first + i * indexSize, indexType);
        if (target >= double(count)) {
            problem = {at + "/indices",
                       "sparse index " + std::to_string(size_t(target)) + " past its count"};
            return false;
        }
        mSparse[size_t(target)] = values->first + i * elementSize;
    }
    return true;
}

// [SECTION] Reading
const uint8_t* AccessorData::element(size_t i) const {
    auto sparse = mSparse.find(i);
    if (sparse != mSparse.end()) return sparse->second;
    return mFirst ? mFirst + i * mStride : nullptr;
}

void AccessorData::readStored(size_t i, double* out) const {
    const uint8_t* p = element(i);
    for (int c = 0; c < components; ++c)
        out[c] = p ? readComponent(p + size_t(c) * mComponentSize, componentType) : 0.0;
}

void AccessorData::read(size_t i, double* out) const {
    readStored(i, out);
    if (normalized)
        for (int c = 0; c < components; ++c) out[c] = normalizedValue(out[c], componentType);
}

std::vector<double> AccessorData::readAll() const {
    size_t n = size_t(components);
    std::vector<double> values(count * n, 0.0);
    auto fill = [&](size_t i, const uint8_t* p) {
        for (size_t c = 0; c < n; ++c) {
            double v = readComponent(p + c * mComponentSize, componentType);
            values[i * n + c] = normalized ? normalizedValue(v, componentType) : v;
        }
    };
    for (size_t i = 0; mFirst && i < count; ++i) fill(i, mFirst + i * mStride);
    for (const auto& [i, p] : mSparse) fill(i, p);
    return values;
}

std::optional<std::vector<double>> readFloats(const tinygltf::Model& model, int index,
                                              int components, AccessorProblem& problem) {
    std::optional<AccessorData> data = AccessorData::open(model, index, problem, components);
    if (!data) return std::nullopt;
    return data->readAll();
}

std::optional<std::vector<uint32_t>> readIndices(const tinygltf::Model& model, int index,
                                                 AccessorProblem& problem) {
    bool exists = index >= 0 && size_t(index) < model.accessors.size();
    if (exists && !isIndexComponentType(model.accessors[size_t(index)].componentType)) {
        problem = {accessorPointer(index) + "/componentType", "must hold unsigned integers"};
        return std::nullopt;
    }
    std::optional<AccessorData> data = AccessorData::open(model, index, problem, 1);
    if (!data) return std::nullopt;
    std::vector<uint32_t> indices;
    indices.reserve(data->count);
    for (double v : data->readAll()) indices.push_back(uint32_t(v));
    return indices;
}

}  // namespace loom::gltf
