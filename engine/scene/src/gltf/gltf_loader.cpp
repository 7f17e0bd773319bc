// glTF 2.0 scenes (.gltf, .glb) through tinygltf, with images decoded by OpenImageIO.
// Every index and byte range in the file is checked before it is used: a broken file gives
// diagnostics and as much of the scene as could be read, never a crash. Here the file as
// tinygltf reads it (the JSON checked first; only files inside the project opened) and as
// the validator sees it (gltf_validate.h); the scene is read from it by GltfReader
// (gltf_loader_internal.h).
#include <tiny_gltf.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "engine/assets.h"
#include "engine/content_file.h"
#include "engine/limits.h"
#include "engine/project.h"
#include "engine/scene.h"
#include "gltf/gltf_compression.h"
#include "gltf/gltf_loader_internal.h"
#include "gltf/gltf_validate.h"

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
    // The images a glTF material Loom draws samples (base colour, normal map); the rest (a
    // Loom material's stand-in's, docs/gltf.md) are not decoded.
    std::set<int> drawnImages;
};

bool decodeGltfImage(tinygltf::Image* image, const int index, std::string*, std::string*, int, int,
                     const unsigned char* bytes, int size, void* user) {
    auto& state = *static_cast<LoadContext*>(user);
    if (!state.drawnImages.count(index)) return true;  // left empty: nothing draws it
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

// The images the loader's glTF materials sample: those of materials without a Loom material
// (extras.material), through their base colour and normal textures.
std::set<int> drawnImages(const nlohmann::json& document) {
    std::set<int> images;
    auto at = [](const nlohmann::json& object, const char* key) -> const nlohmann::json* {
        if (!object.is_object()) return nullptr;
        auto it = object.find(key);
        return it == object.end() ? nullptr : &*it;
    };
    const nlohmann::json* materials = at(document, "materials");
    const nlohmann::json* textures = at(document, "textures");
    if (!materials || !materials->is_array()) return images;
    for (const nlohmann::json& material : *materials) {
        const nlohmann::json* extras = at(material, "extras");
        const nlohmann::json* link = extras ? at(*extras, "material") : nullptr;
        if (link && link->is_string()) continue;
        const nlohmann::json* pbr = at(material, "pbrMetallicRoughness");
        for (const nlohmann::json* info :
             {pbr ? at(*pbr, "baseColorTexture") : nullptr, at(material, "normalTexture")}) {
            const nlohmann::json* index = info ? at(*info, "index") : nullptr;
            if (!index || !index->is_number_integer() || !textures || !textures->is_array())
                continue;
            int64_t t = index->get<int64_t>();
            if (t < 0 || uint64_t(t) >= textures->size()) continue;
            const nlohmann::json* source = at((*textures)[size_t(t)], "source");
            if (source && source->is_number_integer() && source->get<int64_t>() >= 0 &&
                source->get<int64_t>() < INT32_MAX)
                images.insert(int(source->get<int64_t>()));
        }
    }
    return images;
}

bool isBinaryGltf(const std::string& path, std::string_view bytes) {
    if (bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0) return true;
    std::string ext = fs::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return ext == ".glb";
}

// [SECTION] Reading the file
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
    // A file that requires what Loom cannot read is refused before tinygltf sees it: the
    // validator's gltf.unsupported says why, and nothing tinygltf makes of the rest (a Draco
    // accessor without a bufferView, a meshopt buffer without a URI) comes before it.
    if (document.is_object() && requiresUnsupportedExtension(document)) return false;
    if (document.is_object()) checkReferences(document, state);
    state.drawnImages = drawnImages(document);
    return true;
}

bool parseModel(const std::string& path, const std::string& bytes, tinygltf::Model& model,
                nlohmann::json& document, std::vector<Diagnostic>& problems) {
    size_t before = problems.size();
    LoadContext state{path, gltfJson(path, bytes), &problems, {}, {}, {}};
    if (!checkDocument(state, document)) return false;
    tinygltf::TinyGLTF parser;
    parser.SetImageLoader(&decodeGltfImage, &state);
    parser.SetFsCallbacks(
        {&allowedFileExists, &checkedFilePath, &readAllowedFile, &writeNothing, &state});
    std::string err, warn, base = fs::path(path).parent_path().string();
    // A compressed file is read through a view of its JSON tinygltf can take
    // (gltf_compression.h); any other as it is.
    bool binary = isBinaryGltf(path, bytes);
    std::optional<std::string> view = gltf::tinygltfJson(document);
    std::string viewBytes;
    if (view) viewBytes = binary ? gltf::glbWithJson(bytes, *view) : std::move(*view);
    const std::string& input = view ? viewBytes : bytes;
    auto data = reinterpret_cast<const unsigned char*>(input.data());
    bool ok = false;
    try {
        if (binary)
            ok = parser.LoadBinaryFromMemory(&model, &err, &warn, data, unsigned(input.size()),
                                             base);
        else
            ok = parser.LoadASCIIFromString(&model, &err, &warn, input.data(),
                                            unsigned(input.size()), base);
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
    gltf::Decoded decoded;
    if (parsed) decoded = gltf::decodeCompressed(path, document, model, problems);
    validateGltf(path, document, parsed ? &model : nullptr, problems,  // docs/gltf.md
                 decoded.fromDraco);
    if (!parsed) return nullptr;
    return gltf::GltfReader(path, gltfJson(path, *bytes), model, assets, problems, decoded.failed)
        .read();
}

}  // namespace loom
