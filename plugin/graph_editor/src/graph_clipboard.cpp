// Copy and paste of graph nodes as JSON text (the `.mat` "graph" format inside a small
// envelope), so nodes travel between graphs and between editor sessions.
#include <algorithm>
#include <map>
#include <set>

#include "plugin/graph_session.h"

namespace loom::plugin {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

constexpr std::string_view kClipboardKind = "graph-clipboard";
constexpr int kClipboardVersion = 1;
constexpr sg::Vec2 kPasteOffset{40.0, 40.0};  // a paste with no place goes beside the originals

bool isInsertedTransform(const sg::Node& node) {
    const sg::Value* inserted = node.setting("Inserted");
    return node.type == "Transform" && inserted && *inserted == sg::Value(true);
}

// [SECTION] Copying
// Inserted Transforms whose input and every reader are copied come along (they are part of
// the wire between two copied nodes); repeated for chains of them.
void addInsertedTransforms(const std::vector<sg::Node>& siblings, std::set<sg::NodeId>& ids) {
    for (bool grew = true; grew;) {
        grew = false;
        for (const auto& node : siblings) {
            if (ids.count(node.id) || !isInsertedTransform(node)) continue;
            const sg::Slot* in = node.findSlot("In");
            if (!in || !in->connection || !ids.count(in->connection->source.node)) continue;
            bool anyReader = false, readersCopied = true;
            for (const auto& other : siblings) {
                for (const auto& slot : other.inputs) {
                    if (!slot.connection || slot.connection->source.node != node.id) continue;
                    anyReader = true;
                    readersCopied = readersCopied && ids.count(other.id) > 0;
                }
            }
            if (anyReader && readersCopied) grew = ids.insert(node.id).second || grew;
        }
    }
}

// A copied node keeps only the wires from other copied nodes; slots published onto the group
// it came from are published no more (that group is not copied).
sg::Node detachedCopy(const sg::Node& node, const std::set<sg::NodeId>& ids, bool fromGroup) {
    sg::Node copy = node;
    for (auto& slot : copy.inputs) {
        if (slot.connection && !ids.count(slot.connection->source.node)) slot.connection.reset();
    }
    if (!fromGroup) return copy;
    for (auto* list : {&copy.inputs, &copy.outputs}) {
        for (auto& slot : *list) {
            slot.published = false;
            slot.displayName.clear();
            slot.range.reset();
        }
    }
    return copy;
}

std::string absoluteText(const fs::path& file) {
    if (file.empty()) return {};
    std::error_code ec;
    return fs::absolute(file, ec).lexically_normal().generic_string();
}

// [SECTION] Pasting
struct Clipboard {
    sg::Document document;
    fs::path file;
    bool fromGroup = false;
};

sg::Diagnostic clipboardError(sg::Code code, std::string message) {
    return {code, sg::Severity::Error, sg::kNoNode, {}, std::move(message)};
}

std::optional<Clipboard> readClipboard(std::string_view text, const sg::NodeLibrary& library,
                                       sg::Diagnostics& problems) {
    Json json = Json::parse(text.begin(), text.end(), nullptr, false);
    if (json.is_discarded()) {
        problems.push_back(
            clipboardError(sg::Code::JsonSyntax, "the clipboard holds no graph nodes"));
        return std::nullopt;
    }
    bool shaped = json.is_object() && json.value("loom", std::string()) == kClipboardKind &&
                  json.value("version", 0) == kClipboardVersion && json.contains("graph");
    if (!shaped) {
        problems.push_back(clipboardError(sg::Code::JsonShape,
                                          "the clipboard holds JSON, but no Loom graph nodes"));
        return std::nullopt;
    }
    Clipboard clip;
    clip.file = json.value("file", std::string());
    clip.fromGroup = json.value("scope", std::string()) == "group";
    sg::Diagnostics loadProblems;
    clip.document = sg::graphFromJson(json["graph"], library, {}, loadProblems);
    for (auto& d : loadProblems) {
        d.severity = sg::Severity::Warning;  // what could not come along; the rest pastes
        problems.push_back(std::move(d));
    }
    if (clip.document.graph.nodes.empty()) {
        problems.push_back(clipboardError(sg::Code::JsonShape,
                                          "the clipboard holds no nodes this library can make"));
        return std::nullopt;
    }
    return clip;
}

bool isBuiltinTextureName(const std::string& value) {
    return value == "white" || value == "black" || value == "gray" || value == "bump";
}

// Relative texture paths name files next to the material they came from.
void rebaseTexturePaths(sg::Node& root, const fs::path& from, const fs::path& to) {
    if (from.empty() || to.empty() || from.parent_path() == to.parent_path()) return;
    std::error_code ec;
    fs::path fromDir = fs::absolute(from, ec).parent_path();
    fs::path toDir = fs::absolute(to, ec).parent_path();
    sg::forEachNodeIn(root, [&](sg::Node& node) {
        for (auto& slot : node.inputs) {
            auto* path = std::get_if<std::string>(&slot.value);
            bool texture = slot.type == sg::SlotType::Texture2D ||
                           slot.type == sg::SlotType::Cube ||
                           slot.declaredType == sg::SlotType::Texture2D ||
                           slot.declaredType == sg::SlotType::Cube;
            if (!texture || !path || path->empty() || isBuiltinTextureName(*path)) continue;
            if (fs::path(*path).is_absolute()) continue;
            fs::path rebased = (fromDir / *path).lexically_normal().lexically_relative(toDir);
            if (!rebased.empty()) *path = rebased.generic_string();
        }
    });
}

std::set<std::string> publishedNames(const std::vector<sg::Node>& nodes) {
    std::set<std::string> names;
    for (const auto& node : nodes) {
        for (const auto& slot : node.inputs) {
            if (slot.published) names.insert(slot.displayName);
        }
    }
    return names;
}

// Top-level slots stay material properties only from the top level to the top level, under
// a name no property has yet.
void settlePublished(sg::Node& root, bool keepPublished, std::set<std::string>& taken) {
    for (auto* list : {&root.inputs, &root.outputs}) {
        for (auto& slot : *list) {
            if (!slot.published) continue;
            if (keepPublished && taken.insert(slot.displayName).second) continue;
            slot.published = false;
            slot.displayName.clear();
            slot.range.reset();
        }
    }
}

// New ids from `next` for every pasted node (pre-order), wires and layout following.
std::map<sg::NodeId, sg::NodeId> freshIds(std::vector<sg::Node>& roots, sg::NodeId next) {
    std::map<sg::NodeId, sg::NodeId> fresh;
    for (auto& root : roots) {
        sg::forEachNodeIn(root, [&](sg::Node& node) { fresh[node.id] = next++; });
    }
    auto remap = [&](std::optional<sg::Connection>& connection) {
        if (!connection) return;
        auto it = fresh.find(connection->source.node);
        if (it == fresh.end()) {
            connection.reset();
        } else {
            connection->source.node = it->second;
        }
    };
    for (auto& root : roots) {
        sg::forEachNodeIn(root, [&](sg::Node& node) {
            for (auto& slot : node.inputs) remap(slot.connection);
            for (auto& slot : node.outputs) remap(slot.connection);
            node.id = fresh[node.id];
        });
    }
    return fresh;
}

sg::Vec2 topLeft(const Clipboard& clip) {
    sg::Vec2 corner{1e30, 1e30};
    for (const auto& node : clip.document.graph.nodes) {
        auto it = clip.document.layout.nodes.find(node.id);
        sg::Vec2 p = it == clip.document.layout.nodes.end() ? sg::Vec2{} : it->second.position;
        corner = {std::min(corner.x, p.x), std::min(corner.y, p.y)};
    }
    return corner;
}

}  // namespace

std::string copyNodes(const sg::Document& document, const std::vector<sg::NodeId>& nodes,
                      const std::filesystem::path& file) {
    if (nodes.empty()) return {};
    sg::NodeId scope = sg::scopeOf(document.graph, nodes.front());
    const std::vector<sg::Node>* siblings = sg::scopeNodes(document.graph, scope);
    if (!siblings) return {};
    std::set<sg::NodeId> ids;
    for (sg::NodeId id : nodes) {
        if (sg::findNode(document.graph, id) && sg::scopeOf(document.graph, id) == scope) {
            ids.insert(id);
        }
    }
    addInsertedTransforms(*siblings, ids);
    sg::Document copied;
    copied.graph.nextId = document.graph.nextId;
    for (const auto& node : *siblings) {
        if (!ids.count(node.id)) continue;
        copied.graph.nodes.push_back(detachedCopy(node, ids, scope != sg::kNoNode));
        for (sg::NodeId id : sg::subtreeIds(node)) {
            auto it = document.layout.nodes.find(id);
            if (it != document.layout.nodes.end()) copied.layout.nodes[id] = it->second;
        }
    }
    Json clipboard = {{"loom", kClipboardKind},
                      {"version", kClipboardVersion},
                      {"file", absoluteText(file)},
                      {"scope", scope == sg::kNoNode ? "top" : "group"},
                      {"graph", sg::graphToJson(copied)}};
    return sg::formatJson(clipboard);
}

std::optional<sg::op::Batch> pasteOperation(const sg::Document& document,
                                            const sg::NodeLibrary& library,
                                            std::string_view clipboard, sg::NodeId scope,
                                            std::optional<sg::Vec2> at,
                                            const std::filesystem::path& file,
                                            sg::Diagnostics& problems) {
    std::optional<Clipboard> clip = readClipboard(clipboard, library, problems);
    if (!clip) return std::nullopt;
    const std::vector<sg::Node>* siblings = sg::scopeNodes(document.graph, scope);
    if (!siblings) {
        problems.push_back({sg::Code::NotAGroup,
                            sg::Severity::Error,
                            scope,
                            {},
                            "nodes can only be pasted into a group"});
        return std::nullopt;
    }
    sg::Vec2 corner = topLeft(*clip);
    sg::Vec2 shift = at ? sg::Vec2{at->x - corner.x, at->y - corner.y} : kPasteOffset;
    std::vector<sg::Node> roots = clip->document.graph.nodes;
    std::map<sg::NodeId, sg::NodeId> fresh = freshIds(roots, document.graph.nextId);
    bool keepPublished = scope == sg::kNoNode && !clip->fromGroup;
    std::set<std::string> taken = publishedNames(*siblings);
    sg::op::Batch batch;
    for (auto& root : roots) {
        rebaseTexturePaths(root, clip->file, file);
        settlePublished(root, keepPublished, taken);
        std::vector<sg::NodeId> subtree = sg::subtreeIds(root);
        std::set<sg::NodeId> inside(subtree.begin(), subtree.end());
        sg::op::AddNode add{scope, root, {}, {}};
        for (const auto& [old, id] : fresh) {
            auto it = clip->document.layout.nodes.find(old);
            if (it == clip->document.layout.nodes.end() || !inside.count(id)) continue;
            if (id != root.id) {
                add.inner[id] = it->second;
                continue;
            }
            add.layout = it->second;
            add.layout.position = {it->second.position.x + shift.x,
                                   it->second.position.y + shift.y};
        }
        batch.steps.push_back(std::move(add));
    }
    return batch;
}

}  // namespace loom::plugin
