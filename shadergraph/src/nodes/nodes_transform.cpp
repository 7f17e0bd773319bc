// The Transform node: converts a vec3 between spaces. Connecting two slots of different
// spaces inserts one (thesis fig. 5.3, 8.4); users may also place it themselves.
#include "nodes/node_declarations.h"
#include "nodes/snippets.h"

namespace loom::sg {

using namespace declare;

namespace {

const std::vector<std::string> kSpaces = {"object", "world", "tangent", "view"};

Space settingSpace(const Settings& settings, const char* name) {
    auto it = settings.find(name);
    auto* text = it == settings.end() ? nullptr : std::get_if<std::string>(&it->second);
    auto space = text ? spaceFromName(*text) : std::nullopt;
    return space ? *space : Space::Generic;
}

VectorKind settingKind(const Settings& settings) {
    auto it = settings.find("Kind");
    auto* text = it == settings.end() ? nullptr : std::get_if<std::string>(&it->second);
    auto kind = text ? vectorKindFromName(*text) : std::nullopt;
    return kind ? *kind : VectorKind::Direction;
}

std::string configureTransform(const Settings& settings, std::vector<PortDefinition>& inputs,
                               std::vector<PortDefinition>& outputs) {
    Space from = settingSpace(settings, "From"), to = settingSpace(settings, "To");
    if (from == Space::Generic || to == Space::Generic) return "From and To must name spaces";
    inputs[0].space = from;
    outputs[0].space = to;
    outputs[0].vector = settingKind(settings);
    return "";
}

std::string emitTransform(const Settings& settings) {
    SpaceConversion conversion = spaceConversion(
        settingSpace(settings, "From"), settingSpace(settings, "To"), settingKind(settings));
    return "{Out} = " + conversion.glsl + ";";
}

NodeDefinition transform() {
    NodeDefinition d;
    d.type = "Transform";
    d.category = "Transform";
    d.aliases = {"Space Transform", "Vector Transform", "Change Space", "Convert Space"};
    d.description =
        "Converts a vector between object, world, tangent and view space. Points move with "
        "the object; directions only turn; normals stay perpendicular to the surface. Loom "
        "inserts one wherever two spaces meet; deleting an inserted one keeps a direct "
        "(forced) connection.";
    d.inputs = {input("In", SlotType::Vec3, std::vector<double>{0.0, 0.0, 0.0})};
    d.outputs = {output("Out", SlotType::Vec3)};
    d.settings = {choice("From", kSpaces, "the space of the input"),
                  {"To", kSpaces, std::string("world"), "the space of the output"},
                  choice("Kind", {"direction", "point", "normal"}, "what the vector is"),
                  {"Inserted", {}, false, "inserted by a connection (deleting it keeps one)"}};
    d.glsl = "{Out} = {In};";
    d.configure = configureTransform;
    d.emit = emitTransform;
    d.linear = true;
    return d;
}

}  // namespace

std::vector<NodeDefinition> transformNodes() {
    return {transform()};
}

}  // namespace loom::sg
