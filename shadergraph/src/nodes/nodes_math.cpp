// Math nodes. Most are generic: they take the type of what they are connected to (thesis
// §5.3.1), and a float input spreads over a vector (broadcast).
#include <set>

#include "nodes/node_declarations.h"

namespace loom::sg {

using namespace declare;
using T = SlotType;

namespace {

NodeDefinition math(std::string type, std::vector<std::string> aliases,
                    std::vector<PortDefinition> inputs, std::string glsl, std::string description,
                    bool linear = false, PortDefinition out = output("Out")) {
    NodeDefinition d;
    d.type = std::move(type);
    d.category = "Math";
    d.aliases = std::move(aliases);
    d.description = std::move(description);
    d.inputs = std::move(inputs);
    d.outputs = {std::move(out)};
    d.glsl = std::move(glsl);
    d.linear = linear;
    return d;
}

NodeDefinition unary(std::string type, std::vector<std::string> aliases, std::string function,
                     std::string description, bool linear = false) {
    return math(std::move(type), std::move(aliases), {generic("In", 0.0)},
                "{Out} = " + function + "({In});", std::move(description), linear);
}

NodeDefinition binary(std::string type, std::vector<std::string> aliases, std::string glsl,
                      std::string description, double a, double b, bool linear) {
    return math(std::move(type), std::move(aliases), {generic("A", a), generic("B", b)},
                std::move(glsl), std::move(description), linear);
}

PortDefinition floatOut() {
    return output("Out", T::Float);
}

// Generic vec3 math keeps a space: the ports share the node's space group.
PortDefinition vector3(std::string name, std::string binding = {}, bool normalized = false) {
    PortDefinition port = input(std::move(name), T::Vec3, std::vector<double>{0.0, 0.0, 0.0});
    port.binding = std::move(binding);
    if (!port.binding.empty()) port.defaultValue = {};
    port.normalized = normalized;
    return port;
}

NodeDefinition multiply() {
    NodeDefinition d =
        binary("Multiply", {"Mul", "Times", "Product", "Scale"}, "{Out} = {A} * {B};",
               "A times B, per component (a matrix product for matrices).", 1.0, 1.0, true);
    for (auto& port : d.inputs) port.accepts |= kMatrixTypes;
    d.outputs[0].accepts |= kMatrixTypes;
    return d;
}

NodeDefinition fresnel() {
    NodeDefinition d = math(
        "Fresnel", {"Fresnel Effect", "Rim", "Layer Weight", "Facing"},
        {direction("Normal", "$worldNormal", "the surface normal"),
         direction("View Direction", "$worldViewDirection", "towards the camera"),
         input("Power", T::Float, 5.0, "higher: a thinner rim")},
        "{Out} = pow(1.0 - clamp(dot({Normal}, {View Direction}), 0.0, 1.0), {Power});",
        "1 where the surface is seen edge-on, 0 where it faces the camera.", false, floatOut());
    return d;
}

NodeDefinition remap() {
    return math("Remap", {"Map Range", "Range"},
                {generic("In", 0.0), generic("From Min", 0.0), generic("From Max", 1.0),
                 generic("To Min", 0.0), generic("To Max", 1.0)},
                "{Out} = {To Min} + ({In} - {From Min}) * ({To Max} - {To Min}) / "
                "({From Max} - {From Min});",
                "Maps In from one range to another (no clamping).", true);
}

}  // namespace

std::vector<NodeDefinition> mathNodes() {
    std::vector<NodeDefinition> nodes = {
        binary("Add", {"Plus", "Sum"}, "{Out} = {A} + {B};", "A plus B.", 0.0, 0.0, true),
        binary("Subtract", {"Minus", "Difference"}, "{Out} = {A} - {B};", "A minus B.", 0.0, 0.0,
               true),
        multiply(),
        binary("Divide", {"Div", "Quotient"}, "{Out} = {A} / {B};", "A divided by B.", 0.0, 1.0,
               false),
        unary("Negate", {"Invert Sign", "Flip"}, "-", "Minus In.", true),
        math("One Minus", {"Invert", "Complement", "1-x"}, {generic("In", 0.0)},
             "{Out} = 1.0 - {In};", "1 minus In (inverts a mask or a color).", true),
        unary("Abs", {"Absolute"}, "abs", "The absolute value."),
        unary("Floor", {"Round Down"}, "floor", "The largest whole number not above In."),
        unary("Ceiling", {"Ceil", "Round Up"}, "ceil", "The smallest whole number not below In."),
        unary("Fraction", {"Frac", "Fract"}, "fract", "In minus its floor."),
        unary("Sign", {}, "sign", "-1, 0 or 1."),
        binary("Min", {"Minimum"}, "{Out} = min({A}, {B});", "The smaller of A and B.", 0.0, 0.0,
               false),
        binary("Max", {"Maximum"}, "{Out} = max({A}, {B});", "The larger of A and B.", 0.0, 0.0,
               false),
        binary("Modulo", {"Mod", "Fmod"}, "{Out} = mod({A}, {B});", "A modulo B.", 0.0, 1.0, false),
        math("Clamp", {"Limit"}, {generic("In", 0.0), generic("Min", 0.0), generic("Max", 1.0)},
             "{Out} = clamp({In}, {Min}, {Max});", "In kept between Min and Max."),
        math("Saturate", {"Clamp 01"}, {generic("In", 0.0)}, "{Out} = clamp({In}, 0.0, 1.0);",
             "In kept between 0 and 1."),
        binary("Power", {"Pow", "Exponent"}, "{Out} = pow({A}, {B});", "A to the power B.", 0.0,
               1.0, false),
        unary("Sqrt", {"Square Root", "Root"}, "sqrt", "The square root."),
        unary("Exp", {"Exponential", "e^x"}, "exp", "e to the power In."),
        unary("Log", {"Logarithm", "Ln"}, "log", "The natural logarithm."),
        unary("Sin", {"Sine"}, "sin", "The sine of In (radians)."),
        unary("Cos", {"Cosine"}, "cos", "The cosine of In (radians)."),
        unary("Tan", {"Tangent Function"}, "tan", "The tangent of In (radians)."),
        math("Lerp", {"Mix", "Interpolate", "Linear Interpolate", "Blend"},
             {generic("A", 0.0), generic("B", 1.0), generic("T", 0.5)},
             "{Out} = mix({A}, {B}, {T});", "A where T is 0, B where T is 1, between in between.",
             true),
        math("Step", {"Threshold"}, {generic("Edge", 0.5), generic("In", 0.0)},
             "{Out} = step({Edge}, {In});", "0 below Edge, 1 from Edge up."),
        math("Smoothstep", {"Smooth Step"},
             {generic("Edge 1", 0.0), generic("Edge 2", 1.0), generic("In", 0.5)},
             "{Out} = smoothstep({Edge 1}, {Edge 2}, {In});",
             "A smooth 0 to 1 ramp between the two edges."),
        math("Dot", {"Dot Product"}, {generic("A", 0.0), generic("B", 0.0)},
             "{Out} = dot({A}, {B});", "The dot product of A and B.", true, floatOut()),
        math("Cross", {"Cross Product"}, {vector3("A"), vector3("B")}, "{Out} = cross({A}, {B});",
             "The cross product of A and B.", true, output("Out", T::Vec3)),
        math("Length", {"Magnitude"}, {generic("In", 0.0)}, "{Out} = length({In});",
             "The length of a vector.", false, floatOut()),
        math("Distance", {}, {generic("A", 0.0), generic("B", 0.0)}, "{Out} = distance({A}, {B});",
             "The distance between two points.", false, floatOut()),
        unary("Normalize", {"Unit Vector"}, "normalize", "In scaled to length 1."),
        math("Reflect", {"Reflection"},
             {input("In", T::Vec3, std::vector<double>{0.0, 0.0, -1.0}, "the incoming direction"),
              vector3("Normal", "$worldNormal", true)},
             "{Out} = reflect({In}, {Normal});", "In mirrored about the surface normal.", true,
             output("Out", T::Vec3)),
        math("Refract", {"Refraction"},
             {input("In", T::Vec3, std::vector<double>{0.0, 0.0, -1.0},
                    "the incoming direction (unit)"),
              vector3("Normal", "$worldNormal", true),
              input("Ratio", T::Float, 0.66, "index of refraction outside / inside")},
             "{Out} = refract({In}, {Normal}, {Ratio});", "In bent through the surface.", false,
             output("Out", T::Vec3)),
        fresnel(),
        remap(),
    };
    for (auto& node : nodes) {
        if (node.type == "Normalize") node.outputs[0].normalized = true;
        static const std::set<std::string> kAdditive = {"Add", "Subtract", "Negate", "One Minus"};
        node.additive = kAdditive.count(node.type) > 0;
        if (node.type == "Reflect" || node.type == "Refract") node.inputs[0].normalized = true;
    }
    return nodes;
}

}  // namespace loom::sg
