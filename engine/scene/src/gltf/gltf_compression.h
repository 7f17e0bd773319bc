#pragma once
// Private to the glTF loader (gltf_loader.cpp): compressed glTF, as the usual pipelines write
// it. KHR_draco_mesh_compression (Blender, gltf-pipeline -d, draco_transcoder; decoded with
// libdraco, gltf_draco.cpp) and EXT_meshopt_compression (gltfpack -c / -cc; decoded with
// meshoptimizer, gltf_meshopt.cpp).
//
// tinygltf (Debian's is built without Draco) cannot read such a file as it is: a Draco
// primitive's indices accessor has no bufferView, a meshopt fallback buffer has no URI. So it
// reads a view of the JSON that differs only there (tinygltfJson), and the decoders then fill
// tinygltf's model in: a Draco primitive's accessors point at a new buffer of decoded data, a
// meshopt fallback buffer holds its decoded views. From there on the loader, the validator and
// the accessor decoder (gltf_accessor.h) read a compressed file as a plain one. Saving never
// sees any of it: it edits the file's own JSON (docs/scene-files.md), so the compressed
// buffers stay as they were.
//
// Everything a stranger's file claims is checked before a byte is allocated
// (docs/project.md): the decoded sizes against limits::kDecodedBytes (limit.decoded_size),
// a meshopt view's decoded size against what its codec can make of its compressed bytes, a
// Draco primitive's triangles against limits::kSceneTriangles, what comes out against what the
// accessors say. A block that cannot be decoded is gltf.bad_compression, naming its JSON
// pointer; its primitives are not drawn.
#include <nlohmann/json_fwd.hpp>

#include <tiny_gltf.h>

#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "engine/diagnostics.h"

namespace loom::gltf {

// The JSON tinygltf reads instead of the file's, or nullopt when the file uses no compression
// (tinygltf then reads the file's own bytes): a meshopt fallback buffer without a URI becomes
// a 3-byte data: buffer, a Draco primitive loses its "indices" (restored when decoded).
std::optional<std::string> tinygltfJson(const nlohmann::json& document);

// A .glb's bytes with another JSON chunk (its BIN chunk as it was).
std::string glbWithJson(std::string_view glb, const std::string& json);

// What decoding did. `failed`: the primitives, as (mesh, primitive), whose compressed data
// could not be decoded (their problem is reported; the loader skips them without another
// word). `fromDraco`: the accessors Draco decoded; its quantization moves values a little, and
// the accessors' min and max are the data's before it, so the validator does not hold the
// decoded data to them.
struct Decoded {
    std::set<std::pair<int, int>> failed;
    std::set<int> fromDraco;
};

// Decodes every Draco primitive and meshopt buffer view of `document` into `model`
// (tinygltf's reading of `document` through tinygltfJson). Problems are appended.
Decoded decodeCompressed(const std::string& path, const nlohmann::json& document,
                         tinygltf::Model& model, std::vector<Diagnostic>& problems);

namespace compression_detail {

// One decoding pass over a file: where problems go, and the decoded bytes so far.
class Decoding {
public:
    Decoding(const std::string& file, const nlohmann::json& json, tinygltf::Model& read,
             std::vector<Diagnostic>& problems)
        : path(file), document(json), model(read), mProblems(problems) {}

    // gltf.bad_compression (or `code`) at `pointer`.
    void fail(const std::string& pointer, const std::string& why,
              DiagnosticCode code = DiagnosticCode::GltfBadCompression);
    // Takes `bytes` from the file's decoding budget (limits::kDecodedBytes), or reports
    // limit.decoded_size at `pointer` and takes nothing.
    bool take(size_t bytes, const std::string& pointer);

    const std::string& path;
    const nlohmann::json& document;
    tinygltf::Model& model;
    Decoded result;

private:
    std::vector<Diagnostic>& mProblems;
    size_t mDecoded = 0;
};

// The member `key` of `object`, or nullptr (absent, or `object` is not an object).
const nlohmann::json* member(const nlohmann::json& object, const char* key);

// A buffer that EXT_meshopt_compression marks as a fallback and that has no URI: its data is
// what the compressed views decode to.
bool isFallbackWithoutData(const nlohmann::json& buffer);

// gltf_meshopt.cpp: every EXT_meshopt_compression buffer view whose buffer is a fallback.
void decodeMeshopt(Decoding& decoding);
// gltf_draco.cpp: every KHR_draco_mesh_compression primitive.
void decodeDraco(Decoding& decoding);

// Accessor `index`'s components per element and bytes per component, or nullopt when it is
// not an accessor of a known type.
std::optional<std::pair<int, int>> accessorLayout(const tinygltf::Model& model, int index);

}  // namespace compression_detail

}  // namespace loom::gltf
