// Texture nodes. They sample textures, so they run in the fragment stage.
#include "nodes/node_declarations.h"

namespace loom::sg {

using namespace declare;
using T = SlotType;

namespace {

PortDefinition uvInput() {
    PortDefinition port = input("UV", T::Vec2, {}, "texture coordinates (default: UV set 0)");
    port.binding = "$uv0";
    return port;
}

NodeDefinition texture(std::string type, std::vector<std::string> aliases,
                       std::string description) {
    NodeDefinition d;
    d.type = std::move(type);
    d.category = "Texture";
    d.aliases = std::move(aliases);
    d.description = std::move(description);
    d.stage = Stage::Fragment;
    return d;
}

NodeDefinition texture2D() {
    NodeDefinition d =
        texture("Texture 2D", {"Sample Texture 2D", "Image Texture", "Texture Sample", "Sampler"},
                "Samples an image: its color (linear RGB) and its alpha.");
    d.inputs = {input("Texture", T::Texture2D, std::string("white"),
                      "an image path relative to the material, or white, black, gray, bump"),
                uvInput()};
    d.outputs = {output("Color", T::Color), output("Alpha", T::Float)};
    d.glsl = "vec4 texel = texture({Texture}, {UV});\n{Color} = texel.rgb;\n{Alpha} = texel.a;";
    return d;
}

NodeDefinition normalMap() {
    NodeDefinition d = texture(
        "Normal Map", {"Bump Map", "Normal From Texture", "Sample Normal", "Normal Texture"},
        "Samples a tangent-space normal map. Its alpha often holds a height, "
        "for Parallax Offset.");
    d.inputs = {input("Texture", T::Texture2D, std::string("bump"), "the normal map"), uvInput(),
                input("Strength", T::Float, 1.0, "0 flat, 1 as painted")};
    PortDefinition normal = output("Normal", T::Vec3, "unit normal in tangent space");
    normal.space = Space::Tangent;
    normal.normalized = true;
    normal.vector = VectorKind::Normal;
    d.outputs = {normal, output("Alpha", T::Float, "the map's alpha (a height, often)")};
    d.glsl =
        "vec4 texel = texture({Texture}, {UV});\n"
        "vec3 n = loom_unpackNormal(texel);\n"
        // At strength 1 (a constant) the condition folds away and the map's normal is used
        // as it is: no scaling, no second normalize.
        "{Normal} = {Strength} == 1.0 ? n : normalize(vec3(n.xy * {Strength}, n.z));\n"
        "{Alpha} = texel.a;";
    return d;
}

NodeDefinition cubeMap() {
    NodeDefinition d = texture("Cube Map",
                               {"Environment", "Environment Map", "Cubemap", "Sample Cubemap",
                                "Reflection Probe", "Skybox"},
                               "Samples a cube map in a world-space direction (by default the "
                               "view reflected about the normal: an environment reflection).");
    PortDefinition dir = input("Direction", T::Vec3, {}, "world-space lookup direction");
    dir.space = Space::World;
    dir.binding = "$worldReflection";
    d.inputs = {input("Cube", T::Cube, std::string("black"), "a cube map"), dir};
    d.outputs = {output("Color", T::Color), output("Alpha", T::Float)};
    d.glsl = "vec4 texel = texture({Cube}, {Direction});\n{Color} = texel.rgb;\n{Alpha} = texel.a;";
    return d;
}

NodeDefinition parallax() {
    NodeDefinition d =
        texture("Parallax Offset", {"Parallax", "Parallax Mapping", "Bump Offset", "Height Offset"},
                "Shifts texture coordinates by a height so a flat surface looks "
                "deep (thesis fig. 8.4). Feed the result to the other textures' UV.");
    PortDefinition view = input("View Direction", T::Vec3, {}, "towards the camera, tangent space");
    view.space = Space::Tangent;
    view.normalized = true;
    view.binding = "$tangentViewDirection";
    PortDefinition scale = input("Scale", T::Float, 0.02, "how deep the height looks");
    scale.range = Range{0.0, 0.08};
    d.inputs = {input("Height", T::Float, 0.5, "0 deep, 1 high"), scale, uvInput(), view};
    d.outputs = {output("Parallax UV", T::Vec2)};
    d.glsl =
        "float h = {Height} * {Scale} - {Scale} * 0.5;\n"
        "{Parallax UV} = {UV} + h * {View Direction}.xy / ({View Direction}.z + 0.42);";
    d.stage = Stage::Either;
    return d;
}

}  // namespace

std::vector<NodeDefinition> textureNodes() {
    return {texture2D(), normalMap(), cubeMap(), parallax()};
}

}  // namespace loom::sg
