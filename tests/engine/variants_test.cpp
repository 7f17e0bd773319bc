// Variant compilation with glslang: counts, deduplication, reflection, error mapping.
#include <engine/variants.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

namespace loom {
namespace {

std::string content(const std::string& relative) {
    return std::string(LOOM_SOURCE_DIR) + "/content/" + relative;
}

Effect load(const std::string& path) {
    std::vector<Diagnostic> problems;
    std::optional<Effect> effect = loadEffectFile(path, problems);
    EXPECT_FALSE(hasErrors(problems)) << (problems.empty() ? "" : problems[0].format());
    return effect ? *effect : Effect{};
}

Effect parse(const std::string& text, const std::string& path = "inline.shader") {
    std::vector<Diagnostic> problems;
    std::optional<Effect> effect = parseEffect(text, path, defaultIncludeResolver(), problems);
    EXPECT_FALSE(hasErrors(problems)) << (problems.empty() ? "" : problems[0].format());
    return effect ? *effect : Effect{};
}

TEST(Variants, Table91HasTheThesisVariantCountAndFewDistinctStages) {
    Effect effect = load(content("shaders/table91.shader"));
    VariantCompiler compiler(false);
    CompileStats stats = compiler.compileAll(effect);
    EXPECT_EQ(stats.variants, 768u);
    // The vertex code uses no keyword; the fragment code uses the light type (3) and the
    // HDR set (4 choices).
    EXPECT_EQ(stats.stageCompiles, 1u + 12u);
    for (VariantKey k = 0; k < 768; ++k) ASSERT_TRUE(compiler.compile(effect, 0, k).ok()) << k;
}

TEST(Variants, DeduplicatedStagesAreTheSameProgramAsCompilingEachVariant) {
    Effect effect = load(content("shaders/table91.shader"));
    VariantCompiler compiler(true);
    PassVariants variants(effect.subShaders[0].passes[0]);
    for (VariantKey k : {VariantKey(0), VariantKey(5), VariantKey(300), VariantKey(767)}) {
        CompiledVariant shared = compiler.compile(effect, 0, k);
        auto alone =
            compileStage(effect.subShaders[0].passes[0], kFragmentStage, variants.defines(k), true);
        EXPECT_EQ(shared.fragment->spirv, alone->spirv) << k;
    }
}

// What a graph editor's worker compiled for its parse of an effect is used for the asset's
// own parse of the same text (the same stage programs, nothing compiled again), and only
// where the GLSL is the same.
TEST(Variants, AdoptedStagesAreUsedForAnotherParseOfTheSameText) {
    Effect worker = load(content("shaders/glossy.shader"));
    Effect asset = load(content("shaders/glossy.shader"));
    VariantCompiler validated(false);
    validated.compileAll(worker);
    VariantCompiler renderer(false);
    renderer.adopt(validated, worker, asset);
    for (VariantKey k : {VariantKey(0), VariantKey(3)}) {
        EXPECT_EQ(renderer.compile(asset, 1, k).fragment, validated.compile(worker, 1, k).fragment);
        EXPECT_EQ(renderer.compile(asset, 1, k).vertex, validated.compile(worker, 1, k).vertex);
    }
    Effect edited = asset;
    edited.subShaders[0].passes[1].program.glsl += "\n// edited";
    VariantCompiler other(false);
    other.adopt(validated, worker, edited);
    EXPECT_NE(other.compile(edited, 1, 0).fragment, validated.compile(worker, 1, 0).fragment);
    EXPECT_EQ(other.compile(edited, 0, 0).fragment, validated.compile(worker, 0, 0).fragment);
    VariantCompiler optimizing(true);  // counts differ from validation alone: nothing taken
    optimizing.adopt(validated, worker, asset);
    EXPECT_NE(optimizing.compile(asset, 0, 0).fragment, validated.compile(worker, 0, 0).fragment);
}

TEST(Variants, GlossyCompilesEveryVariantWithInstructionCountsAndReflection) {
    Effect effect = load(content("shaders/glossy.shader"));
    VariantCompiler compiler(true);
    ASSERT_EQ(effect.subShaders[0].passes.size(), 2u);
    CompiledVariant base = compiler.compile(effect, 0, 0);
    ASSERT_TRUE(base.ok());
    EXPECT_GT(base.vertex->instructions, 0);
    EXPECT_GT(base.fragment->instructions, 0);
    auto has = [](const StageProgram& s, const std::string& name) {
        return std::any_of(s.uniforms.begin(), s.uniforms.end(),
                           [&](const UniformInfo& u) { return u.name == name; });
    };
    EXPECT_TRUE(has(*base.fragment, "_MainTex"));
    EXPECT_TRUE(has(*base.fragment, "_Color"));
    EXPECT_TRUE(has(*base.vertex, "loom_MatrixVP"));
    PassVariants light(effect.subShaders[0].passes[1]);
    EXPECT_EQ(light.count(), 6u);
    for (VariantKey k = 0; k < light.count(); ++k) {
        CompiledVariant v = compiler.compile(effect, 1, k);
        ASSERT_TRUE(v.ok());
        EXPECT_EQ(v.vertex->interpolatorSlots, 3);  // worldPos, normal, uv
    }
    // A spot light's fragment stage does more work than a directional one's.
    EXPECT_GT(compiler.compile(effect, 1, 1).fragment->instructions,
              compiler.compile(effect, 1, 2).fragment->instructions);
}

const char* kBrokenFragment = R"(Shader "Broken" {
    SubShader {
        Pass {
            GLSLPROGRAM
            #include "Loom.glsl"
            #ifdef VERTEX
            void main() { gl_Position = vec4(loom_Position, 1.0); }
            #endif
            #ifdef FRAGMENT
            out vec4 fragColor;
            void main() {
                fragColor = vec4(1.0) * undefinedThing;
            }
            #endif
            ENDGLSL
        }
    }
}
)";

TEST(Variants, GlslErrorsNameTheEffectFileLineAndColumn) {
    Effect effect = parse(kBrokenFragment, "broken.shader");
    VariantCompiler compiler(false);
    CompiledVariant v = compiler.compile(effect, 0, 0);
    EXPECT_TRUE(v.vertex->ok);
    ASSERT_FALSE(v.fragment->ok);
    ASSERT_FALSE(v.fragment->problems.empty());
    const Diagnostic& d = v.fragment->problems[0];
    EXPECT_EQ(d.code, DiagnosticCode::GlslError);
    EXPECT_EQ(d.where.file, "broken.shader");
    EXPECT_EQ(d.where.line, 12);
    EXPECT_EQ(d.where.column, 41);  // the 'undefinedThing' token
    EXPECT_NE(d.sourceLine.find("undefinedThing"), std::string::npos);
}

TEST(Variants, GlslErrorsInsideAnIncludedFileNameThatFile) {
    namespace fs = std::filesystem;
    fs::path dir = fs::temp_directory_path() / "loom_variants_include";
    fs::create_directories(dir);
    std::ofstream(dir / "helpers.glsl") << "// helper\nfloat helper() {\n    return nope;\n}\n";
    std::string text = R"(Shader "Inc" { SubShader { Pass {
GLSLPROGRAM
#include "helpers.glsl"
#ifdef VERTEX
void main() { gl_Position = vec4(helper()); }
#endif
#ifdef FRAGMENT
out vec4 c;
void main() { c = vec4(1.0); }
#endif
ENDGLSL
} } }
)";
    std::ofstream((dir / "inc.shader").string()) << text;
    Effect effect = load((dir / "inc.shader").string());
    VariantCompiler compiler(false);
    CompiledVariant v = compiler.compile(effect, 0, 0);
    ASSERT_FALSE(v.vertex->ok);
    const Diagnostic& d = v.vertex->problems.at(0);
    EXPECT_EQ(fs::path(d.where.file).filename(), "helpers.glsl");
    EXPECT_EQ(d.where.line, 3);
    EXPECT_EQ(d.where.column, 12);
}

TEST(Variants, WithoutDeduplicationEveryVariantCompilesBothStages) {
    Effect effect = load(content("shaders/glossy.shader"));
    VariantCompiler compiler(false);
    CompileStats stats = compiler.compileAll(effect, 2, false);
    EXPECT_EQ(stats.variants, 7u);
    EXPECT_EQ(stats.stageCompiles, 14u);
}

}  // namespace
}  // namespace loom
