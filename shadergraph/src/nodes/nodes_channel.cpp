// Channel nodes: the explicit ways to change a vector's size (thesis §4.3: two vectors of
// different sizes never connect, so the user says which components they mean).
#include "nodes/node_declarations.h"

namespace loom::sg {

using namespace declare;
using T = SlotType;

namespace {

// The component a mask letter reads (x/r 1 ... w/a 4), or 0 for a letter that is none.
int maskComponent(char c, bool& colorLetters) {
    static const std::string kXyzw = "xyzw", kRgba = "rgba";
    if (auto i = kXyzw.find(c); i != std::string::npos) return static_cast<int>(i) + 1;
    if (auto i = kRgba.find(c); i != std::string::npos) {
        colorLetters = true;
        return static_cast<int>(i) + 1;
    }
    return 0;
}

// Swizzle: the mask gives the output's size; 'rgb' gives a color, 'xyz' a vec3.
std::string configureSwizzle(const Settings& settings, std::vector<PortDefinition>& inputs,
                             std::vector<PortDefinition>& outputs) {
    auto it = settings.find("Mask");
    const auto* mask = it == settings.end() ? nullptr : std::get_if<std::string>(&it->second);
    if (!mask || mask->empty() || mask->size() > 4) return "the mask is 1 to 4 letters";
    bool color = false, xyzw = false;
    int needed = 0;
    for (char c : *mask) {
        bool isColor = false;
        int component = maskComponent(c, isColor);
        if (component == 0) return "mask letters are x, y, z, w or r, g, b, a";
        (isColor ? color : xyzw) = true;
        needed = std::max(needed, component);
    }
    if (color && xyzw) return "a mask uses xyzw or rgba letters, not both";
    static const SlotType kBySize[] = {T::Float, T::Vec2, T::Vec3, T::Vec4};
    SlotType out = kBySize[mask->size() - 1];
    if (color && out == T::Vec3) out = T::Color;
    inputs[0].minComponents = needed;
    outputs[0].type = out;
    outputs[0].spaceGroup = -1;  // a mask reorders components: no space carries over
    return "";
}

NodeDefinition swizzle() {
    NodeDefinition d;
    d.type = "Swizzle";
    d.category = "Channel";
    d.aliases = {"Channel Mask", "Component Mask", "Shuffle", "Mask"};
    d.description =
        "Picks and reorders components: mask 'xy' gives a vec2, 'zyx' a reversed vec3, 'xxx' "
        "a float spread over three, 'rgb' a color.";
    d.inputs = {generic("In", 0.0)};
    d.outputs = {output("Out", T::Vec3)};
    d.settings = {text("Mask", "xyz", "1 to 4 of x y z w (or r g b a)")};
    d.glsl = "{Out} = {In}.{Mask};";
    d.configure = configureSwizzle;
    d.linear = true;
    d.additive = true;
    return d;
}

NodeDefinition split() {
    NodeDefinition d;
    d.type = "Split";
    d.category = "Channel";
    d.aliases = {"Separate", "Separate RGB", "Separate XYZ", "Break", "Channels"};
    d.description = "The components of a vector or color as floats (0 past its size).";
    d.inputs = {generic("In", 0.0)};
    d.outputs = {computed("R", T::Float, "loom_sgVec4({In}).x", "x / red"),
                 computed("G", T::Float, "loom_sgVec4({In}).y", "y / green"),
                 computed("B", T::Float, "loom_sgVec4({In}).z", "z / blue"),
                 computed("A", T::Float, "loom_sgVec4({In}).w", "w / alpha")};
    d.functions =
        "vec4 loom_sgVec4(float v) { return vec4(v, 0.0, 0.0, 0.0); }\n"
        "vec4 loom_sgVec4(vec2 v) { return vec4(v, 0.0, 0.0); }\n"
        "vec4 loom_sgVec4(vec3 v) { return vec4(v, 0.0); }\n"
        "vec4 loom_sgVec4(vec4 v) { return v; }\n";
    d.linear = true;
    return d;
}

NodeDefinition combine() {
    NodeDefinition d;
    d.type = "Combine";
    d.category = "Channel";
    d.aliases = {"Append", "Combine RGB", "Combine XYZ", "Make Vector", "Merge"};
    d.description = "Floats put together as a vector or a color.";
    d.inputs = {input("R", T::Float, 0.0), input("G", T::Float, 0.0), input("B", T::Float, 0.0),
                input("A", T::Float, 1.0)};
    d.outputs = {computed("RGBA", T::Vec4, "vec4({R}, {G}, {B}, {A})"),
                 computed("RGB", T::Vec3, "vec3({R}, {G}, {B})"),
                 computed("RG", T::Vec2, "vec2({R}, {G})"),
                 computed("Color", T::Color, "vec3({R}, {G}, {B})")};
    d.linear = true;
    d.additive = true;
    return d;
}

}  // namespace

std::vector<NodeDefinition> channelNodes() {
    return {swizzle(), split(), combine()};
}

}  // namespace loom::sg
