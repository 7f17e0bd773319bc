// Graph materials on disk (material_file.h): the .mat file around the "graph" object. Takes
// text or a file and gives a MaterialAsset (the graph read by material_graph_reader.cpp, the
// "properties" and "keywords" kept as they are), checked against hostile sizes and nesting;
// saving writes the canonical text (material_graph_writer.cpp) through a temporary file.
#include "shadergraph/material_file.h"

#include <fstream>
#include <set>
#include <sstream>

#include "shadergraph/compile_graph.h"

namespace loom::sg {
namespace {

using Json = nlohmann::ordered_json;
namespace fs = std::filesystem;
// JSON nesting a material may have (the engine's limits::kJsonDepth): copying a parsed value
// recurses, so a file nested 100,000 deep would overflow the stack.
constexpr int kMaxJsonDepth = 64;

// The JSON of a file's text, or false with the problem (bad syntax, nested too deep).
bool parseJson(std::string_view text, Json& json, Diagnostics& problems) {
    bool tooDeep = false;  // what nests deeper is dropped while parsing, never copied
    auto depthGuard = [&tooDeep](int depth, Json::parse_event_t, Json&) {
        tooDeep = tooDeep || depth > kMaxJsonDepth;
        return !tooDeep;
    };
    try {
        json = Json::parse(text.begin(), text.end(), depthGuard);
    } catch (const Json::exception& e) {
        problems.push_back(
            {Code::JsonSyntax, Severity::Error, kNoNode, {}, std::string("not JSON: ") + e.what()});
        return false;
    }
    if (tooDeep) {
        problems.push_back({Code::LimitDepth,
                            Severity::Error,
                            kNoNode,
                            {},
                            "the JSON nests deeper than " + std::to_string(kMaxJsonDepth)});
        return false;
    }
    return true;
}

// "properties" and "keywords", kept as they are; any other field but "graph" is ignored.
void readMaterialFields(const Json& json, MaterialAsset& asset, Diagnostics& problems) {
    for (const char* field : {"properties", "keywords"}) {
        if (!json.contains(field)) continue;
        if (!json[field].is_object()) {
            problems.push_back({Code::JsonShape,
                                Severity::Error,
                                kNoNode,
                                {},
                                std::string("\"") + field + "\" is an object"});
            continue;
        }
        (std::string(field) == "properties" ? asset.properties : asset.keywords) = json[field];
    }
    for (auto it = json.begin(); it != json.end(); ++it) {
        if (it.key() != "graph" && it.key() != "properties" && it.key() != "keywords") {
            problems.push_back(
                {Code::JsonUnknownField,
                 Severity::Warning,
                 kNoNode,
                 {},
                 "a graph material has no field '" + it.key().substr(0, 64) + "' (ignored)"});
        }
    }
}

void checkProperties(const MaterialAsset& asset, Diagnostics& problems) {
    std::set<std::string> names;
    for (const auto& property : materialProperties(asset.document.graph)) {
        names.insert(property.name);
    }
    for (auto it = asset.properties.begin(); it != asset.properties.end(); ++it) {
        if (!names.count(it.key())) {
            problems.push_back(
                {Code::PropertyUnknown,
                 Severity::Warning,
                 kNoNode,
                 {},
                 "property '" + it.key().substr(0, 64) + "' is not a published slot of the graph"});
        }
    }
}

}  // namespace

MaterialAsset parseMaterial(std::string_view text, const NodeLibrary& library,
                            const LoadOptions& options, Diagnostics& problems) {
    MaterialAsset asset;
    if (text.size() > options.limits.maxBytes) {
        problems.push_back(
            {Code::FileTooLarge,
             Severity::Error,
             kNoNode,
             {},
             "the file is larger than " + std::to_string(options.limits.maxBytes) + " bytes"});
        return asset;
    }
    Json json;
    if (!parseJson(text, json, problems)) return asset;
    if (!json.is_object()) {
        problems.push_back(
            {Code::JsonShape, Severity::Error, kNoNode, {}, "a material is a JSON object"});
        return asset;
    }
    readMaterialFields(json, asset, problems);
    if (!json.contains("graph")) {
        problems.push_back({Code::GraphMissing,
                            Severity::Error,
                            kNoNode,
                            {},
                            "no \"graph\": not a graph material"});
        return asset;
    }
    asset.document = graphFromJson(json["graph"], library, options, problems);
    checkProperties(asset, problems);
    return asset;
}

MaterialAsset loadMaterial(const std::filesystem::path& file, const NodeLibrary& library,
                           LoadOptions options, Diagnostics& problems) {
    std::error_code ec;
    auto size = fs::file_size(file, ec);
    if (ec) {
        problems.push_back(
            {Code::FileNotFound, Severity::Error, kNoNode, {}, "cannot read " + file.string()});
        return {};
    }
    if (size > options.limits.maxBytes) {
        problems.push_back({Code::FileTooLarge,
                            Severity::Error,
                            kNoNode,
                            {},
                            file.string() + " is larger than the limit"});
        return {};
    }
    std::ifstream in(file, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    if (options.file.empty()) options.file = file;
    return parseMaterial(text.str(), library, options, problems);
}

std::string saveMaterial(const MaterialAsset& asset) {
    Json json = {{"properties", asset.properties},
                 {"keywords", asset.keywords},
                 {"graph", graphToJson(asset.document)}};
    return formatJson(json);
}

bool saveMaterialFile(const std::filesystem::path& file, const MaterialAsset& asset,
                      Diagnostics& problems) {
    fs::path temporary = file;
    temporary += ".saving";
    {
        std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
        out << saveMaterial(asset);
        if (!out) {
            problems.push_back({Code::FileNotFound,
                                Severity::Error,
                                kNoNode,
                                {},
                                "cannot write " + temporary.string()});
            return false;
        }
    }
    std::error_code ec;
    fs::rename(temporary, file, ec);
    if (ec) {
        problems.push_back({Code::FileNotFound,
                            Severity::Error,
                            kNoNode,
                            {},
                            "cannot replace " + file.string() + ": " + ec.message()});
        return false;
    }
    return true;
}

}  // namespace loom::sg
