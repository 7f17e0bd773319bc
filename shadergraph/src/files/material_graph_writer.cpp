// Writing the "graph" object of a graph material canonically (material_file.h): nodes by id,
// keys in a fixed order, only what differs from a node's defaults where older files had
// nothing (an Either stage, a normal window); a group definition file from a group node.
// Takes a Document, gives JSON (json_format.cpp makes it text).
#include "shadergraph/material_file.h"

namespace loom::sg {
namespace {

using Json = nlohmann::ordered_json;

Json valueToJson(const Value& value) {
    if (auto* b = std::get_if<bool>(&value)) return *b;
    if (auto* d = std::get_if<double>(&value)) return *d;
    if (auto* s = std::get_if<std::string>(&value)) return *s;
    if (auto* v = std::get_if<std::vector<double>>(&value)) return Json(*v);
    return nullptr;
}

// `null` marks an input set to no value where the node's default is a literal (inputs with a
// built-in default, and group slots, have no value by default).
Json slotJson(const Slot& slot, bool groupSlot) {
    Json entry = Json::object();
    bool none = std::holds_alternative<std::monostate>(slot.value);
    if (slot.direction == Direction::Input && (!none || (slot.binding.empty() && !groupSlot))) {
        entry["value"] = valueToJson(slot.value);
    }
    if (slot.connection) {
        entry["from"] = Json::array({slot.connection->source.node, slot.connection->source.slot});
        if (slot.connection->forced) entry["forced"] = true;
    }
    if (slot.published) {
        Json published = {{"name", slot.displayName}};
        if (slot.range) published["range"] = Json::array({slot.range->min, slot.range->max});
        entry["published"] = published;
    }
    return entry;
}

Json layoutJson(const NodeLayout& layout) {
    Json editor = {{"position", Json::array({layout.position.x, layout.position.y})}};
    if (layout.mode != WindowMode::Normal) {
        editor["mode"] = std::string(windowModeName(layout.mode));
    }
    if (layout.hidden) editor["hidden"] = true;
    return editor;
}

Json nodeJson(const Node& node, const Layout& layout) {
    Json json = {{"id", node.id}, {"type", node.type}};
    if (!node.name.empty()) json["name"] = node.name;
    if (!node.settings.empty()) {
        Json settings = Json::object();
        for (const auto& [name, value] : node.settings) settings[name] = valueToJson(value);
        json["settings"] = settings;
    }
    // Only an override is written, so files from before overrides keep their bytes.
    if (node.stage != Stage::Either) json["stage"] = std::string(stageName(node.stage));
    Json inputs = Json::object(), outputs = Json::object();
    for (const auto& slot : node.inputs) {
        Json entry = slotJson(slot, node.isGroup());
        if (!entry.empty() || node.isGroup()) inputs[slot.name] = entry;
    }
    if (!inputs.empty()) json["inputs"] = inputs;
    for (const auto& slot : node.outputs) {  // group outputs, and outputs published onto groups
        Json entry = slotJson(slot, node.isGroup());
        if (!entry.empty() || node.isGroup()) outputs[slot.name] = entry;
    }
    if (!outputs.empty()) json["outputs"] = outputs;
    if (node.isGroup()) {
        Json children = Json::array();
        for (const auto& child : node.children) children.push_back(nodeJson(child, layout));
        json["nodes"] = children;
    }
    auto it = layout.nodes.find(node.id);
    json["editor"] = layoutJson(it == layout.nodes.end() ? NodeLayout{} : it->second);
    return json;
}

}  // namespace

nlohmann::ordered_json graphToJson(const Document& document) {
    Json nodes = Json::array();
    for (const auto& node : document.graph.nodes) nodes.push_back(nodeJson(node, document.layout));
    return {{"version", kGraphVersion}, {"nextId", document.graph.nextId}, {"nodes", nodes}};
}

std::string saveGroupDefinition(const Document& document, NodeId group, const std::string& type,
                                const std::string& category, const std::string& description) {
    const Node* found = findNode(document.graph, group);
    if (!found || !found->isGroup()) return {};
    Node node = *found;
    for (auto& slot : node.inputs) {  // the wires and properties belong to this graph
        slot.connection.reset();
        slot.published = false;
        slot.displayName.clear();
        slot.range.reset();
    }
    Json json = {{"version", kGraphVersion},
                 {"type", type},
                 {"category", category},
                 {"description", description},
                 {"group", nodeJson(node, document.layout)}};
    return formatJson(json);
}

}  // namespace loom::sg