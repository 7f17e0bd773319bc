#pragma once
// What crosses between the compiler's phases (compiler.h lists them), one file each:
//   compile_passes.cpp         compile graph -> per pass, the ops (values) it computes and the
//                              uniforms and textures they read
//   compile_placement.cpp      ops -> the stage of each, which stage emits it, under which keyword
//   compile_interpolators.cpp  scheduled ops -> the values crossing the stages, in vec4 slots
//   compile_effect_writer.cpp  the passes -> the effect file text, its source map and the
//                              CompiledEffect; it drives the phases (compileGraph())
// What a phase needs only for itself stays in its file's anonymous namespace.
#include <map>
#include <set>
#include <string>
#include <vector>

#include "shadergraph/compiler.h"

namespace loom::sg::compiler {

enum class Mode { Base, Light, ShadowCaster };

// [SECTION] Uniforms: material properties and textures (found by pass building, declared by
// the writer)
struct TextureUniform {
    std::string name;
    SlotType type = SlotType::Texture2D;
    std::string defaultName = "white";  // what the effect file says
    std::string path;                   // a file, given to the material as its value
    bool linear = false;
    std::string displayName;
    bool published = false;  // a published slot's property; else one per distinct texture
};

struct Properties {
    std::vector<MaterialProperty> published;
    std::map<std::string, const MaterialProperty*> byName;
    std::vector<TextureUniform> textures;
    std::set<std::string> names;

    // The uniform of a texture input: the published one, or one per distinct texture value
    // (a built-in name such as "white", or a file), named after `owner` (the node type).
    std::string texture(SlotType type, const std::string& value, bool linear,
                        const std::string& owner, const std::string& publishedName);
};

// [SECTION] The ops of a pass: one value (or a few) each, readers after what they read
struct Variable {
    std::string name;
    SlotType type = SlotType::Float;
    bool normalized = false;
};

struct Op {
    int node = -1;  // compile node index; -1 for a built-in value
    const BuiltinValue* builtin = nullptr;
    NodeId id = kNoNode;
    std::vector<std::string> code;  // statements, placeholders expanded
    std::string functions;
    std::vector<Variable> variables;
    std::vector<int> deps;  // ops read (with repeats: one per reading input)
    std::set<std::string> uniforms;
    std::vector<std::string> keywords;
    bool linear = false;
    bool additive = false;      // linear in all inputs together
    bool attributes = false;    // reads vertex attributes: the vertex stage computes it
    bool fragmentOnly = false;  // samples textures, or reads a fragment-only value
    Stage forced = Stage::Either;
    bool light = false;  // reads the light being drawn
    // Placement.
    bool canVertex = true;        // nothing it reads (at any depth) exists only per fragment
    Stage stage = Stage::Either;  // Vertex: per vertex, interpolated; Either: uniform
    bool inVertex = false, inFragment = false, interpolated = false;
    bool renormalize = false;  // interpolated unit vector that a fragment reader wants unit
    // Keyword guards: the op is emitted only `#if defined(guard)` in that stage ("" always).
    std::string vertexGuard, fragmentGuard;
};

struct PassOutputs {
    std::string color, alpha, emission;  // GLSL expressions; empty: none
};

// A value computed per vertex and read per fragment, in its vec4 slot.
struct Interpolant {
    std::string variable;
    SlotType type;
    bool normalized;
    int slot = 0, offset = 0;
    NodeId node;
    std::string guard;  // written and read only with this keyword ("" always)
};

// One pass as the phases fill it in: pass building gives the ops, outputs and roots;
// placement the ops' stages and guards; packing the interpolants and slots.
struct BuiltPass {
    Mode mode = Mode::Base;
    std::vector<Op> ops;
    PassOutputs outputs;
    std::string worldPosition;  // the variable gl_Position is made from, when not displaced
    std::set<std::string> uniforms;
    std::vector<int> fragmentRoots, vertexRoots;  // the ops each stage's outputs read
    std::vector<Interpolant> interpolants;
    int slots = 0;        // all the vec4 slots, matrices' columns included
    int vectorSlots = 0;  // loom_v0 ...
};

// [SECTION] Pass building (compile_passes.cpp)
struct PassRequest {
    Mode mode = Mode::Base;
    std::vector<std::string> rootInputs;  // the Output node's inputs this pass draws
    bool preview = false;                 // draw one output of the root node instead
    std::string previewOutput;
    bool previewLit = false;  // ... lit as a matte surface (Base: ambient; Light: each light)
};

// The ops of one pass, from the compile graph's root; textures it reads join `properties`.
BuiltPass buildPass(const CompileGraph& graph, const PassRequest& request, Properties& properties);
// Whether what Color shows depends on the light: then a Light pass draws it per light.
bool colorReadsLight(const CompileGraph& graph, bool preview, const std::string& previewOutput,
                     Properties properties);

// [SECTION] Placement and scheduling (compile_placement.cpp)
// The stage of each op (StageConflict warnings where a forced stage cannot hold).
void place(std::vector<Op>& ops, Placement placement, Diagnostics& diagnostics);
// Which ops each stage emits, which cross between them, and under which keyword.
void schedule(BuiltPass& pass, Diagnostics& diagnostics);

// [SECTION] Interpolator packing (compile_interpolators.cpp)
// The interpolants of a scheduled pass in as few vec4 slots as fit; Interpolators errors
// when more than `maxInterpolators` slots are needed.
void packInterpolants(BuiltPass& pass, int maxInterpolators, Diagnostics& diagnostics);

// [SECTION] GLSL text (compile_glsl_text.cpp)
std::string number(double v);  // a GLSL float literal
std::vector<std::string> splitLines(const std::string& text);
inline bool isMatrix(SlotType type) {
    return type == SlotType::Mat3 || type == SlotType::Mat4;
}

}  // namespace loom::sg::compiler
