#pragma once
// Keyword variants: which variant of a pass a draw uses, and compiling variants to SPIR-V
// with glslang in-process. Selection rules are in docs/keywords.md.
//
//     loom::PassVariants variants(pass);                 // 768 for table91's Light pass
//     loom::VariantKey key = variants.select({&engineKeywords, &material.keywords, &globals});
//     loom::VariantCompiler compiler;
//     auto compiled = compiler.compile(effect, passIndex, key);   // cached per stage
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "engine/diagnostics.h"
#include "engine/effect.h"
#include "engine/material.h"

namespace loom {

// [SECTION] Keys and selection
// A variant of a pass: one keyword from each of its keyword sets, as a mixed-radix number
// (set 0 is the least significant digit).
using VariantKey = uint64_t;

// The keyword switches that apply to one draw, from highest precedence to lowest.
struct KeywordLayers {
    const KeywordSwitches* material = nullptr;
    const KeywordSwitches* global = nullptr;
    const KeywordSwitches* engine = nullptr;  // per pass: light type, SHADOW / NOSHADOW
};

// Keywords only the engine sets: a material or a global switch cannot change them.
bool isEngineOwnedKeyword(const std::string& keyword);  // POINT, SPOT, DIRECTIONAL

// Global keyword switches (Unity's Shader.EnableKeyword): game code sets them, every draw
// of the next frame sees them. Main thread only.
void setGlobalKeyword(const std::string& keyword, bool on);
void clearGlobalKeyword(const std::string& keyword);
const KeywordSwitches& globalKeywords();

class PassVariants {
public:
    explicit PassVariants(const Pass& pass);

    uint64_t count() const { return mCount; }
    const std::vector<KeywordSet>& sets() const { return mSets; }
    // The keyword chosen from each set ("_" for a no-keyword choice).
    std::vector<std::string> keywords(VariantKey key) const;
    // Keywords defined when compiling: `keywords()` without the "_" entries.
    std::vector<std::string> defines(VariantKey key) const;
    VariantKey select(const KeywordLayers& layers) const;
    // The set indices whose choice can change the code of `stage` (kVertexStage or
    // kFragmentStage): the set applies to the stage and one of its keywords appears in
    // the stage's source. Other digits are zeroed by `stageKey`.
    uint64_t stageKey(VariantKey key, uint8_t stage) const;

private:
    std::vector<KeywordSet> mSets;
    std::vector<uint64_t> mRadix;  // place value of each set's digit
    std::vector<uint8_t> mUsedBy;  // per set: stage bits whose source mentions it
    uint64_t mCount = 1;
};

// [SECTION] Compiled stages
struct UniformInfo {
    std::string name;
    int glType = 0;  // GL_FLOAT_VEC4, GL_SAMPLER_2D, ...
    int arraySize = 1;
};

// One stage of one variant, after glslang and spirv-opt.
struct StageProgram {
    uint8_t stage = kVertexStage;
    std::string glsl;                   // the complete source given to glslang (and to GL)
    std::vector<uint32_t> spirv;        // optimised (spirv-opt -O)
    int instructions = 0;               // executable instructions in the optimised SPIR-V
    int interpolatorSlots = 0;          // vertex stage: vec4 slots its outputs occupy
    std::vector<UniformInfo> uniforms;  // reflection: uniforms and samplers, by name
    std::vector<Diagnostic> problems;   // mapped to effect-file lines
    bool ok = false;
};

struct CompiledVariant {
    VariantKey key = 0;
    std::shared_ptr<const StageProgram> vertex, fragment;
    bool ok() const { return vertex && fragment && vertex->ok && fragment->ok; }
};

struct CompileStats {
    uint64_t variants = 0;
    uint64_t stageCompiles = 0;  // distinct stage programs compiled
    double seconds = 0.0;
};

// Compiles variants; each distinct (pass, stage, stage key) is compiled once and cached.
// Safe to call from several threads.
class VariantCompiler {
public:
    // `optimize`: run spirv-opt -O and count instructions (on for `loom variants`; the
    // runtime only needs validation and may turn it off).
    explicit VariantCompiler(bool optimize = true) : mOptimize(optimize) {}

    CompiledVariant compile(const Effect& effect, size_t passIndex, VariantKey key);
    // The same with the pass's variants already built (they scan the program's source).
    CompiledVariant compile(const Effect& effect, size_t passIndex, const PassVariants& variants,
                            VariantKey key);
    // Every variant of every pass, on `threads` workers (0: all cores). With `deduplicate`
    // off every variant compiles both stages itself (for comparison).
    CompileStats compileAll(const Effect& effect, unsigned threads = 0, bool deduplicate = true);
    // Whether both stages of the variant are compiled already (`compile` returns at once).
    bool has(const Effect& effect, size_t passIndex, const PassVariants& variants, VariantKey key);

    // Takes the stages `from` compiled for `source` as this compiler's for `target`, an effect
    // parsed from the same text (another thread's parse of it): a pass whose GLSL differs is
    // left out. The compilers must optimize alike.
    void adopt(VariantCompiler& from, const Effect& source, const Effect& target);

    void clear();

private:
    struct StageId {
        const Effect* effect;
        size_t pass;
        uint8_t stage;
        uint64_t stageKey;
        auto operator<=>(const StageId&) const = default;
    };
    std::shared_ptr<const StageProgram> stage(const Effect& effect, size_t passIndex,
                                              const PassVariants& variants, VariantKey key,
                                              uint8_t stage);
    bool mOptimize;
    std::mutex mMutex;
    std::map<StageId, std::shared_ptr<const StageProgram>> mStages;
};

// Compiles one stage of `pass` with the given keywords defined (no caching).
std::shared_ptr<StageProgram> compileStage(const Pass& pass, uint8_t stage,
                                           const std::vector<std::string>& defines, bool optimize);

}  // namespace loom
