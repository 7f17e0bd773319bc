// Node definitions from data files (content/nodes/*.json): a node with a GLSL snippet, or a
// saved group. Loaded at runtime, so new nodes need no rebuild (thesis §6.2.1).
#include <algorithm>
#include <fstream>
#include <sstream>

#include "shadergraph/library.h"
#include "shadergraph/material_file.h"

namespace loom::sg {
namespace {

using Json = nlohmann::ordered_json;

struct DefinitionReader {
    const std::string& source;
    Diagnostics problems;

    void fail(const std::string& message) {
        problems.push_back(
            {Code::LibraryBadDefinition, Severity::Error, kNoNode, {}, source + ": " + message});
    }
    void unknown(const Json& object, std::initializer_list<const char*> known,
                 const std::string& where) {
        for (auto it = object.begin(); it != object.end(); ++it) {
            if (std::none_of(known.begin(), known.end(),
                             [&](const char* k) { return it.key() == k; })) {
                problems.push_back({Code::JsonUnknownField,
                                    Severity::Warning,
                                    kNoNode,
                                    {},
                                    source + ": " + where + " has no field '" + it.key() + "'"});
            }
        }
    }

    std::string text(const Json& json, const char* field, const std::string& fallback = {}) {
        if (!json.contains(field)) return fallback;
        const Json& value = json[field];
        if (value.is_string()) return value.get<std::string>();
        if (value.is_array() &&
            std::all_of(value.begin(), value.end(), [](const Json& l) { return l.is_string(); })) {
            std::string joined;  // a snippet as a list of lines reads better in JSON
            for (const auto& line : value) {
                if (!joined.empty()) joined += '\n';
                joined += line.get_ref<const std::string&>();
            }
            return joined;
        }
        fail(std::string("\"") + field + "\" is text (or a list of lines)");
        return fallback;
    }

    bool flag(const Json& json, const char* field) {
        if (!json.contains(field)) return false;
        if (json[field].is_boolean()) return json[field].get<bool>();
        fail(std::string("\"") + field + "\" is true or false");
        return false;
    }

    Value value(const Json& json) {
        if (json.is_boolean()) return json.get<bool>();
        if (json.is_number()) return json.get<double>();
        if (json.is_string()) return json.get<std::string>();
        if (json.is_array() &&
            std::all_of(json.begin(), json.end(), [](const Json& n) { return n.is_number(); })) {
            return json.get<std::vector<double>>();
        }
        fail("a default is a number, numbers, text or a boolean");
        return {};
    }

    template <typename Enum>
    Enum named(const Json& json, const char* field, Enum fallback,
               std::optional<Enum> (*parse)(std::string_view)) {
        if (!json.contains(field)) return fallback;
        auto parsed =
            json[field].is_string() ? parse(json[field].get<std::string>()) : std::nullopt;
        if (!parsed) fail(std::string("bad \"") + field + "\"");
        return parsed ? *parsed : fallback;
    }

    PortDefinition port(const Json& json) {
        PortDefinition port;
        if (!json.is_object()) {
            fail("a port is an object");
            return port;
        }
        unknown(json,
                {"name", "type", "space", "normalized", "accepts", "typeGroup", "spaceGroup",
                 "default", "binding", "range", "stage", "vector", "expression", "keywords",
                 "description", "minComponents"},
                "port");
        port.name = text(json, "name");
        port.type = named(json, "type", SlotType::Generic, typeFromName);
        port.space = named(json, "space", Space::Generic, spaceFromName);
        port.normalized = flag(json, "normalized");
        port.stage = named(json, "stage", Stage::Either, stageFromName);
        port.vector = named(json, "vector", VectorKind::Direction, vectorKindFromName);
        if (json.contains("accepts")) port.accepts = accepts(json["accepts"]);
        for (const char* field : {"typeGroup", "spaceGroup", "minComponents"}) {
            if (!json.contains(field)) continue;
            if (!json[field].is_number_integer()) {
                fail(std::string("\"") + field + "\" is a whole number");
            }
            int n = json[field].is_number_integer() ? json[field].get<int>() : 0;
            (std::string(field) == "typeGroup"    ? port.typeGroup
             : std::string(field) == "spaceGroup" ? port.spaceGroup
                                                  : port.minComponents) = n;
        }
        if (json.contains("default")) port.defaultValue = value(json["default"]);
        port.binding = text(json, "binding");
        port.expression = text(json, "expression");
        port.description = text(json, "description");
        if (json.contains("range")) port.range = range(json["range"]);
        if (json.contains("keywords")) port.keywords = lines(json["keywords"]);
        return port;
    }

    TypeSet accepts(const Json& json) {
        TypeSet set = 0;
        for (const auto& item : json.is_array() ? json : Json::array()) {
            auto type = item.is_string() ? typeFromName(item.get<std::string>()) : std::nullopt;
            if (!type) {
                fail("\"accepts\" lists type names");
                continue;
            }
            set |= typeBit(*type);
        }
        return set ? set : kVectorTypes;
    }

    std::optional<Range> range(const Json& json) {
        if (json.is_array() && json.size() == 2 && json[0].is_number() && json[1].is_number() &&
            json[0].get<double>() < json[1].get<double>()) {
            return Range{json[0].get<double>(), json[1].get<double>()};
        }
        fail("a range is [min, max] with min < max");
        return std::nullopt;
    }

    std::vector<std::string> lines(const Json& json) {
        std::vector<std::string> out;
        for (const auto& item : json.is_array() ? json : Json::array()) {
            if (!item.is_string()) {
                fail("expected a list of text");
                continue;
            }
            out.push_back(item.get<std::string>());
        }
        return out;
    }

    SettingDefinition setting(const Json& json) {
        SettingDefinition setting;
        if (!json.is_object()) {
            fail("a setting is an object");
            return setting;
        }
        unknown(json, {"name", "options", "default", "description"}, "setting");
        setting.name = text(json, "name");
        if (json.contains("options")) setting.options = lines(json["options"]);
        setting.defaultValue = json.contains("default")  ? value(json["default"])
                               : setting.options.empty() ? Value(std::string())
                                                         : Value(setting.options.front());
        setting.description = text(json, "description");
        return setting;
    }

    std::vector<PortDefinition> ports(const Json& json, const char* field) {
        std::vector<PortDefinition> out;
        if (!json.contains(field)) return out;
        if (!json[field].is_array()) fail(std::string("\"") + field + "\" is a list of ports");
        for (const auto& item : json[field].is_array() ? json[field] : Json::array()) {
            out.push_back(port(item));
        }
        return out;
    }

    NodeDefinition definition(const Json& json) {
        unknown(json,
                {"version", "type", "category", "description", "aliases", "inputs", "outputs",
                 "settings", "glsl", "baseGlsl", "functions", "stage", "linear", "light"},
                "a node definition");
        NodeDefinition d;
        d.type = text(json, "type");
        d.category = text(json, "category", "Custom");
        d.description = text(json, "description");
        if (json.contains("aliases")) d.aliases = lines(json["aliases"]);
        d.inputs = ports(json, "inputs");
        d.outputs = ports(json, "outputs");
        if (json.contains("settings")) {
            for (const auto& item :
                 json["settings"].is_array() ? json["settings"] : Json::array()) {
                d.settings.push_back(setting(item));
            }
        }
        d.glsl = text(json, "glsl");
        d.baseGlsl = text(json, "baseGlsl");
        d.functions = text(json, "functions");
        d.stage = named(json, "stage", Stage::Either, stageFromName);
        d.linear = flag(json, "linear");
        d.light = flag(json, "light");
        d.source = source;
        return d;
    }
};

// A saved group's nodes get ids 1..n (the group itself 0), so the template never clashes
// with a graph it is added to; AddNode gives fresh ids anyway.
void normalizeTemplate(Node& group, const Layout& layout, std::map<NodeId, NodeLayout>& placed) {
    std::map<NodeId, NodeId> ids{{group.id, kNoNode}};
    NodeId next = 1;
    for (NodeId id : subtreeIds(group)) {
        if (id != group.id) ids[id] = next++;
    }
    forEachNodeIn(group, [&](Node& node) {
        for (auto* list : {&node.inputs, &node.outputs}) {
            for (auto& slot : *list) {
                if (&node == &group && slot.direction == Direction::Input) {
                    slot.connection.reset();  // wires from the graph it was saved from
                } else if (slot.connection && ids.count(slot.connection->source.node)) {
                    slot.connection->source.node = ids[slot.connection->source.node];
                }
            }
        }
        if (&node != &group) {
            auto it = layout.nodes.find(node.id);
            if (it != layout.nodes.end()) placed[ids[node.id]] = it->second;
        }
        node.id = ids[node.id];
    });
}

Diagnostics groupDefinition(NodeLibrary& library, const Json& json, const std::string& source) {
    DefinitionReader reader{source, {}};
    reader.unknown(json, {"version", "type", "category", "description", "group"},
                   "a group definition");
    NodeDefinition d;
    d.type = reader.text(json, "type");
    d.category = reader.text(json, "category", "Groups");
    d.description = reader.text(json, "description");
    d.source = source;
    Diagnostics problems;
    Json graph = {{"version", kGraphVersion}, {"nodes", Json::array({json["group"]})}};
    Document doc = graphFromJson(graph, library, {}, problems);
    if (doc.graph.nodes.size() != 1 || !doc.graph.nodes[0].isGroup()) {
        reader.fail("\"group\" must hold one group node");
        problems.insert(problems.end(), reader.problems.begin(), reader.problems.end());
        return problems;
    }
    Node group = doc.graph.nodes[0];
    for (const auto& slot : group.inputs) d.inputs.push_back({slot.name, slot.type, slot.space});
    for (const auto& slot : group.outputs) d.outputs.push_back({slot.name, slot.type, slot.space});
    for (auto& port : d.inputs) port.defaultValue = group.findSlot(port.name)->value;
    normalizeTemplate(group, doc.layout, d.groupLayout);
    if (d.type.empty()) reader.fail("a group definition needs a \"type\"");
    d.groupTemplate = std::move(group);
    problems.insert(problems.end(), reader.problems.begin(), reader.problems.end());
    if (hasErrors(problems)) return problems;
    Diagnostics added = library.add(std::move(d));
    problems.insert(problems.end(), added.begin(), added.end());
    return problems;
}

}  // namespace

Diagnostics NodeLibrary::addFromJson(std::string_view text, const std::string& source) {
    Json json = Json::parse(text.begin(), text.end(), nullptr, false);
    if (json.is_discarded() || !json.is_object()) {
        return {{Code::JsonSyntax, Severity::Error, kNoNode, {}, source + ": not a JSON object"}};
    }
    if (!json.contains("version") || json["version"] != kGraphVersion) {
        return {
            {Code::GraphVersion, Severity::Error, kNoNode, {}, source + ": needs \"version\": 1"}};
    }
    if (json.contains("group")) return groupDefinition(*this, json, source);
    DefinitionReader reader{source, {}};
    NodeDefinition definition = reader.definition(json);
    if (hasErrors(reader.problems)) return reader.problems;
    Diagnostics added = add(std::move(definition));
    reader.problems.insert(reader.problems.end(), added.begin(), added.end());
    return reader.problems;
}

Diagnostics NodeLibrary::loadFile(const std::filesystem::path& file) {
    std::error_code ec;
    auto size = std::filesystem::file_size(file, ec);
    if (!ec && size > LoadLimits{}.maxBytes) {
        return {{Code::FileTooLarge,
                 Severity::Error,
                 kNoNode,
                 {},
                 file.filename().string() + " is larger than " +
                     std::to_string(LoadLimits{}.maxBytes) + " bytes"}};
    }
    std::ifstream in(file, std::ios::binary);
    if (ec || !in) {
        return {{Code::FileNotFound, Severity::Error, kNoNode, {}, "cannot read " + file.string()}};
    }
    std::stringstream text;
    text << in.rdbuf();
    return addFromJson(text.str(), file.filename().string());
}

Diagnostics NodeLibrary::loadDirectory(const std::filesystem::path& folder) {
    std::error_code ec;
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
        if (entry.path().extension() == ".json") files.push_back(entry.path());
    }
    if (ec) {
        return {
            {Code::FileNotFound, Severity::Error, kNoNode, {}, "cannot list " + folder.string()}};
    }
    std::sort(files.begin(), files.end());
    Diagnostics problems;
    // A node file is read only where it lies in the folder once symlinks are followed.
    namespace fs = std::filesystem;
    fs::path inside = fs::weakly_canonical(folder, ec);
    for (const auto& file : files) {
        fs::path relative = fs::weakly_canonical(file, ec).lexically_relative(inside);
        if (ec || relative.empty() || *relative.begin() == "..") {
            problems.push_back({Code::PathOutsideProject,
                                Severity::Error,
                                kNoNode,
                                {},
                                file.filename().string() + " is a symlink out of " +
                                    folder.string() + " (not read)"});
            continue;
        }
        Diagnostics found = loadFile(file);
        problems.insert(problems.end(), found.begin(), found.end());
    }
    return problems;
}

}  // namespace loom::sg
