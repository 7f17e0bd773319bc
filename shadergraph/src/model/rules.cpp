// The rules of the model as explicit tables (docs/contributing.md, habit 12): type names, type
// compatibility, components, spaces, stage names. Nothing here is arithmetic on enum values.
#include <array>
#include <cmath>
#include <cstdio>

#include "shadergraph/model.h"

namespace loom::sg {
namespace {

// [SECTION] Type names
struct TypeRow {
    SlotType type;
    std::string_view name;
    std::string_view glsl;
    int components;
    bool spatial;
};

constexpr std::array<TypeRow, 11> kTypes = {{
    {SlotType::Generic, "generic", "float", 0, true},
    {SlotType::Float, "float", "float", 1, false},
    {SlotType::Vec2, "vec2", "vec2", 2, false},
    {SlotType::Vec3, "vec3", "vec3", 3, true},
    {SlotType::Vec4, "vec4", "vec4", 4, false},
    {SlotType::Mat3, "mat3", "mat3", 9, false},
    {SlotType::Mat4, "mat4", "mat4", 16, false},
    {SlotType::Color, "color", "vec3", 3, false},
    {SlotType::Int, "int", "int", 1, false},
    {SlotType::Texture2D, "texture2D", "sampler2D", 0, false},
    {SlotType::Cube, "cube", "samplerCube", 0, false},
}};

const TypeRow& typeRow(SlotType type) {
    return kTypes[static_cast<size_t>(type)];
}

// [SECTION] Type compatibility: from (rows) into to (columns)
//   '=' equal types   'b' float broadcast into every component
//   refused, with the reason: 'D' sizes differ, 'F' vector into float, 'C' color vs vector,
//   'M' matrix, 'I' int, 'S' sampler
constexpr std::array<std::string_view, 10> kCompatibility = {
    //  float vec2 vec3 vec4 mat3 mat4 color int tex2D cube
    "=bbbMMbISS",  // float
    "D=DDMMCISS",  // vec2
    "FD=DMMCISS",  // vec3
    "FDD=MMCISS",  // vec4
    "MMMM=MMISS",  // mat3
    "MMMMM=MISS",  // mat4
    "FCCCMM=ISS",  // color
    "IIIIIII=SS",  // int
    "SSSSSSSS=S",  // texture2D
    "SSSSSSSSS=",  // cube
};

std::string_view refusalReason(char cell) {
    switch (cell) {
        case 'D':
            return "vectors of different sizes do not connect: use a Swizzle (or Split and "
                   "Combine) to choose the components";
        case 'F':
            return "a vector does not connect into a single float: use a Swizzle or Split to "
                   "pick a component, or Length";
        case 'C':
            return "a color and a vector do not connect directly: use a Swizzle with mask "
                   "'rgb' (gives a color) or 'xyz' (gives a vec3), or Combine";
        case 'M': return "matrices connect only to matrices of the same size";
        case 'I': return "an int does not convert to or from other types";
        case 'S': return "textures connect only to texture inputs of the same kind";
    }
    return "these types do not connect";
}

// [SECTION] Spaces
constexpr std::array<std::string_view, 5> kSpaceNames = {"generic", "object", "world", "tangent",
                                                         "view"};

// source space (rows) into target space (columns): generic, object, world, tangent, view.
//   '=' same space   's' the target side takes the source's   't' the source side takes the
//   target's   'T' insert a Transform
constexpr std::array<std::string_view, 5> kSpaceRules = {
    "=tttt",  // generic
    "s=TTT",  // object
    "sT=TT",  // world
    "sTT=T",  // tangent
    "sTTT=",  // view
};

// Stage names, as material files and node declarations spell them.
constexpr std::array<std::string_view, 3> kStageNames = {"either", "vertex", "fragment"};

bool finite(double x) {
    return std::isfinite(x) && std::fabs(x) <= kMaxMagnitude;
}

std::string numberProblem(const Value& value) {
    if (auto* d = std::get_if<double>(&value)) {
        return finite(*d) ? "" : "numbers must be finite and within +-1e9";
    }
    if (auto* v = std::get_if<std::vector<double>>(&value)) {
        for (double x : *v) {
            if (!finite(x)) return "numbers must be finite and within +-1e9";
        }
    }
    return "";
}

std::string countProblem(SlotType type, size_t count) {
    return std::string(typeName(type)) + " takes one number or " +
           std::to_string(componentCount(type)) + ", not " + std::to_string(count);
}

}  // namespace

std::string_view typeName(SlotType type) {
    return typeRow(type).name;
}
std::string_view glslTypeName(SlotType type) {
    return typeRow(type).glsl;
}
int componentCount(SlotType type) {
    return typeRow(type).components;
}
bool isSpatial(SlotType type) {
    return typeRow(type).spatial;
}

std::optional<SlotType> typeFromName(std::string_view name) {
    for (const auto& row : kTypes) {
        if (row.name == name) return row.type;
    }
    return std::nullopt;
}

std::string_view spaceName(Space space) {
    return kSpaceNames[static_cast<size_t>(space)];
}

std::optional<Space> spaceFromName(std::string_view name) {
    for (size_t i = 0; i < kSpaceNames.size(); ++i) {
        if (kSpaceNames[i] == name) return static_cast<Space>(i);
    }
    return std::nullopt;
}

std::string_view stageName(Stage stage) {
    return kStageNames[static_cast<size_t>(stage)];
}

std::optional<Stage> stageFromName(std::string_view name) {
    for (size_t i = 0; i < kStageNames.size(); ++i) {
        if (kStageNames[i] == name) return static_cast<Stage>(i);
    }
    return std::nullopt;
}

Compatibility compatibility(SlotType from, SlotType to) {
    if (from == SlotType::Generic || to == SlotType::Generic) return {true, false, ""};
    char cell = kCompatibility[static_cast<size_t>(from) - 1][static_cast<size_t>(to) - 1];
    if (cell == '=') return {true, false, ""};
    if (cell == 'b') return {true, true, ""};
    return {false, false, refusalReason(cell)};
}

SpaceRule spaceRule(Space source, Space target) {
    switch (kSpaceRules[static_cast<size_t>(source)][static_cast<size_t>(target)]) {
        case 's': return SpaceRule::TakeSource;
        case 't': return SpaceRule::TakeTarget;
        case 'T': return SpaceRule::InsertTransform;
        default: return SpaceRule::Same;
    }
}

// [SECTION] Values
std::string valueProblem(SlotType type, const Value& value) {
    if (std::holds_alternative<std::monostate>(value)) return "";
    if (auto problem = numberProblem(value); !problem.empty()) return problem;
    bool isText = std::holds_alternative<std::string>(value);
    bool isNumber = std::holds_alternative<double>(value);
    auto* numbers = std::get_if<std::vector<double>>(&value);
    switch (type) {
        case SlotType::Texture2D:
        case SlotType::Cube: return isText ? "" : "a texture takes a path or a built-in name";
        case SlotType::Int:
            if (isNumber && std::floor(std::get<double>(value)) == std::get<double>(value)) {
                return "";
            }
            return "an int takes a whole number";
        case SlotType::Float: return isNumber ? "" : "a float takes one number";
        case SlotType::Generic:  // what it forwards or becomes is only known later
            if (isNumber || isText) return "";
            if (numbers && numbers->size() >= 2 && numbers->size() <= 16) return "";
            return "a generic slot takes numbers or text";
        default: break;
    }
    if (isNumber) return "";
    if (!numbers) return std::string(typeName(type)) + " takes numbers";
    if (static_cast<int>(numbers->size()) != componentCount(type)) {
        return countProblem(type, numbers->size());
    }
    return isText ? "text is not a number" : "";
}

std::string formatValue(const Value& value) {
    auto number = [](double x) {
        char buffer[32];
        std::snprintf(buffer, sizeof buffer, "%g", x);
        return std::string(buffer);
    };
    if (auto* b = std::get_if<bool>(&value)) return *b ? "true" : "false";
    if (auto* d = std::get_if<double>(&value)) return number(*d);
    if (auto* s = std::get_if<std::string>(&value)) return "\"" + *s + "\"";
    if (auto* v = std::get_if<std::vector<double>>(&value)) {
        std::string out = "[";
        for (size_t i = 0; i < v->size(); ++i) out += (i ? ", " : "") + number((*v)[i]);
        return out + "]";
    }
    return "none";
}

// [SECTION] Editor-only names
std::string_view windowModeName(WindowMode mode) {
    switch (mode) {
        case WindowMode::Minimized: return "minimized";
        case WindowMode::Maximized: return "maximized";
        default: return "normal";
    }
}

std::optional<WindowMode> windowModeFromName(std::string_view name) {
    if (name == "minimized") return WindowMode::Minimized;
    if (name == "normal") return WindowMode::Normal;
    if (name == "maximized") return WindowMode::Maximized;
    return std::nullopt;
}

}  // namespace loom::sg
