// The Output node (what the material draws) and the Custom GLSL node.
#include <cctype>
#include <set>
#include <sstream>

#include "nodes/node_declarations.h"
#include "nodes/snippets.h"

namespace loom::sg {

using namespace declare;
using T = SlotType;

namespace {

NodeDefinition outputNode() {
    NodeDefinition d;
    d.type = "Output";
    d.category = "Output";
    d.aliases = {"Master",   "Material Output", "Final Color",
                 "Fragment", "Surface",         "Self-Illumination",
                 "Emission", "Blend Mode",      "Transparency"};
    d.description =
        "What the material draws. Color is the lit color (the Light pass, once per light, "
        "and the ambient terms of lighting nodes in the Base pass); Emission (self-"
        "illumination) is added once, in the Base pass; Vertex Position moves the vertices "
        "(object space). The settings are the render state of the effect file.";
    PortDefinition position = input("Vertex Position", T::Vec3, {}, "object space");
    position.space = Space::Object;
    position.binding = "$objectPosition";
    position.stage = Stage::Vertex;
    PortDefinition alpha = input("Alpha", T::Float, 1.0, "opacity, with Blend alpha");
    alpha.range = Range{0.0, 1.0};
    d.inputs = {input("Color", T::Color, std::vector<double>{0.0, 0.0, 0.0}, "the lit color"),
                alpha,
                input("Emission", T::Color, std::vector<double>{0.0, 0.0, 0.0},
                      "self-illumination, environment reflections"),
                position};
    d.settings = {choice("Blend", {"opaque", "alpha", "additive"}, "how it covers what is behind"),
                  choice("Cull", {"back", "front", "off"}, "which faces are not drawn"),
                  {"Depth Write", {}, true, "whether it hides what is drawn after it"},
                  {"Queue",
                   {"background", "geometry", "alphatest", "transparent", "overlay"},
                   std::string("geometry"),
                   "when it is drawn"}};
    d.glsl =
        "loom_sgColor = {Color};\n"
        "loom_sgAlpha = {Alpha};\n"
        "loom_sgEmission = {Emission};\n"
        "loom_sgVertexPosition = {Vertex Position};";
    return d;
}

// [SECTION] Custom GLSL: ports from "A: vec3, B: float = 0.5" lists
bool parsePort(std::string text, PortDefinition& port, std::string& problem) {
    auto trim = [](std::string s) {
        size_t a = s.find_first_not_of(" \t\n"), b = s.find_last_not_of(" \t\n");
        return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
    };
    std::string value;
    if (auto eq = text.find('='); eq != std::string::npos) {
        value = trim(text.substr(eq + 1));
        text = text.substr(0, eq);
    }
    auto colon = text.find(':');
    if (colon == std::string::npos) {
        return problem = "'" + trim(text) + "' needs 'name: type'", false;
    }
    port.name = trim(text.substr(0, colon));
    auto type = typeFromName(trim(text.substr(colon + 1)));
    if (port.name.empty() || !std::isalpha(static_cast<unsigned char>(port.name[0]))) {
        return problem = "a port name starts with a letter", false;
    }
    if (!type) return problem = "'" + trim(text.substr(colon + 1)) + "' is not a type", false;
    port.type = *type;
    if (value.empty()) return true;
    char* end = nullptr;
    double number = std::strtod(value.c_str(), &end);
    if (!end || *end != '\0') return problem = "default '" + value + "' is not a number", false;
    port.defaultValue = number;
    return true;
}

std::string parsePorts(const Settings& settings, const char* name,
                       std::vector<PortDefinition>& ports) {
    ports.clear();
    auto it = settings.find(name);
    auto* text = it == settings.end() ? nullptr : std::get_if<std::string>(&it->second);
    if (!text) return std::string(name) + " must be text";
    std::stringstream list(*text);
    std::string item, problem;
    while (std::getline(list, item, ',')) {
        if (item.find_first_not_of(" \t\n") == std::string::npos) continue;
        PortDefinition port;
        if (!parsePort(item, port, problem)) return std::string(name) + ": " + problem;
        ports.push_back(port);
    }
    if (ports.size() > 32) return std::string(name) + ": at most 32 ports";
    return "";
}

std::string configureCustom(const Settings& settings, std::vector<PortDefinition>& inputs,
                            std::vector<PortDefinition>& outputs) {
    if (auto problem = parsePorts(settings, "Inputs", inputs); !problem.empty()) return problem;
    if (auto problem = parsePorts(settings, "Outputs", outputs); !problem.empty()) return problem;
    if (outputs.empty()) return "Outputs: a Custom GLSL node needs at least one output";
    std::set<std::string> names;
    for (const auto* list : {&inputs, &outputs}) {
        for (const auto& port : *list) {
            if (!names.insert(port.name).second) return "port '" + port.name + "' twice";
        }
    }
    for (const char* field : {"Code", "Functions"}) {
        auto it = settings.find(field);
        auto* code = it == settings.end() ? nullptr : std::get_if<std::string>(&it->second);
        if (!code) return std::string(field) + " must be text";
        // Placeholders are checked when the graph is compiled: the ports and the code are
        // edited one after the other, and each edit must be allowed on its own.
        if (auto word = glslDirectiveIn(*code); !word.empty()) {
            return std::string(field) + ": " + word + " is not allowed in a Custom GLSL node";
        }
    }
    return "";
}

NodeDefinition customGlsl() {
    NodeDefinition d;
    d.type = "Custom GLSL";
    d.category = "Custom";
    d.aliases = {"Custom Function", "Code", "Shader Code", "Script", "Expression"};
    d.description =
        "Your own GLSL. List the ports as 'name: type' separated by commas (inputs may give a "
        "default: 'Scale: float = 2'), then write Code that assigns every output, using "
        "{Port} for ports and $builtin values (docs/shadergraph.md). Functions holds helper "
        "functions. No preprocessor directives.";
    d.settings = {
        text("Inputs", "In: vec3", "input ports"), text("Outputs", "Out: vec3", "output ports"),
        text("Code", "{Out} = {In};", "statements that assign every output"),
        text("Functions", "", "helper functions, emitted once"),
        choice("Stage", {"either", "vertex", "fragment"}, "the stage the code must run in")};
    d.glsl = "{Code}";
    d.functions = "{Functions}";
    d.configure = configureCustom;
    return d;
}

}  // namespace

std::vector<NodeDefinition> outputNodes() {
    return {outputNode(), customGlsl()};
}

}  // namespace loom::sg
