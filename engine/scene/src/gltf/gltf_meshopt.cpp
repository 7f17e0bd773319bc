// EXT_meshopt_compression (gltf_compression.h): a buffer view whose extension names a block of
// compressed bytes in another buffer, decoded with meshoptimizer into the view's own buffer, a
// fallback buffer without data (what gltfpack -c and -cc write). A view whose buffer has data
// of its own is read as it is, as the extension allows.
//
// meshoptimizer asserts its preconditions (a vertex size that is a multiple of 4 up to 256,
// index sizes of 2 or 4, whole triangles, the strides its filters know): they are checked here
// first, with everything the file claims, before a byte is allocated. Its decoders check the
// compressed bytes themselves and return an error for a stream that does not decode.
#include <meshoptimizer.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <map>

#include "engine/limits.h"
#include "gltf/gltf_compression.h"

namespace loom::gltf::compression_detail {
namespace {

using Json = nlohmann::json;

// The best the codecs can do: the vertex codec spends at least 2 bits on 16 bytes of one
// byte column (64:1), the index codecs at least a byte on a triangle or an index.
constexpr size_t kMaxRatio = 64;

enum class Mode { Attributes, Triangles, Indices };
enum class Filter { None, Octahedral, Quaternion, Exponential };

// One compressed view, as its extension says.
struct Block {
    int view = -1;
    std::string at;  // "/bufferViews/3/extensions/EXT_meshopt_compression"
    int buffer = -1;
    size_t byteOffset = 0, byteLength = 0, byteStride = 0, count = 0;
    Mode mode = Mode::Attributes;
    Filter filter = Filter::None;
};

// A whole number from 0 up, or nullopt.
std::optional<size_t> count(const Json* value) {
    if (!value || !value->is_number_integer()) return std::nullopt;
    if (value->is_number_unsigned()) return size_t(value->get<uint64_t>());
    int64_t v = value->get<int64_t>();
    return v < 0 ? std::nullopt : std::optional<size_t>(size_t(v));
}

class MeshoptDecoder {
public:
    explicit MeshoptDecoder(Decoding& d) : mD(d) {}
    void run();

private:
    std::optional<Block> parse(size_t view, const Json& ext);
    bool checkBlock(const Block& b);
    void decode(const Block& b);
    bool decodeInto(const Block& b, uint8_t* out);
    void markFailed(int view);

    Decoding& mD;
    std::set<int> mFailedViews;
};

std::optional<Block> MeshoptDecoder::parse(size_t view, const Json& ext) {
    Block b;
    b.view = int(view);
    b.at = "/bufferViews/" + std::to_string(view) + "/extensions/EXT_meshopt_compression";
    if (!ext.is_object()) {
        mD.fail(b.at, "must be an object");
        return std::nullopt;
    }
    auto required = [&](const char* key, size_t& out) {
        std::optional<size_t> v = count(member(ext, key));
        if (!v) mD.fail(b.at + "/" + key, "must be a whole number from 0 up");
        if (v) out = *v;
        return v.has_value();
    };
    size_t buffer = 0;
    bool ok = required("buffer", buffer) & required("byteLength", b.byteLength) &
              required("byteStride", b.byteStride) & required("count", b.count);
    if (member(ext, "byteOffset")) ok = required("byteOffset", b.byteOffset) && ok;
    b.buffer = buffer < mD.model.buffers.size() ? int(buffer) : -1;
    if (ok && b.buffer < 0) {
        mD.fail(b.at + "/buffer",
                "names buffers[" + std::to_string(buffer) + "], which is not there");
        ok = false;
    }
    static const std::map<std::string, Mode> kModes{{"ATTRIBUTES", Mode::Attributes},
                                                    {"TRIANGLES", Mode::Triangles},
                                                    {"INDICES", Mode::Indices}};
    static const std::map<std::string, Filter> kFilters{{"NONE", Filter::None},
                                                        {"OCTAHEDRAL", Filter::Octahedral},
                                                        {"QUATERNION", Filter::Quaternion},
                                                        {"EXPONENTIAL", Filter::Exponential}};
    const Json* mode = member(ext, "mode");
    if (!mode || !mode->is_string() || !kModes.count(mode->get<std::string>())) {
        mD.fail(b.at + "/mode", "must be \"ATTRIBUTES\", \"TRIANGLES\" or \"INDICES\"");
        ok = false;
    } else {
        b.mode = kModes.at(mode->get<std::string>());
    }
    if (const Json* filter = member(ext, "filter")) {
        if (!filter->is_string() || !kFilters.count(filter->get<std::string>())) {
            mD.fail(b.at + "/filter",
                    "must be \"NONE\", \"OCTAHEDRAL\", \"QUATERNION\" or \"EXPONENTIAL\"");
            ok = false;
        } else {
            b.filter = kFilters.at(filter->get<std::string>());
        }
    }
    return ok ? std::optional<Block>(b) : std::nullopt;
}

// What meshoptimizer asserts, and what the file claims, before anything is allocated.
bool MeshoptDecoder::checkBlock(const Block& b) {
    auto refuse = [&](const std::string& key, const std::string& why) {
        mD.fail(b.at + key, why);
        return false;
    };
    size_t stride = b.byteStride;
    if (b.mode == Mode::Attributes && (stride == 0 || stride > 256 || stride % 4 != 0))
        return refuse("/byteStride", "is " + std::to_string(stride) +
                                         "; attributes need a multiple of 4 from 4 to 256");
    if (b.mode != Mode::Attributes && stride != 2 && stride != 4)
        return refuse("/byteStride", "is " + std::to_string(stride) + "; indices need 2 or 4");
    if (b.mode == Mode::Triangles && b.count % 3 != 0)
        return refuse("/count", std::to_string(b.count) + " indices are not whole triangles");
    if (b.mode != Mode::Attributes && b.filter != Filter::None)
        return refuse("/filter", "indices take no filter");
    if ((b.filter == Filter::Octahedral && stride != 4 && stride != 8) ||
        (b.filter == Filter::Quaternion && stride != 8))
        return refuse("/filter", "does not fit a byteStride of " + std::to_string(stride));
    if (b.count > (size_t(1) << 28)) return refuse("/count", "impossible count");
    const std::vector<unsigned char>& source = mD.model.buffers[size_t(b.buffer)].data;
    if (b.byteOffset > source.size() || b.byteLength > source.size() - b.byteOffset)
        return refuse("", std::to_string(b.byteLength) + " bytes at offset " +
                              std::to_string(b.byteOffset) + " run past the end of buffer " +
                              std::to_string(b.buffer) + " (" + std::to_string(source.size()) +
                              " bytes)");
    size_t decoded = b.count * stride;
    if (decoded / kMaxRatio > b.byteLength)
        return refuse("", std::to_string(b.byteLength) + " compressed bytes cannot hold " +
                              std::to_string(decoded) + " decoded ones");
    const tinygltf::BufferView& view = mD.model.bufferViews[size_t(b.view)];
    if (view.byteOffset > limits::kDecodedBytes)
        return refuse("", "its view starts past the limit of decoded data");
    if (decoded > view.byteLength)
        return refuse("/count", std::to_string(b.count) + " elements of " + std::to_string(stride) +
                                    " bytes do not fit in the view's " +
                                    std::to_string(view.byteLength) + " bytes");
    return true;
}

bool MeshoptDecoder::decodeInto(const Block& b, uint8_t* out) {
    const unsigned char* in = mD.model.buffers[size_t(b.buffer)].data.data() + b.byteOffset;
    int status = -1;
    switch (b.mode) {
        case Mode::Attributes:
            status = meshopt_decodeVertexBuffer(out, b.count, b.byteStride, in, b.byteLength);
            break;
        case Mode::Triangles:
            status = meshopt_decodeIndexBuffer(out, b.count, b.byteStride, in, b.byteLength);
            break;
        case Mode::Indices:
            status = meshopt_decodeIndexSequence(out, b.count, b.byteStride, in, b.byteLength);
            break;
    }
    if (status != 0) return false;
    if (b.filter == Filter::Octahedral) meshopt_decodeFilterOct(out, b.count, b.byteStride);
    if (b.filter == Filter::Quaternion) meshopt_decodeFilterQuat(out, b.count, b.byteStride);
    if (b.filter == Filter::Exponential) meshopt_decodeFilterExp(out, b.count, b.byteStride);
    return true;
}

// A view that could not be decoded holds no data: its accessors cannot be opened (the
// validator says nothing of them) and the primitives that read them are not drawn.
void MeshoptDecoder::markFailed(int view) {
    mFailedViews.insert(view);
    mD.model.bufferViews[size_t(view)].byteLength = 0;
}

void MeshoptDecoder::run() {
    const Json* views = member(mD.document, "bufferViews");
    if (!views || !views->is_array()) return;
    // The fallback buffers' blocks, by buffer: each such buffer is allocated once, to the end
    // of the last block placed in it.
    std::map<int, std::vector<Block>> byTarget;
    size_t n = std::min(views->size(), mD.model.bufferViews.size());
    for (size_t i = 0; i < n; ++i) {
        const Json* extensions = member((*views)[i], "extensions");
        const Json* ext = extensions ? member(*extensions, "EXT_meshopt_compression") : nullptr;
        if (!ext) continue;
        int target = mD.model.bufferViews[i].buffer;
        const Json* buffers = member(mD.document, "buffers");
        bool fallback = target >= 0 && buffers && buffers->is_array() &&
                        size_t(target) < buffers->size() &&
                        isFallbackWithoutData((*buffers)[size_t(target)]);
        if (!fallback) continue;  // the view's own buffer holds the data uncompressed
        std::optional<Block> block = parse(i, *ext);
        if (!block || !checkBlock(*block)) {
            markFailed(int(i));
            continue;
        }
        byTarget[target].push_back(*block);
    }
    for (auto& [target, blocks] : byTarget) {
        size_t end = 0, decoded = 0;
        for (const Block& b : blocks) {
            end = std::max(
                end, mD.model.bufferViews[size_t(b.view)].byteOffset + b.count * b.byteStride);
            decoded += b.count * b.byteStride;
        }
        // Blocks are packed (4-byte aligned); one laid a gigabyte into its buffer is refused
        // rather than allocated.
        std::string at = "/buffers/" + std::to_string(target);
        if (end > decoded + 4 * blocks.size() + 1024) {
            mD.fail(at, "its compressed views leave " + std::to_string(end - decoded) +
                            " bytes undecoded between them");
            for (const Block& b : blocks) markFailed(b.view);
            continue;
        }
        if (!mD.take(end, at)) {
            for (const Block& b : blocks) markFailed(b.view);
            continue;
        }
        std::vector<unsigned char>& data = mD.model.buffers[size_t(target)].data;
        data.assign(end, 0);
        for (const Block& b : blocks)
            if (!decodeInto(b, data.data() + mD.model.bufferViews[size_t(b.view)].byteOffset)) {
                mD.fail(b.at, "the compressed bytes do not decode");
                markFailed(b.view);
            }
    }
    if (mFailedViews.empty()) return;
    auto failedAccessor = [&](int index) {
        if (index < 0 || size_t(index) >= mD.model.accessors.size()) return false;
        const tinygltf::Accessor& a = mD.model.accessors[size_t(index)];
        return mFailedViews.count(a.bufferView) ||
               (a.sparse.isSparse && (mFailedViews.count(a.sparse.indices.bufferView) ||
                                      mFailedViews.count(a.sparse.values.bufferView)));
    };
    for (size_t m = 0; m < mD.model.meshes.size(); ++m)
        for (size_t p = 0; p < mD.model.meshes[m].primitives.size(); ++p) {
            const tinygltf::Primitive& primitive = mD.model.meshes[m].primitives[p];
            bool failed = failedAccessor(primitive.indices);
            for (const auto& [name, accessor] : primitive.attributes)
                failed = failed || failedAccessor(accessor);
            if (failed) mD.result.failed.insert({int(m), int(p)});
        }
}

}  // namespace

void decodeMeshopt(Decoding& decoding) {
    MeshoptDecoder(decoding).run();
}

}  // namespace loom::gltf::compression_detail
