// Lighting (BRDF) nodes. Each lights the surface with the light being drawn, in the Light
// pass (once per light); in the Base pass each gives its ambient term. Their Normal, Light
// Direction and View Direction share one space: connect a tangent-space normal and the
// other two are converted to tangent space for it (thesis §8.1), no Transform needed.
// Radiance follows Loom's convention (content/shaders/glossy.shader): light color x
// attenuation x shadow / pi.
#include "nodes/node_declarations.h"

namespace loom::sg {

using namespace declare;
using T = SlotType;

namespace {

PortDefinition color(std::string name, double gray, std::string description) {
    return input(std::move(name), T::Color, std::vector<double>{gray, gray, gray},
                 std::move(description));
}

PortDefinition bound(std::string name, SlotType type, std::string binding,
                     std::string description) {
    PortDefinition port = input(std::move(name), type, {}, std::move(description));
    port.binding = std::move(binding);
    return port;
}

// The inputs every lighting node ends with.
std::vector<PortDefinition> lightingInputs(bool view) {
    std::vector<PortDefinition> ports = {
        direction("Normal", "$worldNormal", "unit surface normal (any space)"),
        direction("Light Direction", "$lightDirection", "towards the light"),
    };
    if (view) {
        ports.push_back(direction("View Direction", "$worldViewDirection", "towards the camera"));
    }
    ports.push_back(bound("Attenuation", T::Float, "$lightAttenuation", "the light's falloff"));
    ports.push_back(bound("Shadow", T::Float, "$lightShadow", "1 lit, 0 shadowed"));
    return ports;
}

NodeDefinition lighting(std::string type, std::vector<std::string> aliases, std::string description,
                        std::vector<PortDefinition> material, bool view, std::string glsl) {
    NodeDefinition d;
    d.type = std::move(type);
    d.category = "Lighting";
    d.aliases = std::move(aliases);
    d.description = std::move(description);
    d.inputs = std::move(material);
    for (auto& port : lightingInputs(view)) d.inputs.push_back(std::move(port));
    d.outputs = {output("Color", T::Color, "the light reflected towards the camera")};
    d.glsl = std::move(glsl);
    d.baseGlsl = "{Color} = {Diffuse} * $ambient;";
    d.light = true;
    return d;
}

// The scalar factors first, so the color is scaled once.
constexpr const char* kLight = "($lightColor * ({Attenuation} * {Shadow} / 3.14159265))";

NodeDefinition lambert() {
    return lighting("Lambert", {"Diffuse", "Diffuse BSDF", "Matte"}, "Diffuse (matte) lighting.",
                    {color("Diffuse", 0.8, "the surface color")}, false,
                    std::string("float nl = max(dot({Normal}, {Light Direction}), 0.0);\n"
                                "{Color} = {Diffuse} * nl * ") +
                        kLight + ";");
}

NodeDefinition blinnPhong() {
    PortDefinition shininess = input("Shininess", T::Float, 0.078125, "small: broad highlight");
    shininess.range = Range{0.01, 1.0};
    NodeDefinition d = lighting(
        "Blinn-Phong", {"Phong", "Specular", "Glossy", "Blinn"},
        "Diffuse plus a specular highlight (thesis fig. 8.1). Gloss scales the highlight: "
        "connect a texture's alpha for glossy maps.",
        {color("Diffuse", 1.0, "the surface color"), color("Specular", 0.5, "highlight color"),
         shininess, input("Gloss", T::Float, 1.0, "highlight strength, 0 to 1")},
        true,
        std::string(
            "float nl = max(dot({Normal}, {Light Direction}), 0.0);\n"
            "vec3 h = normalize({Light Direction} + {View Direction});\n"
            "float spec = pow(max(dot({Normal}, h), 0.0), {Shininess} * 128.0) * {Gloss} * nl;\n"
            "{Color} = ({Diffuse} * nl + {Specular} * spec) * ") +
            kLight + ";");
    return d;
}

NodeDefinition ward() {
    PortDefinition tangent = direction("Tangent", "$worldTangent", "the direction of the brushing");
    NodeDefinition d = lighting(
        "Ward", {"Anisotropic", "Ward Anisotropic", "Brushed Metal", "Anisotropy"},
        "Ward's anisotropic model: highlights stretched along the tangent, as on brushed "
        "steel (thesis fig. 8.7).",
        {color("Diffuse", 0.2, "the surface color"), color("Specular", 0.8, "highlight color"),
         input("Roughness X", T::Float, 0.1, "roughness along the tangent"),
         input("Roughness Y", T::Float, 0.4, "roughness across it"), tangent},
        true,
        std::string("{Color} = loom_sgWard({Diffuse}, {Specular}, {Roughness X}, {Roughness Y}, "
                    "{Normal}, {Tangent}, {Light Direction}, {View Direction}) * ") +
            kLight + ";");
    d.functions =
        "vec3 loom_sgWard(vec3 kd, vec3 ks, float ax, float ay, vec3 n, vec3 t, vec3 l, vec3 v) {\n"
        "    float nl = dot(n, l), nv = dot(n, v);\n"
        "    if (nl <= 0.0 || nv <= 0.0) return vec3(0.0);\n"
        "    vec3 b = normalize(cross(n, t));\n"
        "    t = cross(b, n);\n"
        "    vec3 h = normalize(l + v);\n"
        "    float hx = dot(h, t) / max(ax, 1e-4), hy = dot(h, b) / max(ay, 1e-4);\n"
        "    float e = exp(-2.0 * (hx * hx + hy * hy) / (1.0 + dot(h, n)));\n"
        "    float spec = e / (4.0 * max(ax * ay, 1e-8) * sqrt(nl * nv));\n"
        "    return (kd + ks * spec) * nl;\n"
        "}\n";
    return d;
}

NodeDefinition cookTorrance() {
    PortDefinition roughness = input("Roughness", T::Float, 0.5, "0 mirror, 1 rough");
    roughness.range = Range{0.0, 1.0};
    NodeDefinition d = lighting(
        "Cook-Torrance", {"PBR", "GGX", "Microfacet", "Principled", "Physically Based"},
        "Microfacet specular (GGX distribution, Smith shadowing, Schlick Fresnel) over a "
        "Lambert diffuse.",
        {color("Diffuse", 0.8, "the surface color"),
         color("Specular", 0.04, "reflectance facing the camera (F0): 0.04 for non-metals"),
         roughness},
        true,
        std::string("{Color} = loom_sgCookTorrance({Diffuse}, {Specular}, {Roughness}, {Normal}, "
                    "{Light Direction}, {View Direction}) * ") +
            kLight + ";");
    d.functions =
        "vec3 loom_sgCookTorrance(vec3 kd, vec3 f0, float roughness, vec3 n, vec3 l, vec3 v) {\n"
        "    float nl = dot(n, l), nv = max(dot(n, v), 1e-4);\n"
        "    if (nl <= 0.0) return vec3(0.0);\n"
        "    vec3 h = normalize(l + v);\n"
        "    float a = max(roughness * roughness, 1e-3), a2 = a * a;\n"
        "    float nh = max(dot(n, h), 0.0);\n"
        "    float d = a2 / (3.14159265 * pow(nh * nh * (a2 - 1.0) + 1.0, 2.0));\n"
        "    float k = a * 0.5;\n"
        "    float g = (nl / (nl * (1.0 - k) + k)) * (nv / (nv * (1.0 - k) + k));\n"
        "    vec3 f = f0 + (1.0 - f0) * pow(1.0 - max(dot(h, v), 0.0), 5.0);\n"
        "    return (kd + 3.14159265 * d * g * f / (4.0 * nv)) * nl;\n"
        "}\n";
    return d;
}

}  // namespace

std::vector<NodeDefinition> lightingNodes() {
    return {lambert(), blinnPhong(), ward(), cookTorrance()};
}

}  // namespace loom::sg
