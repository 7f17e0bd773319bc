// Built-in values the compiler provides to snippets, and the space conversion table. Both are
// explicit tables (docs/contributing.md, habit 12); the GLSL they use is engine/glsl/Loom.glsl.
#include <array>

#include "shadergraph/library.h"

namespace loom::sg {
namespace {

using T = SlotType;
using S = Space;
const std::vector<std::string> kLightTypes = {"POINT SPOT DIRECTIONAL"};
// A shadow lookup reads the light type's map (a cube for point lights), so it needs the
// light-type keywords as well.
const std::vector<std::string> kShadow = {"POINT SPOT DIRECTIONAL", "SHADOW NOSHADOW"};

BuiltinValue value(std::string name, SlotType type, Space space, bool normalized, std::string glsl,
                   std::string description, bool linear = true) {
    BuiltinValue v;
    v.name = std::move(name);
    v.type = type;
    v.space = space;
    v.normalized = normalized;
    v.glsl = std::move(glsl);
    v.linear = linear;
    v.description = std::move(description);
    return v;
}

BuiltinValue light(BuiltinValue v, std::string baseGlsl, Stage stage = Stage::Either,
                   std::vector<std::string> keywords = {}) {
    v.light = true;
    v.baseGlsl = std::move(baseGlsl);
    v.stage = stage;
    v.keywords = std::move(keywords);
    return v;
}

// Reads unit vectors without needing them unit (see BuiltinValue::unitInputs).
BuiltinValue basis(BuiltinValue v) {
    v.unitInputs = false;
    return v;
}

BuiltinValue guarded(BuiltinValue v, std::string keyword) {
    v.guard = std::move(keyword);
    return v;
}

std::vector<BuiltinValue> makeBuiltins() {
    return {
        // [SECTION] Geometry (vertex attributes, and what follows from them)
        value("objectPosition", T::Vec3, S::Object, false, "loom_Position", "vertex position"),
        value("worldPosition", T::Vec3, S::World, false, "loom_objectToWorld(loom_Position)",
              "vertex position"),
        value("viewPosition", T::Vec3, S::View, false,
              "(loom_MatrixV * vec4($worldPosition, 1.0)).xyz", "vertex position"),
        value("objectNormal", T::Vec3, S::Object, true, "loom_Normal", "surface normal"),
        value("worldNormal", T::Vec3, S::World, true, "loom_normalToWorld(loom_Normal)",
              "surface normal"),
        value("viewNormal", T::Vec3, S::View, true, "normalize(mat3(loom_MatrixV) * $worldNormal)",
              "surface normal"),
        value("tangentNormal", T::Vec3, S::Tangent, true, "vec3(0.0, 0.0, 1.0)", "surface normal"),
        value("objectTangent", T::Vec3, S::Object, true, "loom_Tangent.xyz", "surface tangent"),
        value("worldTangent", T::Vec3, S::World, true,
              "normalize(loom_directionToWorld(loom_Tangent.xyz))", "surface tangent"),
        value("viewTangent", T::Vec3, S::View, true,
              "normalize(mat3(loom_MatrixV) * $worldTangent)", "surface tangent"),
        value("tangentSign", T::Float, S::Generic, false, "loom_Tangent.w",
              "the bitangent's sign (mirrored UVs)"),
        value("objectBitangent", T::Vec3, S::Object, true,
              "cross($objectNormal, $objectTangent) * $tangentSign", "surface bitangent"),
        value("worldBitangent", T::Vec3, S::World, true,
              "cross($worldNormal, $worldTangent) * $tangentSign", "surface bitangent"),
        value("viewBitangent", T::Vec3, S::View, true,
              "normalize(mat3(loom_MatrixV) * $worldBitangent)", "surface bitangent"),
        // A basis built per vertex crosses as a mat3: interpolating its columns is exactly
        // interpolating the three vectors.
        basis(value("tangentToObject", T::Mat3, S::Generic, false,
                    "mat3($objectTangent, $objectBitangent, $objectNormal)",
                    "tangent-space basis in object space")),
        basis(value("tangentToWorld", T::Mat3, S::Generic, false,
                    "mat3($worldTangent, $worldBitangent, $worldNormal)",
                    "tangent-space basis in world space")),
        value("uv0", T::Vec2, S::Generic, false, "loom_UV0", "first texture coordinates"),
        value("uv1", T::Vec2, S::Generic, false, "loom_UV1", "second texture coordinates"),
        // [SECTION] Camera
        value("worldCameraPosition", T::Vec3, S::World, false, "loom_CameraPos", "camera position"),
        value("objectCameraPosition", T::Vec3, S::Object, false,
              "(loom_WorldToObject * vec4(loom_CameraPos, 1.0)).xyz", "camera position"),
        value("worldViewDirection", T::Vec3, S::World, true,
              "normalize(loom_CameraPos - $worldPosition)", "from the surface to the camera",
              false),
        value("objectViewDirection", T::Vec3, S::Object, true,
              "normalize($objectCameraPosition - $objectPosition)",
              "from the surface to the camera", false),
        value("viewViewDirection", T::Vec3, S::View, true, "normalize(-$viewPosition)",
              "from the surface to the camera", false),
        // Rotated into tangent space per vertex and normalized per fragment, as every
        // normal-mapping shader does (thesis §8.1): the rotation of an interpolated vector
        // by the interpolated basis is the approximation the thesis and its peers accept.
        value("tangentViewVector", T::Vec3, S::Tangent, false,
              "(loom_CameraPos - $worldPosition) * $tangentToWorld",
              "towards the camera, unnormalized"),
        value("tangentViewDirection", T::Vec3, S::Tangent, true, "normalize($tangentViewVector)",
              "from the surface to the camera", false),
        value("worldReflection", T::Vec3, S::World, true,
              "reflect(-$worldViewDirection, $worldNormal)",
              "the view direction mirrored about the normal", false),
        // [SECTION] Time and the scene
        value("time", T::Float, S::Generic, false, "loom_Time.x", "seconds since start"),
        value("sinTime", T::Float, S::Generic, false, "loom_Time.y", "sin(time)"),
        value("cosTime", T::Float, S::Generic, false, "loom_Time.z", "cos(time)"),
        value("ambient", T::Color, S::Generic, false, "loom_Ambient", "the scene's ambient light"),
        // [SECTION] The light being drawn (Light pass; the Base pass draws no light)
        light(value("lightDirection", T::Vec3, S::World, true,
                    "loom_lightDirection($worldPosition)", "from the surface to the light", false),
              "vec3(0.0, 0.0, 1.0)"),
        light(value("tangentLightVector", T::Vec3, S::Tangent, false,
                    "loom_lightVector($worldPosition) * $tangentToWorld",
                    "towards the light, unnormalized (rotated per vertex, as tangentViewVector)"),
              "vec3(0.0, 0.0, 1.0)"),
        light(value("tangentLightDirection", T::Vec3, S::Tangent, true,
                    "normalize($tangentLightVector)", "from the surface to the light", false),
              "vec3(0.0, 0.0, 1.0)"),
        light(value("lightColor", T::Color, S::Generic, false, "loom_LightColor",
                    "the light's color times its intensity"),
              "vec3(0.0)"),
        light(value("lightAttenuation", T::Float, S::Generic, false,
                    "loom_attenuation($worldPosition)",
                    "how much of the light reaches the surface (distance and spot cone)", false),
              "0.0", Stage::Fragment, kLightTypes),
        guarded(basis(light(value("lightShadow", T::Float, S::Generic, false,
                                  "loom_shadow($worldPosition, $worldNormal)",
                                  "1 where the light is not shadowed, 0 in shadow", false),
                            "1.0", Stage::Fragment, kShadow)),
                "SHADOW"),
    };
}

// [SECTION] Space conversions: {In} from (rows) to (columns), by vector kind
struct ConversionRow {
    Space from;
    Space to;
    const char* point;
    const char* direction;
    const char* normal;
    bool keepsLength;  // directions and normals stay unit (rotations only)
};

const std::array<ConversionRow, 12> kConversions = {{
    {S::Object, S::World, "loom_objectToWorld({In})", "loom_directionToWorld({In})",
     "loom_NormalToWorld * {In}", false},
    {S::World, S::Object, "(loom_WorldToObject * vec4({In}, 1.0)).xyz",
     "mat3(loom_WorldToObject) * {In}", "transpose(mat3(loom_ObjectToWorld)) * {In}", false},
    {S::World, S::View, "(loom_MatrixV * vec4({In}, 1.0)).xyz", "mat3(loom_MatrixV) * {In}",
     "mat3(loom_MatrixV) * {In}", true},
    {S::View, S::World, "transpose(mat3(loom_MatrixV)) * ({In} - loom_MatrixV[3].xyz)",
     "transpose(mat3(loom_MatrixV)) * {In}", "transpose(mat3(loom_MatrixV)) * {In}", true},
    {S::Tangent, S::World, "$tangentToWorld * {In}", "$tangentToWorld * {In}",
     "$tangentToWorld * {In}", false},
    {S::World, S::Tangent, "transpose($tangentToWorld) * {In}", "transpose($tangentToWorld) * {In}",
     "transpose($tangentToWorld) * {In}", false},
    {S::Tangent, S::Object, "$tangentToObject * {In}", "$tangentToObject * {In}",
     "$tangentToObject * {In}", false},
    {S::Object, S::Tangent, "transpose($tangentToObject) * {In}",
     "transpose($tangentToObject) * {In}", "transpose($tangentToObject) * {In}", false},
    {S::Object, S::View, "(loom_MatrixV * vec4(loom_objectToWorld({In}), 1.0)).xyz",
     "mat3(loom_MatrixV) * loom_directionToWorld({In})",
     "mat3(loom_MatrixV) * (loom_NormalToWorld * {In})", false},
    {S::View, S::Object,
     "(loom_WorldToObject * vec4(transpose(mat3(loom_MatrixV)) * ({In} - "
     "loom_MatrixV[3].xyz), 1.0)).xyz",
     "mat3(loom_WorldToObject) * (transpose(mat3(loom_MatrixV)) * {In})",
     "transpose(mat3(loom_ObjectToWorld)) * (transpose(mat3(loom_MatrixV)) * {In})", false},
    {S::Tangent, S::View, "mat3(loom_MatrixV) * ($tangentToWorld * {In})",
     "mat3(loom_MatrixV) * ($tangentToWorld * {In})",
     "mat3(loom_MatrixV) * ($tangentToWorld * {In})", false},
    {S::View, S::Tangent, "transpose($tangentToWorld) * (transpose(mat3(loom_MatrixV)) * {In})",
     "transpose($tangentToWorld) * (transpose(mat3(loom_MatrixV)) * {In})",
     "transpose($tangentToWorld) * (transpose(mat3(loom_MatrixV)) * {In})", false},
}};

}  // namespace

const std::vector<BuiltinValue>& builtinValues() {
    static const std::vector<BuiltinValue> builtins = makeBuiltins();
    return builtins;
}

const BuiltinValue* findBuiltin(std::string_view name) {
    for (const auto& builtin : builtinValues()) {
        if (builtin.name == name) return &builtin;
    }
    return nullptr;
}

SpaceConversion spaceConversion(Space from, Space to, VectorKind kind) {
    if (from == to || from == Space::Generic || to == Space::Generic) return {"{In}", true};
    for (const auto& row : kConversions) {
        if (row.from != from || row.to != to) continue;
        const char* glsl = kind == VectorKind::Point       ? row.point
                           : kind == VectorKind::Direction ? row.direction
                                                           : row.normal;
        return {glsl, row.keepsLength && kind != VectorKind::Point};
    }
    return {"{In}", true};
}

}  // namespace loom::sg
