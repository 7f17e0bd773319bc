// Input nodes: constants, time, geometry, the camera and the light being drawn.
#include "nodes/node_declarations.h"

namespace loom::sg {

using namespace declare;
using T = SlotType;

namespace {

NodeDefinition constant(std::string type, std::vector<std::string> aliases,
                        std::vector<PortDefinition> inputs, SlotType outType, std::string glsl,
                        std::string description) {
    NodeDefinition d;
    d.type = std::move(type);
    d.category = "Input";
    d.aliases = std::move(aliases);
    d.description = std::move(description);
    d.inputs = std::move(inputs);
    d.outputs = {output("Out", outType)};
    d.glsl = std::move(glsl);
    d.linear = true;
    d.additive = true;  // constructors: each component is one input
    return d;
}

// A geometry vector given in the space its Space setting names (Unity's Space dropdown).
NodeDefinition geometry(std::string type, std::vector<std::string> aliases,
                        std::vector<std::string> spaces, std::string outName, std::string builtin,
                        VectorKind kind, bool normalized, std::string description,
                        bool linear = true) {
    NodeDefinition d;
    d.type = std::move(type);
    d.category = "Input";
    d.aliases = std::move(aliases);
    d.description = std::move(description);
    PortDefinition out = computed(std::move(outName), T::Vec3, "${Space}" + builtin);
    out.vector = kind;
    out.normalized = normalized;
    d.outputs = {out};
    d.settings = {spaceChoice(std::move(spaces))};
    d.configure = outputsInSettingSpace();
    d.linear = linear;
    return d;
}

NodeDefinition time() {
    NodeDefinition d;
    d.type = "Time";
    d.category = "Input";
    d.aliases = {"Sine Time", "Cosine Time", "Seconds"};
    d.description = "Seconds since the game started, and their sine and cosine.";
    d.outputs = {computed("Time", T::Float, "$time"), computed("Sine Time", T::Float, "$sinTime"),
                 computed("Cosine Time", T::Float, "$cosTime")};
    d.linear = true;
    return d;
}

NodeDefinition uv() {
    NodeDefinition d;
    d.type = "UV";
    d.category = "Input";
    d.aliases = {"Texture Coordinates", "TexCoord", "UV Map"};
    d.description = "The mesh's texture coordinates: set 0 or set 1 (lightmaps, decals).";
    d.outputs = {computed("UV", T::Vec2, "$uv{Set}")};
    d.settings = {choice("Set", {"0", "1"}, "which set of texture coordinates")};
    d.linear = true;
    return d;
}

NodeDefinition cameraPosition() {
    NodeDefinition d = geometry("Camera Position", {"Camera", "Eye Position", "View Position"},
                                {"world", "object"}, "Position", "CameraPosition",
                                VectorKind::Point, false, "Where the camera is.");
    return d;
}

NodeDefinition lightNode() {
    NodeDefinition d;
    d.type = "Light";
    d.category = "Input";
    d.aliases = {"Light Direction", "Light Color", "Main Light", "Attenuation", "Shadow"};
    d.description =
        "The light being drawn (Loom draws each light in its own pass). Using Attenuation "
        "compiles the graph once per light type; using Shadow adds shadowed and unshadowed "
        "variants. In the Base pass there is no light: color and attenuation are 0.";
    PortDefinition attenuation =
        computed("Attenuation", T::Float, "$lightAttenuation",
                 "the share of color x intensity that arrives (distance, spot cone)");
    attenuation.keywords = {"POINT SPOT DIRECTIONAL"};
    attenuation.stage = Stage::Fragment;
    PortDefinition shadow =
        computed("Shadow", T::Float, "$lightShadow", "1 lit, 0 in the light's shadow");
    shadow.keywords = {"SHADOW NOSHADOW"};
    shadow.stage = Stage::Fragment;
    PortDefinition direction =
        computed("Direction", T::Vec3, "$lightDirection", "from the surface towards the light");
    direction.space = Space::World;
    direction.normalized = true;
    d.outputs = {direction, computed("Color", T::Color, "$lightColor", "color x intensity"),
                 attenuation, shadow};
    d.light = true;
    return d;
}

}  // namespace

std::vector<NodeDefinition> inputNodes() {
    return {
        constant("Value", {"Float", "Vector 1", "Constant", "Scalar", "Number"},
                 {input("Value", T::Float, 1.0)}, T::Float, "{Out} = {Value};",
                 "A number. Publish its input to make it a material property."),
        constant("Color", {"Colour", "RGB", "Constant Color"},
                 {input("Color", T::Color, std::vector<double>{1.0, 1.0, 1.0})}, T::Color,
                 "{Out} = {Color};",
                 "A linear RGB color. Publish its input to make it a material property."),
        constant("Vector 2", {"Vector2", "vec2", "float2"},
                 {input("X", T::Float, 0.0), input("Y", T::Float, 0.0)}, T::Vec2,
                 "{Out} = vec2({X}, {Y});", "Two numbers as a vector."),
        constant("Vector 3", {"Vector3", "vec3", "float3"},
                 {input("X", T::Float, 0.0), input("Y", T::Float, 0.0), input("Z", T::Float, 0.0)},
                 T::Vec3, "{Out} = vec3({X}, {Y}, {Z});", "Three numbers as a vector."),
        constant("Vector 4", {"Vector4", "vec4", "float4"},
                 {input("X", T::Float, 0.0), input("Y", T::Float, 0.0), input("Z", T::Float, 0.0),
                  input("W", T::Float, 0.0)},
                 T::Vec4, "{Out} = vec4({X}, {Y}, {Z}, {W});", "Four numbers as a vector."),
        time(),
        uv(),
        geometry("Position", {"World Position", "Object Position", "Vertex Position", "Geometry"},
                 {"world", "object", "view"}, "Position", "Position", VectorKind::Point, false,
                 "The surface point being shaded."),
        geometry("Normal", {"Normal Vector", "Vertex Normal", "Geometry Normal"},
                 {"world", "object", "view", "tangent"}, "Normal", "Normal", VectorKind::Normal,
                 true, "The mesh's surface normal (unit length)."),
        geometry("Tangent", {"Tangent Vector", "Vertex Tangent"}, {"world", "object", "view"},
                 "Tangent", "Tangent", VectorKind::Direction, true,
                 "The mesh's surface tangent (unit length)."),
        geometry("Bitangent", {"Binormal", "Bitangent Vector"}, {"world", "object", "view"},
                 "Bitangent", "Bitangent", VectorKind::Direction, true,
                 "The surface bitangent: normal x tangent, with the mesh's handedness."),
        geometry("View Direction", {"View Vector", "Eye Vector", "Camera Vector", "Incoming"},
                 {"world", "object", "view", "tangent"}, "Direction", "ViewDirection",
                 VectorKind::Direction, true, "Unit vector from the surface towards the camera.",
                 false),
        cameraPosition(),
        lightNode(),
    };
}

}  // namespace loom::sg
