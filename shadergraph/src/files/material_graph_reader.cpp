// Reading the "graph" object of a graph material defensively (material_file.h): takes JSON
// and gives a Document and diagnostics. It never throws: every problem becomes a diagnostic,
// and what can be kept is kept (a node with an unknown type is dropped, a wire that breaks a
// rule is cut, a wire across spaces is kept as a forced one). Nodes are read first and their
// wires after, so a wire may read a node further down the file; then the repairs run until
// the graph breaks no rule.
#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>

#include "nodes/snippets.h"
#include "shadergraph/compile_graph.h"
#include "shadergraph/material_file.h"

namespace loom::sg {
namespace {

using Json = nlohmann::ordered_json;
namespace fs = std::filesystem;

struct PendingWire {
    NodeId node;
    std::string slot;
    NodeId scope;  // where the source must be
    Connection connection;
};

const std::set<std::string> kBuiltinTextures = {"white", "black", "gray", "grey", "bump", "normal"};

struct Reader {
    const NodeLibrary& library;
    const LoadOptions& options;
    Diagnostics& problems;
    Document doc;
    std::set<NodeId> ids;
    int total = 0;
    bool limitReported = false;
    std::vector<PendingWire> wires;
    std::set<std::tuple<Code, NodeId, std::string, std::string>> reported;

    // The repairs revalidate the graph several times: each problem is reported once.
    void report(Code code, Severity severity, NodeId node, std::string slot, std::string message) {
        if (!reported.insert({code, node, slot, message}).second) return;
        problems.push_back({code, severity, node, std::move(slot), std::move(message)});
    }
    void error(Code code, NodeId node, std::string slot, std::string message) {
        report(code, Severity::Error, node, std::move(slot), std::move(message));
    }
    void unknownFields(const Json& object, std::initializer_list<const char*> known, NodeId node,
                       const std::string& where) {
        for (auto it = object.begin(); it != object.end(); ++it) {
            bool ok = std::any_of(known.begin(), known.end(),
                                  [&](const char* k) { return it.key() == k; });
            if (!ok) {
                report(Code::JsonUnknownField, Severity::Warning, node, {},
                       where + " has no field '" + it.key().substr(0, 64) + "' (ignored)");
            }
        }
    }

    // [SECTION] Values, paths
    bool readValue(const Json& json, Value& value, NodeId node, const std::string& slot) {
        if (json.is_boolean()) {
            value = json.get<bool>();
        } else if (json.is_number()) {
            value = json.get<double>();
        } else if (json.is_string()) {
            const auto& text = json.get_ref<const std::string&>();
            if (text.size() > options.limits.maxText) {
                error(Code::LimitSize, node, slot, "text longer than the limit");
                return false;
            }
            value = text;
        } else if (json.is_array()) {
            if (json.size() > 16) {
                error(Code::LimitSize, node, slot,
                      "a value has at most 16 numbers, not " + std::to_string(json.size()));
                return false;
            }
            std::vector<double> numbers;
            for (const auto& item : json) {
                if (!item.is_number()) {
                    error(Code::ValueBadShape, node, slot, "a value's array holds numbers only");
                    return false;
                }
                numbers.push_back(item.get<double>());
            }
            value = numbers;
        } else {
            error(Code::ValueBadShape, node, slot,
                  "a value is a number, numbers, text or a boolean");
            return false;
        }
        return true;
    }

    bool checkPath(const std::string& path, NodeId node, const std::string& slot) {
        if (kBuiltinTextures.count(path)) return true;
        if (path.empty() || std::any_of(path.begin(), path.end(), [](char c) {
                return static_cast<unsigned char>(c) < 32 || c == '\\';
            })) {
            error(Code::ValueBadShape, node, slot,
                  "a texture path is not empty and uses '/' between folders");
            return false;
        }
        if (path[0] == '/' || (path.size() > 1 && path[1] == ':')) {
            error(Code::PathAbsolute, node, slot,
                  "texture paths are relative to the material, not absolute");
            return false;
        }
        if (options.projectRoot.empty()) return true;
        // Inside the root once symlinks are followed, as the engine resolves references.
        std::error_code ec;
        fs::path root = fs::weakly_canonical(fs::absolute(options.projectRoot, ec), ec);
        fs::path base = options.file.empty() ? root : fs::absolute(options.file, ec).parent_path();
        fs::path target = fs::weakly_canonical((base / path).lexically_normal(), ec);
        fs::path relative = target.lexically_relative(root);
        if (ec || relative.empty() || *relative.begin() == "..") {
            error(Code::PathOutsideProject, node, slot,
                  "'" + path.substr(0, 200) + "' leaves the project root " + root.string());
            return false;
        }
        return true;
    }

    // [SECTION] Slots
    void readSlot(const Json& entry, Slot& slot, NodeId owner, NodeId wireScope) {
        if (!entry.is_object()) {
            error(Code::JsonShape, owner, slot.name, "a slot's entry is an object");
            return;
        }
        unknownFields(entry, {"value", "from", "forced", "published"}, owner,
                      "slot '" + slot.name + "'");
        if (entry.contains("value")) readSlotValue(entry["value"], slot, owner);
        if (entry.contains("from")) readWire(entry, slot, owner, wireScope);
        if (entry.contains("published")) readPublished(entry["published"], slot, owner);
    }

    void readSlotValue(const Json& json, Slot& slot, NodeId owner) {
        if (json.is_null() && slot.direction == Direction::Input) {
            slot.value = {};
            return;
        }
        Value value;
        if (slot.direction != Direction::Input || !readValue(json, value, owner, slot.name)) return;
        std::string problem = valueProblem(slot.declaredType, value);
        if (!problem.empty()) {
            bool range = problem.find("finite") != std::string::npos;
            error(range ? Code::ValueOutOfRange : Code::ValueBadShape, owner, slot.name, problem);
            return;
        }
        if (auto* text = std::get_if<std::string>(&value);
            text && !checkPath(*text, owner, slot.name))
            return;
        slot.value = std::move(value);
    }

    void readWire(const Json& entry, Slot& slot, NodeId owner, NodeId wireScope) {
        const Json& from = entry["from"];
        if (!from.is_array() || from.size() != 2 || !from[0].is_number_integer() ||
            !from[1].is_string()) {
            error(Code::JsonShape, owner, slot.name, "\"from\" is [node id, \"slot\"]");
            return;
        }
        bool forced =
            entry.contains("forced") && entry["forced"].is_boolean() && entry["forced"].get<bool>();
        auto id = from[0].get<long long>();
        if (id <= 0 || id > options.limits.maxId) {
            error(Code::ConnectionDangling, owner, slot.name,
                  "reads node " + std::to_string(id) + ", which cannot exist");
            return;
        }
        wires.push_back({owner,
                         slot.name,
                         wireScope,
                         {{static_cast<NodeId>(id), from[1].get<std::string>()}, forced}});
    }

    void readPublished(const Json& json, Slot& slot, NodeId owner) {
        if (!json.is_object() || !json.contains("name") || !json["name"].is_string()) {
            error(Code::JsonShape, owner, slot.name,
                  "\"published\" is {\"name\": ..., \"range\": [min, max]}");
            return;
        }
        unknownFields(json, {"name", "range"}, owner, "published");
        std::string name = json["name"].get<std::string>();
        if (name.size() > 256) {
            error(Code::LimitSize, owner, slot.name, "a published name is at most 256 bytes");
            return;
        }
        if (json.contains("range")) {
            const Json& r = json["range"];
            bool ok = r.is_array() && r.size() == 2 && r[0].is_number() && r[1].is_number();
            double lo = ok ? r[0].get<double>() : 0, hi = ok ? r[1].get<double>() : 0;
            if (!ok || !std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi)) {
                error(Code::ValueOutOfRange, owner, slot.name,
                      "a range is [min, max] with min < max");
            } else {
                slot.range = Range{lo, hi};
            }
        }
        slot.published = true;
        slot.displayName = name;
    }

    // [SECTION] Nodes
    void readSettings(const Json& json, Node& node, const NodeDefinition& definition) {
        if (!json.is_object()) {
            error(Code::JsonShape, node.id, {}, "\"settings\" is an object");
            return;
        }
        Settings settings = definition.defaultSettings();
        for (auto it = json.begin(); it != json.end(); ++it) {
            auto known =
                std::find_if(definition.settings.begin(), definition.settings.end(),
                             [&](const SettingDefinition& s) { return s.name == it.key(); });
            if (known == definition.settings.end()) {
                report(Code::SettingUnknown, Severity::Warning, node.id, {},
                       node.type + " has no setting '" + it.key().substr(0, 64) + "'");
                continue;
            }
            Value value;
            if (!readValue(*it, value, node.id, {})) continue;
            if (auto* text = std::get_if<std::string>(&value);
                text && node.type == "Custom GLSL" && !glslDirectiveIn(*text).empty()) {
                error(Code::CustomDirective, node.id, {},
                      glslDirectiveIn(*text) + " is not allowed in a Custom GLSL node");
                continue;
            }
            if (!settingFits(*known, value)) {
                error(
                    Code::SettingBadValue, node.id, {},
                    "setting '" + known->name + "' cannot be " + formatValue(value).substr(0, 64));
                continue;
            }
            settings[known->name] = value;
        }
        std::string problem = configureNode(definition, node, settings);
        if (!problem.empty()) {
            error(Code::SettingBadValue, node.id, {}, problem);
            configureNode(definition, node, definition.defaultSettings());
        }
    }

    static bool settingFits(const SettingDefinition& definition, const Value& value) {
        if (!definition.options.empty()) {
            auto* text = std::get_if<std::string>(&value);
            return text && std::find(definition.options.begin(), definition.options.end(), *text) !=
                               definition.options.end();
        }
        return value.index() == definition.defaultValue.index();
    }

    bool readIdentity(const Json& json, NodeId& id, std::string& type) {
        if (!json.is_object()) {
            error(Code::JsonShape, kNoNode, {}, "a node is an object");
            return false;
        }
        const Json* idJson = json.contains("id") ? &json["id"] : nullptr;
        if (!idJson || !idJson->is_number_integer() || idJson->get<long long>() <= 0 ||
            idJson->get<long long>() > options.limits.maxId) {
            error(Code::NodeBadId, kNoNode, {}, "a node needs an id from 1 to 2^30");
            return false;
        }
        id = static_cast<NodeId>(idJson->get<long long>());
        if (!json.contains("type") || !json["type"].is_string()) {
            error(Code::JsonShape, id, {}, "a node needs a \"type\"");
            return false;
        }
        type = json["type"].get<std::string>();
        if (ids.count(id)) {
            error(Code::NodeDuplicateId, id, {},
                  "two nodes have the id " + std::to_string(id) + " (the second is dropped)");
            return false;
        }
        if (++total > options.limits.maxNodes) {
            if (!limitReported) {
                error(Code::LimitNodes, id, {},
                      "more than " + std::to_string(options.limits.maxNodes) +
                          " nodes (the rest are dropped)");
            }
            limitReported = true;
            return false;
        }
        return true;
    }

    std::optional<Node> readNode(const Json& json, NodeId scope, int depth) {
        NodeId id;
        std::string type;
        if (!readIdentity(json, id, type)) return std::nullopt;
        Node node;
        if (type == kGroupType) {
            if (depth >= options.limits.maxDepth) {
                error(Code::LimitDepth, id, {},
                      "groups nest at most " + std::to_string(options.limits.maxDepth) + " deep");
                return std::nullopt;
            }
            node.type = type;
        } else {
            const NodeDefinition* definition = library.find(type);
            if (!definition || definition->groupTemplate) {
                error(Code::NodeUnknownType, id, {},
                      "no node type '" + type.substr(0, 64) +
                          "' in the library (the node is dropped)");
                return std::nullopt;
            }
            node = makeNode(library, type);
            node.id = id;
            if (json.contains("settings")) readSettings(json["settings"], node, *definition);
        }
        node.id = id;
        ids.insert(id);
        unknownFields(
            json,
            {"id", "type", "name", "settings", "stage", "inputs", "outputs", "nodes", "editor"}, id,
            "the node");
        if (json.contains("name")) {
            if (json["name"].is_string() &&
                json["name"].get_ref<const std::string&>().size() <= 256) {
                node.name = json["name"].get<std::string>();
            } else {
                error(Code::JsonShape, id, {}, "a name is text of at most 256 bytes");
            }
        }
        if (json.contains("stage")) readStage(json["stage"], node);
        if (node.isGroup()) {
            readGroup(json, node, scope, depth);
        } else {
            if (json.contains("inputs")) readSlots(json["inputs"], node, scope, Direction::Input);
            if (json.contains("outputs")) {
                readSlots(json["outputs"], node, scope, Direction::Output);
            }
        }
        readLayout(json, id);
        return node;
    }

    // A bad stage is not worth dropping the node for: it keeps Either and the compiler decides.
    void readStage(const Json& json, Node& node) {
        if (node.isGroup()) {
            report(Code::NodeBadStage, Severity::Warning, node.id, {},
                   "a group has no stage of its own; its nodes each have theirs (ignored)");
            return;
        }
        auto stage = json.is_string() ? stageFromName(json.get<std::string>()) : std::nullopt;
        if (!stage) {
            error(Code::NodeBadStage, node.id, {},
                  "\"stage\" is \"vertex\" or \"fragment\", not " + json.dump().substr(0, 64) +
                      " (the node keeps either: Loom places it)");
            return;
        }
        node.stage = *stage;
    }

    void readSlots(const Json& json, Node& node, NodeId scope, Direction direction) {
        bool inputs = direction == Direction::Input;
        if (!json.is_object()) {
            error(Code::JsonShape, node.id, {},
                  inputs ? "\"inputs\" is an object" : "\"outputs\" is an object");
            return;
        }
        for (auto it = json.begin(); it != json.end(); ++it) {
            Slot* slot = node.findSlot(it.key());
            if (!slot || slot->direction != direction) {
                error(Code::SlotNotFound, node.id, it.key().substr(0, 64),
                      node.type + " has no " + (inputs ? "input '" : "output '") +
                          it.key().substr(0, 64) + "'");
                continue;
            }
            if (!inputs && it->is_object() && it->contains("from")) {
                error(Code::JsonShape, node.id, slot->name,
                      "only inputs and group outputs read wires");
                continue;
            }
            readSlot(*it, *slot, node.id, scope);
        }
    }

    void readGroupSlots(const Json& json, Node& group, Direction direction, NodeId wireScope) {
        if (!json.is_object()) {
            error(Code::JsonShape, group.id, {}, "a group's slots are an object");
            return;
        }
        for (auto it = json.begin(); it != json.end(); ++it) {
            if (it.key().empty() || it.key().size() > 256 || group.findSlot(it.key())) {
                error(Code::SlotDuplicateName, group.id, it.key().substr(0, 64),
                      "slot names are unique and 1 to 256 bytes");
                continue;
            }
            Slot slot = makeGroupSlot(it.key(), direction);
            readSlot(*it, slot, group.id, wireScope);
            (direction == Direction::Input ? group.inputs : group.outputs)
                .push_back(std::move(slot));
        }
    }

    void readGroup(const Json& json, Node& group, NodeId scope, int depth) {
        if (json.contains("inputs")) readGroupSlots(json["inputs"], group, Direction::Input, scope);
        if (json.contains("outputs")) {
            readGroupSlots(json["outputs"], group, Direction::Output, group.id);
        }
        if (json.contains("nodes")) group.children = readNodes(json["nodes"], group.id, depth + 1);
    }

    void readLayout(const Json& json, NodeId id) {
        NodeLayout layout;
        if (json.contains("editor")) {
            const Json& editor = json["editor"];
            if (!editor.is_object()) {
                error(Code::JsonShape, id, {}, "\"editor\" is an object");
            } else {
                unknownFields(editor, {"position", "mode", "hidden"}, id, "editor");
                readEditor(editor, id, layout);
            }
        }
        doc.layout.nodes[id] = layout;
    }

    void readEditor(const Json& editor, NodeId id, NodeLayout& layout) {
        if (editor.contains("position")) {
            const Json& p = editor["position"];
            bool ok = p.is_array() && p.size() == 2 && p[0].is_number() && p[1].is_number();
            double x = ok ? p[0].get<double>() : 0, y = ok ? p[1].get<double>() : 0;
            if (!ok || !std::isfinite(x) || !std::isfinite(y) || std::fabs(x) > kMaxMagnitude ||
                std::fabs(y) > kMaxMagnitude) {
                error(Code::ValueOutOfRange, id, {}, "a position is [x, y] within +-1e9");
            } else {
                layout.position = {x, y};
            }
        }
        if (editor.contains("mode")) {
            auto mode = editor["mode"].is_string()
                            ? windowModeFromName(editor["mode"].get<std::string>())
                            : std::nullopt;
            if (!mode) {
                error(Code::JsonShape, id, {}, "a window mode is minimized, normal or maximized");
            } else {
                layout.mode = *mode;
            }
        }
        if (editor.contains("hidden")) {
            layout.hidden = editor["hidden"].is_boolean() && editor["hidden"].get<bool>();
        }
    }

    std::vector<Node> readNodes(const Json& json, NodeId scope, int depth) {
        std::vector<Node> nodes;
        if (!json.is_array()) {
            error(Code::JsonShape, scope, {}, "\"nodes\" is an array");
            return nodes;
        }
        for (const auto& item : json) {
            if (auto node = readNode(item, scope, depth)) nodes.push_back(std::move(*node));
        }
        std::sort(nodes.begin(), nodes.end(),
                  [](const Node& a, const Node& b) { return a.id < b.id; });
        return nodes;
    }

    // [SECTION] Wires, then repairs
    void connectWires() {
        for (const auto& wire : wires) {
            Node* node = findNode(doc.graph, wire.node);
            Slot* slot = node ? node->findSlot(wire.slot) : nullptr;
            if (!slot) continue;
            if (!sourceExists(wire)) {
                error(Code::ConnectionDangling, wire.node, wire.slot,
                      "reads " + std::to_string(wire.connection.source.node) + "." +
                          wire.connection.source.slot.substr(0, 64) + ", which is not there");
                continue;
            }
            slot->connection = wire.connection;
        }
    }

    bool sourceExists(const PendingWire& wire) {
        const SlotRef& source = wire.connection.source;
        if (wire.scope != kNoNode && source.node == wire.scope) {
            const Slot* slot = findNode(doc.graph, wire.scope)->findSlot(source.slot);
            return slot && slot->direction == Direction::Input;
        }
        const std::vector<Node>* siblings = scopeNodes(doc.graph, wire.scope);
        if (!siblings) return false;
        for (const auto& node : *siblings) {
            if (node.id != source.node) continue;
            const Slot* slot = node.findSlot(source.slot);
            return slot && slot->direction == Direction::Output;
        }
        return false;
    }

    // Cuts the wires that break a rule (type, swizzle, cycle), forces wires across spaces,
    // unpublishes what cannot be published, until the graph breaks no rule.
    void repair() {
        size_t rounds = wires.size() + 4 * static_cast<size_t>(total) + 2;
        for (size_t round = 0; round < rounds; ++round) {
            resolveGraph(doc.graph);
            Diagnostics found = validateGraph(doc.graph);
            bool changed = false;
            for (const auto& d : found) changed = fix(d) || changed;
            if (!changed) {
                for (const auto& d : found) report(d.code, d.severity, d.node, d.slot, d.message);
                return;
            }
        }
    }

    bool fix(const Diagnostic& d) {
        Node* node = findNode(doc.graph, d.node);
        Slot* slot = node ? node->findSlot(d.slot) : nullptr;
        if (!slot) return false;
        switch (d.code) {
            case Code::TypeMismatch:
            case Code::SwizzleMask:
            case Code::Cycle:
            case Code::ConnectionDangling:
                if (!slot->connection) return false;
                report(d.code, Severity::Error, d.node, d.slot, d.message + " (the wire is cut)");
                slot->connection.reset();
                return true;
            case Code::SpaceConflict:
                if (!slot->connection || slot->connection->forced) return false;
                report(d.code, Severity::Warning, d.node, d.slot,
                       d.message + " (kept as a forced connection)");
                slot->connection->forced = true;
                return true;
            case Code::PublishConnected:
            case Code::PublishType:
                report(d.code, Severity::Error, d.node, d.slot, d.message + " (unpublished)");
                slot->published = false;
                slot->displayName.clear();
                slot->range.reset();
                return true;
            default: return false;
        }
    }

    void finish(const Json& graph) {
        connectWires();
        repair();
        NodeId maxId = 0;
        for (NodeId id : ids) maxId = std::max(maxId, id);
        doc.graph.nextId = maxId + 1;
        if (graph.contains("nextId")) {
            const Json& next = graph["nextId"];
            if (next.is_number_integer() && next.get<long long>() > maxId &&
                next.get<long long>() <= options.limits.maxId + 1) {
                doc.graph.nextId = static_cast<NodeId>(next.get<long long>());
            } else {
                error(Code::NodeBadId, kNoNode, {},
                      "\"nextId\" must be above every node id (using " + std::to_string(maxId + 1) +
                          ")");
            }
        }
        std::erase_if(doc.layout.nodes, [&](const auto& entry) {
            return !ids.count(entry.first) || !findNode(doc.graph, entry.first);
        });
        resolveGraph(doc.graph);
    }
};

bool readVersion(const Json& graph, Diagnostics& problems) {
    if (!graph.contains("version") || !graph["version"].is_number_integer()) {
        problems.push_back(
            {Code::GraphVersion, Severity::Error, kNoNode, {}, "the graph has no \"version\""});
        return false;
    }
    auto version = graph["version"].get<long long>();
    if (version != kGraphVersion) {
        problems.push_back({Code::GraphVersion,
                            Severity::Error,
                            kNoNode,
                            {},
                            "graph version " + std::to_string(version) +
                                ": this Loom reads version " + std::to_string(kGraphVersion)});
        return false;
    }
    return true;
}

}  // namespace

Document graphFromJson(const nlohmann::ordered_json& graph, const NodeLibrary& library,
                       const LoadOptions& options, Diagnostics& problems) {
    if (!graph.is_object()) {
        problems.push_back(
            {Code::JsonShape, Severity::Error, kNoNode, {}, "\"graph\" is an object"});
        return {};
    }
    if (!readVersion(graph, problems)) return {};
    Reader reader{library, options, problems, {}, {}, 0, false, {}, {}};
    reader.unknownFields(graph, {"version", "nextId", "nodes"}, kNoNode, "the graph");
    if (graph.contains("nodes")) {
        reader.doc.graph.nodes = reader.readNodes(graph["nodes"], kNoNode, 0);
    }
    reader.finish(graph);
    return std::move(reader.doc);
}

}  // namespace loom::sg
