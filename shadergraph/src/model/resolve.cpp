// Whole-graph rules: resolution written back into the slots, and validation.
#include "model/flat_view.h"
#include "shadergraph/compile_graph.h"

namespace loom::sg {
namespace {

void resolveGroupSlots(const FlatView& flat, const Resolution& resolution, Node& group) {
    auto take = [&](Slot& slot, const Slot* real) {
        slot.type = real ? resolution.types.at(real) : SlotType::Generic;
        slot.space = real ? resolution.spaces.at(real) : Space::Generic;
    };
    for (auto& slot : group.inputs) {
        const Slot* real = nullptr;
        if (slot.connection) {
            real = flat.follow(*slot.connection, flat.groupScope.at(group.id)).slot;
        } else if (auto it = flat.groupInputReader.find(&slot); it != flat.groupInputReader.end()) {
            real = flat.wires[it->second].reader;
        }
        take(slot, real);
    }
    for (auto& slot : group.outputs) {
        take(slot, slot.connection ? flat.follow(*slot.connection, group.id).slot : nullptr);
    }
}

void checkSwizzles(const FlatView& flat, const Resolution& resolution, Diagnostics& problems) {
    for (const auto& flatNode : flat.nodes) {
        for (const auto& slot : flatNode.node->inputs) {
            SlotType type = resolution.types.at(&slot);
            if (slot.minComponents == 0 || type == SlotType::Generic) continue;
            if (componentCount(type) >= slot.minComponents) continue;
            problems.push_back({Code::SwizzleMask, Severity::Error, flatNode.node->id, slot.name,
                                "the mask reads component " + std::to_string(slot.minComponents) +
                                    " but a " + std::string(typeName(type)) + " has only " +
                                    std::to_string(componentCount(type)) +
                                    ": change the mask or the input"});
        }
    }
}

void checkValues(const FlatView& flat, Diagnostics& problems) {
    for (const auto& flatNode : flat.nodes) {
        for (const auto& slot : flatNode.node->inputs) {
            if (slot.declaredType == SlotType::Generic) continue;  // fitted when compiled
            std::string problem = valueProblem(slot.declaredType, slot.value);
            if (problem.empty()) continue;
            problems.push_back(
                {Code::ValueBadShape, Severity::Error, flatNode.node->id, slot.name, problem});
        }
    }
}

void checkPublished(const Graph& graph, Diagnostics& problems) {
    for (const auto& node : graph.nodes) {
        for (const auto& slot : node.inputs) {
            if (!slot.published) continue;
            PropertyKind kind;
            if (slot.connection) {
                problems.push_back({Code::PublishConnected, Severity::Error, node.id, slot.name,
                                    "a published input must not be connected"});
            } else if (!propertyKindFor(slot.type, slot.range.has_value(), kind)) {
                problems.push_back(
                    {Code::PublishType, Severity::Error, node.id, slot.name,
                     "a " + std::string(typeName(slot.type)) + " cannot be a material property"});
            }
        }
    }
}

}  // namespace

void resolveGraph(Graph& graph) {
    FlatView flat = buildFlatView(graph);
    Resolution resolution = resolveFlat(flat);
    for (const auto& flatNode : flat.nodes) {
        for (auto* list : {&flatNode.node->inputs, &flatNode.node->outputs}) {
            for (auto& slot : *list) {
                slot.type = resolution.types.at(&slot);
                slot.space = resolution.spaces.at(&slot);
            }
        }
    }
    for (const auto& [id, group] : flat.groups) resolveGroupSlots(flat, resolution, *group);
}

Diagnostics validateGraph(const Graph& graph) {
    FlatView flat = buildFlatView(const_cast<Graph&>(graph));
    Diagnostics problems = flat.problems;
    Resolution resolution = resolveFlat(flat);
    problems.insert(problems.end(), resolution.problems.begin(), resolution.problems.end());
    Diagnostics cycles = findCycles(flat);
    problems.insert(problems.end(), cycles.begin(), cycles.end());
    checkSwizzles(flat, resolution, problems);
    checkValues(flat, problems);
    checkPublished(graph, problems);
    return problems;
}

}  // namespace loom::sg
