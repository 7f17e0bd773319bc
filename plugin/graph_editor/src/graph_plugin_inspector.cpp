// The inspector section of an object drawn with the open graph material: its published values
// (numbers, colors, vectors; texture paths as text), edited in place. Takes the plugin's
// state; gives SetValue edits to the session, one undo step per drag.
#include <algorithm>

#include <imgui.h>
#include <shadergraph/compile_graph.h>

#include "graph_plugin_internal.h"

namespace loom::plugin {
namespace {

sg::Value toValue(const float* v, int components) {
    return std::vector<double>(v, v + components);
}

bool drawsWith(const Node& node, const std::shared_ptr<Material>& material) {
    for (const MeshRenderer& r : node.renderers)
        if (r.material == material) return true;
    return false;
}

// One published value's widget; edits go to the session, named so that a drag is one step.
void drawProperty(GraphPluginState& s, const sg::MaterialProperty& p) {
    std::vector<double> numbers = numbersOf(p.value);
    std::string label = p.displayName + "##" + p.name;
    // One undo step per drag: the key names the property and the press that began it.
    auto key = [&] {
        if (ImGui::IsItemActivated()) ++s.inspectorPresses;
        return "inspector:" + p.name + ":" + std::to_string(s.inspectorPresses);
    };
    if (p.kind == sg::PropertyKind::Float || p.kind == sg::PropertyKind::Range) {
        float value = numbers.empty() ? 0.0f : static_cast<float>(numbers[0]);
        bool changed = p.range ? ImGui::SliderFloat(label.c_str(), &value, float(p.range->min),
                                                    float(p.range->max))
                               : ImGui::DragFloat(label.c_str(), &value, 0.01f);
        std::string k = key();
        if (changed) s.session->apply(sg::op::SetValue{p.slot, double(value)}, k);
    } else if (p.kind == sg::PropertyKind::Color && numbers.size() >= 3) {
        float rgb[3] = {float(numbers[0]), float(numbers[1]), float(numbers[2])};
        bool changed = ImGui::ColorEdit3(label.c_str(), rgb);
        std::string k = key();
        if (changed) s.session->apply(sg::op::SetValue{p.slot, toValue(rgb, 3)}, k);
    } else if (p.kind == sg::PropertyKind::Vector && !numbers.empty()) {
        float v[4] = {0, 0, 0, 0};
        int n = static_cast<int>(std::min<size_t>(4, numbers.size()));
        for (int i = 0; i < n; ++i) v[i] = float(numbers[i]);
        bool changed = ImGui::DragScalarN(label.c_str(), ImGuiDataType_Float, v, n, 0.01f);
        std::string k = key();
        if (changed) s.session->apply(sg::op::SetValue{p.slot, toValue(v, n)}, k);
    } else if (auto* path = std::get_if<std::string>(&p.value)) {
        ImGui::Text("%s: %s", p.displayName.c_str(), path->c_str());
    }
}

}  // namespace

void GraphEditorPlugin::drawInspector(EditorContext& e, NodeId node) {
    GraphPluginState& s = *mState;
    if (!s.session || node == kNoNode || !drawsWith(e.scene.node(node), s.material)) return;
    if (!ImGui::CollapsingHeader("Graph material", ImGuiTreeNodeFlags_DefaultOpen)) return;
    ImGui::TextDisabled("%s", s.session->file().filename().string().c_str());
    for (const auto& p : sg::materialProperties(s.session->document().graph)) drawProperty(s, p);
}

}  // namespace loom::plugin
