#pragma once
// Effect files (`.shader`): the engine's shader format, ShaderLab-like with GLSL programs.
// The full format is in docs/effect-files.md. Parsing never throws and never stops at the
// first problem: it returns what it could read and appends every problem to `problems`.
//
//     std::vector<loom::Diagnostic> problems;
//     std::optional<loom::Effect> fx = loom::loadEffectFile("content/shaders/glossy.shader",
//                                                            problems);
#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "engine/diagnostics.h"

namespace loom {

// [SECTION] Properties
enum class PropertyType { Float, Range, Color, Vector, Texture2D, Cube };

struct Property {
    std::string name;         // `_Color`: the GLSL uniform name
    std::string displayName;  // "Main Color"
    PropertyType type = PropertyType::Float;
    float rangeMin = 0.0f, rangeMax = 1.0f;  // Range only
    glm::vec4 value{0.0f};                   // Float/Range use .x; Color/Vector all four
    std::string texture;  // Texture2D/Cube default: "white", "black", "gray", "bump"
    SourceLocation where;
};

// [SECTION] Render state
enum class BlendFactor {
    Zero,
    One,
    SrcColor,
    OneMinusSrcColor,
    SrcAlpha,
    OneMinusSrcAlpha,
    DstColor,
    OneMinusDstColor,
    DstAlpha,
    OneMinusDstAlpha
};
struct BlendMode {
    bool enabled = false;  // `Blend Off`
    BlendFactor src = BlendFactor::One, dst = BlendFactor::Zero;
};
enum class CullMode { Back, Front, Off };
enum class CompareFunc { Less, LEqual, Equal, GEqual, Greater, NotEqual, Always, Never };

// A state that is not set at a level is inherited from the enclosing one (Pass inside
// SubShader inside Category); what is set nowhere takes the renderer's default for the
// pass's LightMode (docs/effect-files.md): Base/Always/ShadowCaster passes Blend Off,
// ZWrite On; Light passes Blend One One, ZWrite Off; all Cull Back, ZTest LEqual.
struct RenderState {
    std::optional<BlendMode> blend;
    std::optional<CullMode> cull;
    std::optional<bool> zWrite;
    std::optional<CompareFunc> zTest;
    std::optional<uint8_t> colorMask;  // bits: R=1 G=2 B=4 A=8
    std::optional<glm::vec2> offset;   // (factor, units)

    // This state with every unset field taken from `outer`.
    RenderState inheriting(const RenderState& outer) const;
};

// [SECTION] Passes and programs
enum class LightMode { Always, Base, Light, ShadowCaster };
const char* lightModeName(LightMode mode);  // "Always", "Base", "Light", "ShadowCaster"

constexpr uint8_t kVertexStage = 1, kFragmentStage = 2, kBothStages = 3;  // stage bits

// One `#pragma multi_compile A B C` line. `_` stands for "no keyword" and is kept as "_".
struct KeywordSet {
    std::vector<std::string> keywords;
    uint8_t stages = kBothStages;  // multi_compile_vertex / multi_compile_fragment
    SourceLocation where;
};

// The GLSL between GLSLPROGRAM and ENDGLSL, ready for a compiler: `#include`s are expanded,
// `#pragma multi_compile` lines blanked, and `#line L F` directives keep every line's origin,
// so a compiler's "F:L" names `files[F]`, line L. The text has no `#version`; the variant
// compiler adds it with the stage and keyword defines.
struct ProgramSource {
    std::string glsl;
    std::vector<std::string> files;  // index 0 is the effect file itself
    SourceLocation where;            // the GLSLPROGRAM line
};

struct Pass {
    std::string name;
    LightMode lightMode = LightMode::Always;
    std::map<std::string, std::string> tags;
    RenderState state;  // already inheriting from the SubShader and Category
    ProgramSource program;
    std::vector<KeywordSet> keywordSets;
    SourceLocation where;
};

// Queue values as in Unity: Background 1000, Geometry 2000, AlphaTest 2450,
// Transparent 3000, Overlay 4000; "Transparent+1" is 3001.
constexpr int kQueueGeometry = 2000;
constexpr int kQueueTransparent = 3000;

struct SubShader {
    std::map<std::string, std::string> tags;
    int queue = kQueueGeometry;
    std::vector<Pass> passes;
    SourceLocation where;
};

struct Effect {
    std::string name;  // `Shader "Loom/Glossy"`
    std::string path;
    std::vector<Property> properties;
    std::vector<SubShader> subShaders;
    std::string fallback;  // empty when none

    const Property* findProperty(std::string_view name) const;
    // The optional vertex inputs its programs read, by glTF attribute name: "TEXCOORD_0"
    // (loom_UV0), "TEXCOORD_1" (loom_UV1), "TANGENT" (loom_Tangent). What a program reads is
    // what its text names outside Loom.glsl's declarations, in any variant: a mesh drawn with
    // the effect must have them (the glTF loader warns, gltf.missing_attribute).
    std::set<std::string> vertexInputsRead() const;
};

// [SECTION] Parsing
// Finds an `#include "name"` made from `includingFile`: the engine's GLSL library folder
// first, then the including file's folder. Returns the resolved path and text; or, for a
// name that reaches outside the project (docs/project.md), only `refused` and `why`, which
// the parser reports at the #include line. nullopt: not found.
struct IncludedFile {
    std::string path;
    std::string text;
    std::optional<DiagnosticCode> refused;
    std::string why;
};
using IncludeResolver = std::function<std::optional<IncludedFile>(std::string_view name,
                                                                  std::string_view includingFile)>;

// The engine's GLSL library folder (engine/glsl), where `#include "Loom.glsl"` is found.
std::string glslLibraryDir();
IncludeResolver defaultIncludeResolver();

std::optional<Effect> parseEffect(std::string_view text, std::string_view path,
                                  const IncludeResolver& includes,
                                  std::vector<Diagnostic>& problems);
std::optional<Effect> loadEffectFile(const std::string& path, std::vector<Diagnostic>& problems);

}  // namespace loom
