// Variant keys and the keyword selection rules of docs/keywords.md.
#include <engine/variants.h>
#include <gtest/gtest.h>

namespace loom {
namespace {

Pass passFrom(const std::string& pragmas, const std::string& body = "") {
    std::string text = "Shader \"T\" { SubShader { Pass {\nGLSLPROGRAM\n" + pragmas +
                       "\n#ifdef VERTEX\nvoid main() {}\n#endif\n#ifdef FRAGMENT\n" + body +
                       "\nvoid main() {}\n#endif\nENDGLSL\n} } }\n";
    std::vector<Diagnostic> problems;
    std::optional<Effect> effect =
        parseEffect(text, "t.shader", defaultIncludeResolver(), problems);
    EXPECT_FALSE(hasErrors(problems));
    return effect->subShaders.at(0).passes.at(0);
}

const std::string kLightAndShadow =
    "#pragma multi_compile POINT SPOT DIRECTIONAL\n#pragma multi_compile SHADOW NOSHADOW";

std::vector<std::string> selected(const PassVariants& v, const KeywordSwitches& material,
                                  const KeywordSwitches& global, const KeywordSwitches& engine) {
    return v.keywords(v.select({&material, &global, &engine}));
}

TEST(Keywords, VariantCountIsTheProductOfTheSets) {
    PassVariants v(passFrom(kLightAndShadow + "\n#pragma multi_compile _ HDR"));
    EXPECT_EQ(v.count(), 12u);
    EXPECT_EQ(v.keywords(0), (std::vector<std::string>{"POINT", "SHADOW", "_"}));
    EXPECT_EQ(v.defines(0), (std::vector<std::string>{"POINT", "SHADOW"}));
    // Set 0 is the least significant digit.
    EXPECT_EQ(v.keywords(1), (std::vector<std::string>{"SPOT", "SHADOW", "_"}));
    EXPECT_EQ(v.keywords(11), (std::vector<std::string>{"DIRECTIONAL", "NOSHADOW", "HDR"}));
}

TEST(Keywords, NothingSetPicksTheFirstKeywordOfEachSet) {
    PassVariants v(passFrom(kLightAndShadow));
    EXPECT_EQ(selected(v, {}, {}, {}), (std::vector<std::string>{"POINT", "SHADOW"}));
}

TEST(Keywords, EngineKeywordsChooseWhenNothingElseIsSet) {
    PassVariants v(passFrom(kLightAndShadow));
    EXPECT_EQ(selected(v, {}, {}, {{"SPOT", true}, {"NOSHADOW", true}}),
              (std::vector<std::string>{"SPOT", "NOSHADOW"}));
}

TEST(Keywords, MaterialBeatsGlobalBeatsEngine) {
    PassVariants v(passFrom(kLightAndShadow));
    KeywordSwitches engine{{"POINT", true}, {"SHADOW", true}};
    EXPECT_EQ(selected(v, {}, {{"NOSHADOW", true}}, engine)[1], "NOSHADOW");
    EXPECT_EQ(selected(v, {{"SHADOW", true}}, {{"NOSHADOW", true}}, engine)[1], "SHADOW");
}

TEST(Keywords, SwitchingAKeywordOffPicksTheNextOneInItsSet) {
    PassVariants v(passFrom(kLightAndShadow));
    KeywordSwitches engine{{"POINT", true}, {"SHADOW", true}};
    // Game code turns SHADOW off on the material: the engine's SHADOW no longer applies.
    EXPECT_EQ(selected(v, {{"SHADOW", false}}, {}, engine)[1], "NOSHADOW");
    EXPECT_EQ(selected(v, {}, {{"SHADOW", false}}, engine)[1], "NOSHADOW");
    // ... but a material switch on beats a global switch off.
    EXPECT_EQ(selected(v, {{"SHADOW", true}}, {{"SHADOW", false}}, engine)[1], "SHADOW");
}

TEST(Keywords, LightTypeKeywordsListenToTheEngineOnly) {
    PassVariants v(passFrom(kLightAndShadow));
    EXPECT_TRUE(isEngineOwnedKeyword("SPOT"));
    EXPECT_FALSE(isEngineOwnedKeyword("SHADOW"));
    KeywordSwitches engine{{"DIRECTIONAL", true}};
    EXPECT_EQ(selected(v, {{"POINT", true}}, {{"SPOT", true}}, engine)[0], "DIRECTIONAL");
    EXPECT_EQ(selected(v, {{"DIRECTIONAL", false}}, {}, engine)[0], "DIRECTIONAL");
}

TEST(Keywords, UnderscoreMeansNoKeyword) {
    PassVariants v(passFrom("#pragma multi_compile _ FOG"));
    EXPECT_EQ(selected(v, {}, {}, {}), (std::vector<std::string>{"_"}));
    EXPECT_EQ(selected(v, {{"FOG", true}}, {}, {}), (std::vector<std::string>{"FOG"}));
    EXPECT_TRUE(v.defines(v.select({})).empty());
}

TEST(Keywords, StageKeyIgnoresSetsAStageDoesNotMention) {
    // Only the fragment stage mentions SHADOW; no stage mentions the vendor set.
    PassVariants v(passFrom(kLightAndShadow + "\n#pragma multi_compile NVIDIA ATI",
                            "#ifdef SHADOW\nfloat s = 1.0;\n#endif"));
    EXPECT_EQ(v.count(), 12u);
    for (VariantKey k = 0; k < v.count(); ++k) {
        EXPECT_EQ(v.stageKey(k, kVertexStage), 0u) << k;
        // Fragment: the shadow digit survives, the light digit is unused, the vendor gone.
        EXPECT_EQ(v.stageKey(k, kFragmentStage), ((k / 3) % 2) * 3) << k;
    }
}

TEST(Keywords, StageKeyFollowsStageRestrictedPragmas) {
    PassVariants v(
        passFrom("#pragma multi_compile_vertex WIND _", "#ifdef WIND\nfloat w = 1.0;\n#endif"));
    // WIND is mentioned in the fragment code, but the set only applies to the vertex stage,
    // where the fragment code cannot be seen.
    EXPECT_EQ(v.stageKey(1, kFragmentStage), 0u);
    // The same set for both stages: now the fragment stage depends on it.
    PassVariants both(
        passFrom("#pragma multi_compile WIND _", "#ifdef WIND\nfloat w = 1.0;\n#endif"));
    EXPECT_EQ(both.stageKey(1, kFragmentStage), 1u);
}

TEST(Keywords, LibraryLightFunctionsMakeLightTypesMatterInTheFragmentStageOnly) {
    Pass pass = passFrom("#pragma multi_compile POINT SPOT DIRECTIONAL\n#include \"Loom.glsl\"");
    PassVariants v(pass);
    EXPECT_EQ(v.stageKey(2, kVertexStage), 0u);
    EXPECT_EQ(v.stageKey(2, kFragmentStage), 2u);
}

}  // namespace
}  // namespace loom
