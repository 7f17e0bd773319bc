// Compressed glTF (gltf_compression.h): the JSON tinygltf reads instead of the file's, and the
// decoding pass that fills tinygltf's model in (meshopt first: a Draco block may lie in a
// meshopt-decoded view, though no tool writes one so).
#include "gltf/gltf_compression.h"

#include <nlohmann/json.hpp>

#include <cstring>

#include "engine/limits.h"

namespace loom::gltf {
namespace {

using Json = nlohmann::json;
using compression_detail::member;

const Json* extension(const Json& object, const char* name) {
    const Json* extensions = member(object, "extensions");
    return extensions ? member(*extensions, name) : nullptr;
}

}  // namespace

bool compression_detail::isFallbackWithoutData(const nlohmann::json& buffer) {
    const Json* ext = extension(buffer, "EXT_meshopt_compression");
    const Json* fallback = ext ? member(*ext, "fallback") : nullptr;
    return fallback && fallback->is_boolean() && fallback->get<bool>() && !member(buffer, "uri");
}

std::optional<std::string> tinygltfJson(const nlohmann::json& document) {
    if (!document.is_object()) return std::nullopt;
    Json view = document;
    bool changed = false;
    if (Json* buffers = view.contains("buffers") ? &view["buffers"] : nullptr;
        buffers && buffers->is_array())
        for (Json& buffer : *buffers)
            if (compression_detail::isFallbackWithoutData(buffer)) {
                // Three zero bytes tinygltf can read; decodeMeshopt gives it its real data.
                buffer["uri"] = "data:application/octet-stream;base64,AAAA";
                buffer["byteLength"] = 3;
                changed = true;
            }
    if (Json* meshes = view.contains("meshes") ? &view["meshes"] : nullptr;
        meshes && meshes->is_array())
        for (Json& mesh : *meshes) {
            Json* primitives =
                mesh.is_object() && mesh.contains("primitives") ? &mesh["primitives"] : nullptr;
            if (!primitives || !primitives->is_array()) continue;
            for (Json& primitive : *primitives)
                if (extension(primitive, "KHR_draco_mesh_compression") &&
                    primitive.contains("indices")) {
                    primitive.erase("indices");  // tinygltf wants a bufferView on indices
                    changed = true;
                }
        }
    if (!changed) return std::nullopt;
    return view.dump();
}

std::string glbWithJson(std::string_view glb, const std::string& json) {
    uint32_t oldLength = 0;
    std::memcpy(&oldLength, glb.data() + 12, 4);
    std::string padded = json;
    while (padded.size() % 4 != 0) padded += ' ';
    std::string_view rest = 20 + size_t(oldLength) <= glb.size()
                                ? glb.substr(20 + size_t(oldLength))
                                : std::string_view();
    std::string out(glb.substr(0, 8));
    auto put = [&](uint32_t value) { out.append(reinterpret_cast<const char*>(&value), 4); };
    put(uint32_t(20 + padded.size() + rest.size()));
    put(uint32_t(padded.size()));
    out += "JSON";
    out += padded;
    out += rest;
    return out;
}

namespace compression_detail {

const Json* member(const Json& object, const char* key) {
    if (!object.is_object()) return nullptr;
    auto it = object.find(key);
    return it == object.end() ? nullptr : &*it;
}

void Decoding::fail(const std::string& pointer, const std::string& why, DiagnosticCode code) {
    mProblems.push_back(
        makeDiagnostic(code, Severity::Error, path, {}, 0, 0, pointer + ": " + why));
}

bool Decoding::take(size_t bytes, const std::string& pointer) {
    if (bytes <= limits::kDecodedBytes - mDecoded) {
        mDecoded += bytes;
        return true;
    }
    mProblems.push_back(makeDiagnostic(
        DiagnosticCode::LimitDecodedSize, Severity::Error, path, {}, 0, 0,
        pointer + ": decoding " + std::to_string(bytes) + " more bytes would pass the limit of " +
            std::to_string(limits::kDecodedBytes >> 20) + " MiB of decoded data in one scene"));
    return false;
}

std::optional<std::pair<int, int>> accessorLayout(const tinygltf::Model& model, int index) {
    if (index < 0 || size_t(index) >= model.accessors.size()) return std::nullopt;
    const tinygltf::Accessor& accessor = model.accessors[size_t(index)];
    int components = tinygltf::GetNumComponentsInType(uint32_t(accessor.type));
    int size = tinygltf::GetComponentSizeInBytes(uint32_t(accessor.componentType));
    if (components <= 0 || size <= 0 || accessor.componentType == TINYGLTF_COMPONENT_TYPE_INT ||
        accessor.componentType == TINYGLTF_COMPONENT_TYPE_DOUBLE)
        return std::nullopt;
    return std::make_pair(components, size);
}

}  // namespace compression_detail

Decoded decodeCompressed(const std::string& path, const nlohmann::json& document,
                         tinygltf::Model& model, std::vector<Diagnostic>& problems) {
    compression_detail::Decoding decoding(path, document, model, problems);
    try {
        compression_detail::decodeMeshopt(decoding);
        compression_detail::decodeDraco(decoding);
    } catch (const std::exception& e) {  // an allocation the decoders could not make
        decoding.fail("/", std::string("decoding stopped: ") + e.what());
        for (size_t m = 0; m < model.meshes.size(); ++m)
            for (size_t p = 0; p < model.meshes[m].primitives.size(); ++p)
                decoding.result.failed.insert({int(m), int(p)});
    }
    return decoding.result;
}

}  // namespace loom::gltf
