// Where every node, slot and wire of a scope goes, in graph units, and what is under a point.
// A node's size follows from its slots and window mode (thesis §5.2): the user never sizes
// a node. Inputs sit at the top, outputs below them, the preview at the bottom (fig. 5.1).
#include <algorithm>
#include <cfloat>
#include <cmath>

#include "graph_editor_internal.h"

namespace loom::plugin::ui {
namespace {

ImVec2 add(ImVec2 a, ImVec2 b) {
    return {a.x + b.x, a.y + b.y};
}

float distance(ImVec2 a, ImVec2 b) {
    return std::hypot(a.x - b.x, a.y - b.y);
}

bool isShownSetting(const sg::SettingDefinition& setting) {
    return !isHiddenSetting(setting.name);
}

float settingEditorWidth(const sg::SettingDefinition& setting) {
    if (!setting.options.empty()) {
        float widest = 0.0f;
        for (const auto& option : setting.options) widest = std::max(widest, textWidth(option));
        return widest + 28.0f;  // the combo's arrow
    }
    if (std::holds_alternative<bool>(setting.defaultValue)) return kRowHeight;
    if (std::holds_alternative<double>(setting.defaultValue)) return 60.0f;
    return 110.0f;
}

// [SECTION] One node
std::string settingText(const sg::Node& node, const char* setting) {
    const sg::Value* value = node.setting(setting);
    const auto* text = value ? std::get_if<std::string>(value) : nullptr;
    return text ? *text : std::string("?");
}

SlotBox slotBox(const sg::Slot& slot, sg::NodeId owner, bool output) {
    SlotBox box;
    box.name = slot.name;
    box.label = slot.published && !slot.displayName.empty() ? slot.displayName : slot.name;
    box.output = output;
    box.ref = {owner, slot.name};
    box.type = slot.type;
    box.accepts = slot.accepts;
    box.connected = slot.connection.has_value();
    box.published = slot.published;
    return box;
}

// A setting's row: a code setting's editor is sized by its text (what is being typed into it).
SettingRow settingRow(const NodeBox& box, const sg::SettingDefinition& setting,
                      const LayoutInputs& in, float y, float& editorWidth) {
    SettingRow row{setting.name, y, kRowHeight, false};
    editorWidth = settingEditorWidth(setting);
    if (!isCodeSetting(*box.definition, setting)) return row;
    const sg::Value* value = box.node->setting(setting.name);
    const std::string* text = value ? std::get_if<std::string>(value) : nullptr;
    if (in.typed && in.typing == sg::SlotRef{box.id, setting.name}) text = in.typed;
    ImVec2 size = codeEditorSize(text ? *text : std::string());
    row.code = true;
    row.height = std::max(kRowHeight, size.y + kCodeRowMargin);
    editorWidth = size.x;
    return row;
}

// Rows top to bottom; the width grows to fit every row.
void layoutRows(NodeBox& box, const LayoutInputs& in, bool showEditors) {
    float y = kTitleHeight + kPadding * 0.5f;
    float width = std::max(kMinNodeWidth, textWidth(box.title) + 3.0f * kPadding + kModeButtonSize +
                                              2.0f * kRowHeight);
    if (box.definition && box.kind == BoxKind::Node) {
        for (const auto& setting : box.definition->settings) {
            if (!isShownSetting(setting)) continue;
            float editor = 0.0f;
            box.settings.push_back(settingRow(box, setting, in, y, editor));
            width = std::max(width,
                             kLabelInset + textWidth(setting.name) + kPadding + editor + kPadding);
            y += box.settings.back().height;
        }
    }
    float labels = 0.0f, editors = 0.0f;
    for (auto& slot : box.inputs) {
        slot.rowY = y;
        y += kRowHeight;
        labels = std::max(labels, textWidth(slot.label));
        const sg::Slot* model = showEditors ? box.node->findSlot(slot.name) : nullptr;
        if (!model || slot.connected) continue;
        ValueEditor editor = valueEditorFor(*model);
        float w =
            editor.shape == EditorShape::Binding ? textWidth(model->binding) : editorWidth(editor);
        editors = std::max(editors, w);
    }
    box.editorX = kLabelInset + labels + kPadding;
    width = std::max(width, box.editorX + editors + kPadding);
    for (auto& slot : box.outputs) {
        slot.rowY = y;
        y += kRowHeight;
        width = std::max(width, kLabelInset * 2.0f + textWidth(slot.label));
    }
    if (box.mode == sg::WindowMode::Maximized && box.kind == BoxKind::Node) {
        box.previewY = y + kPadding * 0.5f;
        y = box.previewY + kPreviewSize + kPadding * 0.5f;
        width = std::max(width, kPreviewSize + 2.0f * kPadding);
    }
    box.size = {width, y + kPadding * 0.5f};
}

// Minimized: only the title bar; wires meet its sides (thesis §5.1). A thin Transform's two
// slots sit on the sides of its bar, and can be grabbed there.
void placeAnchors(NodeBox& box) {
    bool bar = box.mode == sg::WindowMode::Minimized || box.thin;
    for (auto* list : {&box.inputs, &box.outputs}) {
        for (auto& slot : *list) {
            float x = slot.output ? box.size.x : 0.0f;
            float y = bar ? kTitleHeight * 0.5f : slot.rowY + kRowHeight * 0.5f;
            slot.shown = box.thin || !bar;
            slot.anchor = add(box.position, {x, y});
        }
    }
}

NodeBox nodeBox(const sg::Node& node, const sg::NodeLibrary& library, const sg::NodeLayout& layout,
                const LayoutInputs& in, ImVec2 offset) {
    NodeBox box;
    box.id = node.id;
    box.node = &node;
    box.definition = node.isGroup() ? nullptr : library.find(node.type);
    box.title = node.title();
    box.category = node.isGroup() ? "Group" : box.definition ? box.definition->category : "";
    box.mode = layout.mode;
    box.position = {float(layout.position.x) + offset.x, float(layout.position.y) + offset.y};
    for (const auto& slot : node.inputs) box.inputs.push_back(slotBox(slot, node.id, false));
    for (const auto& slot : node.outputs) box.outputs.push_back(slotBox(slot, node.id, true));
    if (isInsertedTransform(node)) {
        box.thin = true;
        box.title = settingText(node, "From") + " -> " + settingText(node, "To");
        box.size = {textWidth(box.title) + 2.0f * kLabelInset, kTitleHeight};
    } else if (box.mode == sg::WindowMode::Minimized) {
        box.size = {std::max(kMinNodeWidth * 0.75f,
                             textWidth(box.title) + 3.0f * kPadding + kModeButtonSize + kRowHeight),
                    kTitleHeight};
    } else {
        layoutRows(box, in, true);
    }
    placeAnchors(box);
    return box;
}

// The empty slot at the end of an edge: a wire dropped on it (or from it) adds a group slot.
SlotBox newEdgeSlot(const sg::Node& group, bool inputs) {
    SlotBox slot;
    slot.label = "+";
    slot.output = inputs;
    slot.ref = {group.id, ""};
    slot.accepts = ~sg::TypeSet(0);
    slot.edge = slot.newSlot = true;
    return slot;
}

// Inside a group its own slots are the scope's edges: its inputs are sources on the left,
// its outputs targets on the right.
NodeBox edgeBox(const sg::Node& group, BoxKind kind) {
    NodeBox box;
    box.id = group.id;
    box.kind = kind;
    box.node = &group;
    box.category = "Group";
    bool inputs = kind == BoxKind::GroupInputs;
    box.title = inputs ? "Group inputs" : "Group outputs";
    for (const auto& slot : inputs ? group.inputs : group.outputs) {
        SlotBox edge = slotBox(slot, group.id, inputs);
        edge.edge = true;
        (inputs ? box.outputs : box.inputs).push_back(std::move(edge));
    }
    (inputs ? box.outputs : box.inputs).push_back(newEdgeSlot(group, inputs));
    layoutRows(box, {}, false);
    return box;
}

void placeEdges(ScopeGeometry& g) {
    ImVec2 lo{FLT_MAX, FLT_MAX}, hi{-FLT_MAX, -FLT_MAX};
    for (const auto& box : g.boxes) {
        if (box.kind != BoxKind::Node) continue;
        lo = {std::min(lo.x, box.position.x), std::min(lo.y, box.position.y)};
        hi = {std::max(hi.x, box.max().x), std::max(hi.y, box.max().y)};
    }
    if (lo.x > hi.x) lo = hi = {0.0f, 0.0f};
    float middle = (lo.y + hi.y) * 0.5f;
    for (int index : {g.groupInputs, g.groupOutputs}) {
        if (index < 0) continue;
        NodeBox& box = g.boxes[size_t(index)];
        bool left = box.kind == BoxKind::GroupInputs;
        box.position = {left ? lo.x - box.size.x - 80.0f : hi.x + 80.0f,
                        middle - box.size.y * 0.5f};
        placeAnchors(box);
    }
}

// [SECTION] Wires
bool hasReaders(const std::vector<sg::Node>& siblings, const sg::Node* owner, sg::NodeId id) {
    auto reads = [id](const sg::Slot& slot) {
        return slot.connection && slot.connection->source.node == id;
    };
    for (const auto& node : siblings) {
        if (std::any_of(node.inputs.begin(), node.inputs.end(), reads)) return true;
    }
    return owner && std::any_of(owner->outputs.begin(), owner->outputs.end(), reads);
}

const sg::Node* sibling(const std::vector<sg::Node>& siblings, sg::NodeId id) {
    for (const auto& node : siblings) {
        if (node.id == id) return &node;
    }
    return nullptr;
}

void addWire(ScopeGeometry& g, const std::vector<sg::Node>& siblings, const NodeBox& box,
             const SlotBox& target) {
    const sg::Slot* slot = box.node->findSlot(target.name);
    if (!slot || !slot->connection) return;
    WireShape wire;
    wire.target = target.ref;
    wire.source = slot->connection->source;
    while (g.hiddenTransforms.count(wire.source.node)) {
        const sg::Slot* in = sibling(siblings, wire.source.node)->findSlot("In");
        wire.via.push_back(wire.source.node);
        wire.source = in->connection->source;
    }
    const SlotBox* from = g.findSlot(wire.source, true);
    if (!from) return;
    wire.from = from->anchor;
    wire.to = target.anchor;
    wire.type = from->type;
    g.wires.push_back(std::move(wire));
}

}  // namespace

bool isInsertedTransform(const sg::Node& node) {
    const sg::Value* inserted = node.setting("Inserted");
    return node.type == "Transform" && inserted && *inserted == sg::Value(true);
}

bool isHiddenSetting(const std::string& setting) {
    return setting == "Inserted";
}

bool isCodeSetting(const sg::NodeDefinition& definition, const sg::SettingDefinition& setting) {
    if (!setting.options.empty() || !std::holds_alternative<std::string>(setting.defaultValue))
        return false;
    std::string placeholder = "{" + setting.name + "}";
    return definition.glsl == placeholder || definition.baseGlsl == placeholder ||
           definition.functions == placeholder;
}

ImVec2 codeEditorSize(const std::string& code) {
    int lines = 0;
    float widest = 0.0f;
    for (size_t start = 0; start <= code.size(); ++lines) {
        size_t end = std::min(code.find('\n', start), code.size());
        widest = std::max(widest, textWidth(code.substr(start, end - start)));
        start = end + 1;
    }
    ImFont* font = ImGui::GetFont();
    float line = font->FontSize * ImGui::GetIO().FontGlobalScale;
    // Frame padding around the text, and room for a scrollbar past the largest size.
    float height = float(std::clamp(lines, kCodeMinLines, kCodeMaxLines)) * line + 8.0f;
    return {std::clamp(widest + 24.0f, kCodeMinWidth, kCodeMaxWidth), height};
}

float textWidth(const std::string& text) {
    ImFont* font = ImGui::GetFont();
    float size = font->FontSize * ImGui::GetIO().FontGlobalScale;
    return font->CalcTextSizeA(size, FLT_MAX, 0.0f, text.c_str()).x;
}

// [SECTION] The scope
const NodeBox* ScopeGeometry::find(sg::NodeId id) const {
    auto it = nodeBox.find(id);
    return it == nodeBox.end() ? nullptr : &boxes[it->second];
}

const SlotBox* ScopeGeometry::findSlot(const sg::SlotRef& ref, bool output) const {
    const NodeBox* box = nullptr;
    if (ref.node == scope && scope != sg::kNoNode) {
        int edge = output ? groupInputs : groupOutputs;
        box = edge < 0 ? nullptr : &boxes[size_t(edge)];
    } else {
        box = find(ref.node);
    }
    if (!box) return nullptr;
    for (const auto& slot : output ? box->outputs : box->inputs) {
        if (slot.name == ref.slot) return &slot;
    }
    return nullptr;
}

ScopeGeometry layoutScope(const sg::Document& document, const sg::NodeLibrary& library,
                          const LayoutInputs& in) {
    ScopeGeometry g;
    g.scope = in.scope;
    const std::vector<sg::Node>* siblings = sg::scopeNodes(document.graph, in.scope);
    if (!siblings) return g;
    const sg::Node* owner =
        in.scope == sg::kNoNode ? nullptr : sg::findNode(document.graph, in.scope);
    for (const auto& node : *siblings) {
        auto layout = document.layout.nodes.find(node.id);
        bool hidden = layout != document.layout.nodes.end() && layout->second.hidden;
        const sg::Slot* input = node.findSlot("In");
        if (isInsertedTransform(node) && (hidden || !in.showTransforms) && input &&
            input->connection && hasReaders(*siblings, owner, node.id)) {
            g.hiddenTransforms.insert(node.id);
        }
    }
    std::vector<NodeBox> unselected, selected;
    for (const auto& node : *siblings) {
        if (g.hiddenTransforms.count(node.id)) continue;
        auto it = document.layout.nodes.find(node.id);
        sg::NodeLayout layout = it == document.layout.nodes.end() ? sg::NodeLayout{} : it->second;
        bool isSelected = in.selection && in.selection->count(node.id);
        NodeBox box = nodeBox(node, library, layout, in, isSelected ? in.dragOffset : ImVec2{0, 0});
        box.selected = isSelected;
        (isSelected ? selected : unselected).push_back(std::move(box));
    }
    g.boxes = std::move(unselected);
    for (auto& box : selected) g.boxes.push_back(std::move(box));
    for (size_t i = 0; i < g.boxes.size(); ++i) g.nodeBox[g.boxes[i].id] = i;
    if (owner) {
        g.groupInputs = int(g.boxes.size());
        g.boxes.push_back(edgeBox(*owner, BoxKind::GroupInputs));
        g.groupOutputs = int(g.boxes.size());
        g.boxes.push_back(edgeBox(*owner, BoxKind::GroupOutputs));
        placeEdges(g);
    }
    for (const auto& box : g.boxes) {
        if (box.kind == BoxKind::GroupInputs) continue;
        for (const auto& slot : box.inputs) addWire(g, *siblings, box, slot);
    }
    for (auto& wire : g.wires) {
        const NodeBox* a = g.find(wire.source.node);
        const NodeBox* b = g.find(wire.target.node);
        wire.highlighted = (a && a->selected) || (b && b->selected);
    }
    return g;
}

// [SECTION] Screen space and hit tests
ImVec2 toScreen(const ViewTransform& view, ImVec2 origin, ImVec2 graph) {
    return {origin.x + view.pan.x + graph.x * view.zoom,
            origin.y + view.pan.y + graph.y * view.zoom};
}

ImVec2 toGraph(const ViewTransform& view, ImVec2 origin, ImVec2 screen) {
    return {(screen.x - origin.x - view.pan.x) / view.zoom,
            (screen.y - origin.y - view.pan.y) / view.zoom};
}

Hit hitTest(const ScopeGeometry& g, const ViewTransform& view, ImVec2 origin, ImVec2 mouse) {
    Hit hit;
    float slotRadius = std::max(kSlotHitRadius, kSlotRadius * view.zoom + 3.0f);
    for (size_t i = g.boxes.size(); i-- > 0;) {
        const NodeBox& box = g.boxes[i];
        for (const auto* list : {&box.inputs, &box.outputs}) {
            for (const auto& slot : *list) {
                if (!slot.shown ||
                    distance(toScreen(view, origin, slot.anchor), mouse) > slotRadius) {
                    continue;
                }
                return {HitKind::Slot, int(i), -1, slot.ref, slot.output};
            }
        }
        ImVec2 lo = toScreen(view, origin, box.position), hi = toScreen(view, origin, box.max());
        if (mouse.x < lo.x || mouse.y < lo.y || mouse.x > hi.x || mouse.y > hi.y) continue;
        hit = {HitKind::Body, int(i), -1, {box.id, {}}, false};
        if (mouse.y <= lo.y + kTitleHeight * view.zoom) {
            float button = hi.x - (kPadding + kModeButtonSize) * view.zoom;
            bool onButton = box.kind == BoxKind::Node && !box.thin && mouse.x >= button;
            hit.kind = onButton ? HitKind::ModeButton : HitKind::Title;
        }
        return hit;
    }
    for (size_t w = 0; w < g.wires.size(); ++w) {
        if (g.wires[w].via.empty()) continue;
        ImVec2 from = toScreen(view, origin, g.wires[w].from);
        ImVec2 to = toScreen(view, origin, g.wires[w].to);
        ImVec2 middle{(from.x + to.x) * 0.5f, (from.y + to.y) * 0.5f};
        if (distance(middle, mouse) <= kMarkerRadius + 4.0f) {
            return {HitKind::HiddenTransform, -1, int(w), {g.wires[w].via.back(), {}}, false};
        }
    }
    return hit;
}

bool mayConnect(const SlotBox& source, const SlotBox& target) {
    // A new group slot takes any type, from or to a node of the scope.
    if (source.newSlot || target.newSlot) return !(source.edge && target.edge) && !target.published;
    bool sameNode = source.ref.node == target.ref.node && !(source.edge && target.edge);
    if (target.published || sameNode) return false;
    sg::SlotType from = source.type, to = target.type;
    if (from == sg::SlotType::Generic || to == sg::SlotType::Generic) {
        return to != sg::SlotType::Generic || from == sg::SlotType::Generic ||
               (target.accepts & sg::typeBit(from)) != 0;
    }
    return sg::compatibility(from, to).allowed;
}

const SlotBox* snapTarget(const ScopeGeometry& g, const ViewTransform& view, ImVec2 origin,
                          const SlotBox& source, ImVec2 mouse) {
    const SlotBox* best = nullptr;
    float bestDistance = kSnapDistance;
    for (const auto& box : g.boxes) {
        if (box.kind == BoxKind::GroupInputs) continue;
        for (const auto& slot : box.inputs) {
            if (!slot.shown || !mayConnect(source, slot)) continue;
            float d = distance(toScreen(view, origin, slot.anchor), mouse);
            if (d <= bestDistance) best = &slot, bestDistance = d;
        }
    }
    return best;
}

}  // namespace loom::plugin::ui
