#pragma once
// Graph materials on disk (docs/shadergraph.md has the format). A graph material is the
// engine's `.mat` JSON with a "graph" object instead of a "shader" (docs/materials.md):
//
//     {
//       "properties": {"_MainColor": [1, 0.5, 0.2]},
//       "keywords": {"SHADOW": true},
//       "graph": {"version": 1, "nextId": 4, "nodes": [ one block per node ]}
//     }
//
// Saving is canonical — fixed key order, nodes by id, one node per block — so a change to one
// node is a small diff, and loading a saved file then saving it gives back the same bytes.
// Loading never throws and never crashes on broken or hostile files: it reports every
// problem and keeps what it can (a partial, or empty, graph).
//
//     sg::Diagnostics problems;
//     sg::MaterialAsset asset = sg::loadMaterial(path, library, {.projectRoot = root}, problems);
//     std::string bytes = sg::saveMaterial(asset);
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "shadergraph/diagnostics.h"
#include "shadergraph/library.h"
#include "shadergraph/model.h"

namespace loom::sg {

inline constexpr int kGraphVersion = 1;

// Limits for hostile files; each problem past a limit is a `limit.*` diagnostic.
struct LoadLimits {
    std::size_t maxBytes = 16u << 20;
    int maxNodes = 4096;              // all levels together
    int maxDepth = 16;                // groups in groups
    std::size_t maxText = 64u << 10;  // one string (code, a path)
    NodeId maxId = 1 << 30;
};

struct LoadOptions {
    // The .mat file, for texture paths relative to it; empty: relative to projectRoot.
    std::filesystem::path file;
    // Texture paths may not leave this folder; empty: only absolute paths are refused.
    std::filesystem::path projectRoot;
    LoadLimits limits;
};

struct MaterialAsset {
    Document document;
    nlohmann::ordered_json properties = nlohmann::ordered_json::object();  // kept as they are
    nlohmann::ordered_json keywords = nlohmann::ordered_json::object();
};

MaterialAsset parseMaterial(std::string_view text, const NodeLibrary& library,
                            const LoadOptions& options, Diagnostics& problems);
MaterialAsset loadMaterial(const std::filesystem::path& file, const NodeLibrary& library,
                           LoadOptions options, Diagnostics& problems);
std::string saveMaterial(const MaterialAsset& asset);
// Writes to a temporary file beside `file`, then renames it over `file`.
bool saveMaterialFile(const std::filesystem::path& file, const MaterialAsset& asset,
                      Diagnostics& problems);

// The "graph" object alone, in and out.
Document graphFromJson(const nlohmann::ordered_json& graph, const NodeLibrary& library,
                       const LoadOptions& options, Diagnostics& problems);
nlohmann::ordered_json graphToJson(const Document& document);

// A group as a reusable node definition (a library data file): instantiate it anywhere with
// makeNode(library, type) once the library has loaded the file.
std::string saveGroupDefinition(const Document& document, NodeId group, const std::string& type,
                                const std::string& category, const std::string& description);

// Canonical JSON text: objects one key per line, short arrays and small objects of scalars
// on one line, two-space indent, a newline at the end.
std::string formatJson(const nlohmann::ordered_json& value);

}  // namespace loom::sg
