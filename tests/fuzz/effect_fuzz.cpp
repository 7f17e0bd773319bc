// libFuzzer target for effect files (`.shader`): any bytes, parsed with the default include
// resolver as the scratch project's shaders/fuzz.shader (fuzz_scratch.h: `#include
// "Loom.glsl"` finds engine/glsl, the corpus's .glsl files sit beside it). Parsing must not
// crash, hang or throw; every pass of an effect without errors then goes through keyword
// variant selection (not glslang: GLSL's own parser is fuzzed upstream).
// Run: tools/fuzz.sh effect SECONDS (docs/fuzzing.md).
#include <cstdint>
#include <string_view>

#include <engine/effect.h>
#include <engine/variants.h>

#include "fuzz_scratch.h"

namespace {

void selectVariants(const loom::Pass& pass) {
    loom::PassVariants variants(pass);
    loom::KeywordSwitches none;
    loom::VariantKey key = variants.select({&none, &none, &none});
    (void)variants.defines(key);
    (void)variants.stageKey(key, loom::kVertexStage);
    (void)variants.stageKey(variants.count() - 1, loom::kFragmentStage);
    (void)variants.keywords(variants.count() - 1);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const std::string file =
        (loom::fuzz::scratchProject("effect") / "shaders" / "fuzz.shader").string();
    static const loom::IncludeResolver includes = loom::defaultIncludeResolver();
    std::string_view text(reinterpret_cast<const char*>(data), size);
    std::vector<loom::Diagnostic> problems;
    std::optional<loom::Effect> effect = loom::parseEffect(text, file, includes, problems);
    for (const loom::Diagnostic& d : problems) (void)d.format();
    if (!effect || loom::hasErrors(problems)) return 0;  // the engine keeps only sound effects
    for (const loom::SubShader& sub : effect->subShaders)
        for (const loom::Pass& pass : sub.passes) selectVariants(pass);
    return 0;
}
