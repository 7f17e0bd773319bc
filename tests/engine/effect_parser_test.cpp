// Effect-file parser: what a shader author would check. Tests assert codes and positions,
// never message text. Corpus files live in tests/corpus/effects (expected.txt lists them).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>

#include "../test_support.h"
#include "engine/effect.h"

namespace loom {
namespace {

namespace fs = std::filesystem;

// [SECTION] Helpers
const std::string kCorpus = LOOM_TEST_DIR "/corpus/effects";

struct Parsed {
    std::optional<Effect> effect;
    std::vector<Diagnostic> problems;
};

// Resolves includes from a map of name -> text; the resolved path is the name itself.
IncludeResolver mapResolver(std::map<std::string, std::string> files) {
    return [files = std::move(files)](std::string_view name,
                                      std::string_view) -> std::optional<IncludedFile> {
        auto it = files.find(std::string(name));
        if (it == files.end()) return std::nullopt;
        return IncludedFile{it->first, it->second};
    };
}

Parsed parse(std::string_view text, const IncludeResolver& includes = mapResolver({})) {
    Parsed p;
    p.effect = parseEffect(text, "test.shader", includes, p.problems);
    return p;
}

using test::CorpusEntry;
using test::errorCodeSet;
using test::readText;

std::vector<const Diagnostic*> withCode(const std::vector<Diagnostic>& problems,
                                        DiagnosticCode code) {
    std::vector<const Diagnostic*> found;
    for (const Diagnostic& d : problems)
        if (d.code == code) found.push_back(&d);
    return found;
}

// A program with both stages, `extra` lines first.
std::string program(const std::string& extra = "") {
    return "GLSLPROGRAM\n" + extra +
           "#ifdef VERTEX\nvoid main() {}\n#endif\n#ifdef FRAGMENT\nvoid main() {}\n#endif\n"
           "ENDGLSL\n";
}

// Line 1 Shader, 2 SubShader, 3 Pass, 4.. `passBody`, then a program with `extra` first.
std::string shaderWithPass(const std::string& passBody, const std::string& extra = "") {
    return "Shader \"Test/Pass\" {\nSubShader {\nPass {\n" + passBody + program(extra) +
           "}\n}\n}\n";
}

// Where a GLSL compiler would say the line of `glsl` containing `needle` comes from,
// following `#line L F` (which numbers the NEXT line L).
struct Origin {
    int file = -1;
    int line = 0;
};

Origin originOf(const std::string& glsl, std::string_view needle) {
    Origin o;
    std::istringstream in(glsl);
    std::string text;
    while (std::getline(in, text)) {
        if (text.rfind("#line ", 0) == 0) {
            std::istringstream directive(text.substr(6));
            directive >> o.line >> o.file;
            continue;
        }
        if (text.find(needle) != std::string::npos) return o;
        ++o.line;
    }
    return Origin{};
}

int lineCount(std::string_view text) {
    return int(std::count(text.begin(), text.end(), '\n')) + 1;
}

// [SECTION] Valid files
TEST(EffectParser, ReadsNameFallbackAndEveryPropertyType) {
    std::vector<Diagnostic> problems;
    auto fx = loadEffectFile(kCorpus + "/valid/glossy.shader", problems);
    ASSERT_TRUE(fx);
    EXPECT_TRUE(problems.empty()) << problems.front().format();
    EXPECT_EQ(fx->name, "Test/Glossy");
    EXPECT_EQ(fx->fallback, "Loom/VertexLit");
    ASSERT_EQ(fx->properties.size(), 10u);

    const Property* color = fx->findProperty("_Color");
    ASSERT_TRUE(color);
    EXPECT_EQ(color->displayName, "Main Color");
    EXPECT_EQ(color->type, PropertyType::Color);
    EXPECT_EQ(color->value, glm::vec4(1, 0.5f, 0.25f, 1));
    EXPECT_EQ(color->where.line, 4);
    EXPECT_EQ(color->where.column, 9);
    EXPECT_EQ(fx->findProperty("_SpecColor")->value, glm::vec4(0.5f, 0.5f, 0.5f, 1.0f));

    const Property* shininess = fx->findProperty("_Shininess");
    EXPECT_EQ(shininess->type, PropertyType::Range);
    EXPECT_FLOAT_EQ(shininess->rangeMin, 0.01f);
    EXPECT_FLOAT_EQ(shininess->rangeMax, 1.0f);
    EXPECT_FLOAT_EQ(shininess->value.x, 0.078f);
    EXPECT_FLOAT_EQ(fx->findProperty("_Gloss")->value.x, -0.15f);
    EXPECT_EQ(fx->findProperty("_Steps")->type, PropertyType::Float);  // Int reads as Float
    EXPECT_FLOAT_EQ(fx->findProperty("_Steps")->value.x, 4.0f);
    EXPECT_EQ(fx->findProperty("_Dir")->value, glm::vec4(0, 1, 0, 0));
    EXPECT_EQ(fx->findProperty("_Scale")->value, glm::vec4(2, 3, 0, 0));
    EXPECT_EQ(fx->findProperty("_MainTex")->type, PropertyType::Texture2D);
    EXPECT_EQ(fx->findProperty("_MainTex")->texture, "white");
    EXPECT_EQ(fx->findProperty("_BumpMap")->texture, "bump");
    EXPECT_EQ(fx->findProperty("_Env")->type, PropertyType::Cube);
    EXPECT_EQ(fx->findProperty("_Env")->texture, "black");
    EXPECT_EQ(fx->findProperty("_Nope"), nullptr);
}

TEST(EffectParser, ReadsPassesTagsAndQueueThroughACategory) {
    std::vector<Diagnostic> problems;
    auto fx = loadEffectFile(kCorpus + "/valid/glossy.shader", problems);
    ASSERT_TRUE(fx);
    ASSERT_EQ(fx->subShaders.size(), 1u);
    const SubShader& sub = fx->subShaders[0];
    EXPECT_EQ(sub.queue, kQueueGeometry);
    EXPECT_EQ(sub.tags.at("RenderType"), "Opaque");  // from the Category
    EXPECT_EQ(sub.tags.at("Queue"), "Geometry");
    ASSERT_EQ(sub.passes.size(), 2u);
    EXPECT_EQ(sub.passes[0].name, "BASE");
    EXPECT_EQ(sub.passes[0].lightMode, LightMode::Base);
    EXPECT_EQ(sub.passes[0].tags.at("LightMode"), "Base");
    EXPECT_EQ(sub.passes[0].where.line, 21);
    EXPECT_EQ(sub.passes[1].lightMode, LightMode::Light);
    EXPECT_EQ(sub.passes[1].program.where.line, 42);
}

TEST(EffectParser, PassStateInheritsSubShaderWhichInheritsCategory) {
    std::vector<Diagnostic> problems;
    auto fx = loadEffectFile(kCorpus + "/valid/glossy.shader", problems);
    ASSERT_TRUE(fx);
    const Pass& base = fx->subShaders[0].passes[0];
    EXPECT_EQ(base.state.zWrite, true);  // Category
    EXPECT_EQ(base.state.cull, CullMode::Back);
    EXPECT_FALSE(base.state.blend);
    const Pass& light = fx->subShaders[0].passes[1];
    EXPECT_EQ(light.state.zWrite, false);  // the Pass wins over the Category
    EXPECT_EQ(light.state.zTest, CompareFunc::LEqual);
    ASSERT_TRUE(light.state.blend);
    EXPECT_TRUE(light.state.blend->enabled);
    EXPECT_EQ(light.state.blend->src, BlendFactor::One);
    EXPECT_EQ(light.state.blend->dst, BlendFactor::One);
}

TEST(EffectParser, InnermostStateWinsAtEveryLevel) {
    auto p = parse(R"fx(Shader "T" {
    Category {
        Cull Front
        ZTest Less
        ZWrite Off
        SubShader {
            Cull Back
            ZTest Greater
            Pass {
                Cull Off
)fx" + program() + R"fx(            }
            ZWrite On
        }
        ColorMask A
    }
})fx");
    ASSERT_TRUE(p.effect);
    EXPECT_TRUE(p.problems.empty()) << p.problems.front().format();
    const RenderState& s = p.effect->subShaders.at(0).passes.at(0).state;
    EXPECT_EQ(s.cull, CullMode::Off);          // Pass
    EXPECT_EQ(s.zTest, CompareFunc::Greater);  // SubShader over Category
    EXPECT_EQ(s.zWrite, true);                 // SubShader, though written after the Pass
    EXPECT_EQ(s.colorMask, 8);                 // Category, though written last
    EXPECT_FALSE(s.offset);                    // set nowhere
}

TEST(RenderState, InheritingTakesOnlyUnsetFieldsFromOuter) {
    RenderState inner, outer;
    inner.cull = CullMode::Off;
    outer.cull = CullMode::Front;
    outer.zWrite = false;
    outer.offset = glm::vec2(1, 2);
    RenderState s = inner.inheriting(outer);
    EXPECT_EQ(s.cull, CullMode::Off);
    EXPECT_EQ(s.zWrite, false);
    EXPECT_EQ(s.offset, glm::vec2(1, 2));
    EXPECT_FALSE(s.blend);
    EXPECT_FALSE(s.zTest);
    EXPECT_FALSE(s.colorMask);
}

TEST(EffectParser, ReadsEveryRenderStateValueInAnyCase) {
    std::vector<Diagnostic> problems;
    auto fx = loadEffectFile(kCorpus + "/valid/all_states.shader", problems);
    ASSERT_TRUE(fx);
    EXPECT_TRUE(problems.empty()) << problems.front().format();
    ASSERT_EQ(fx->subShaders.size(), 2u);
    const SubShader& first = fx->subShaders[0];
    EXPECT_EQ(first.queue, kQueueTransparent + 1);
    EXPECT_EQ(first.tags.at("Custom"), "kept as written");

    const RenderState& inherits = first.passes.at(0).state;
    ASSERT_TRUE(inherits.blend);
    EXPECT_EQ(inherits.blend->src, BlendFactor::SrcAlpha);
    EXPECT_EQ(inherits.blend->dst, BlendFactor::OneMinusSrcAlpha);
    EXPECT_EQ(inherits.cull, CullMode::Front);
    EXPECT_EQ(inherits.zTest, CompareFunc::Greater);
    EXPECT_EQ(inherits.colorMask, 1 | 2 | 4);
    EXPECT_EQ(inherits.offset, glm::vec2(-1.0f, -2.5f));
    EXPECT_FALSE(inherits.zWrite);

    const Pass& overrides = first.passes.at(1);
    EXPECT_EQ(overrides.lightMode, LightMode::ShadowCaster);  // "shadowcaster"
    ASSERT_TRUE(overrides.state.blend);
    EXPECT_FALSE(overrides.state.blend->enabled);
    EXPECT_EQ(overrides.state.cull, CullMode::Off);
    EXPECT_EQ(overrides.state.zWrite, false);
    EXPECT_EQ(overrides.state.zTest, CompareFunc::Always);
    EXPECT_EQ(overrides.state.colorMask, 0);
    EXPECT_EQ(overrides.state.offset, glm::vec2(0, 0));

    const SubShader& second = fx->subShaders[1];
    EXPECT_EQ(second.queue, 4000 - 10);  // "Overlay-10" on a Pass applies to its SubShader
    ASSERT_EQ(second.passes.size(), 4u);
    EXPECT_EQ(second.passes[0].state.blend->src, BlendFactor::OneMinusDstColor);
    EXPECT_EQ(second.passes[0].state.blend->dst, BlendFactor::DstAlpha);
    EXPECT_EQ(second.passes[0].state.zTest, CompareFunc::Equal);
    EXPECT_EQ(second.passes[0].state.colorMask, 8);
    EXPECT_EQ(second.passes[1].state.blend->src, BlendFactor::SrcColor);
    EXPECT_EQ(second.passes[1].state.blend->dst, BlendFactor::OneMinusSrcColor);
    EXPECT_EQ(second.passes[1].state.zTest, CompareFunc::GEqual);
    EXPECT_EQ(second.passes[1].state.colorMask, 15);
    EXPECT_EQ(second.passes[2].state.blend->src, BlendFactor::OneMinusDstAlpha);
    EXPECT_EQ(second.passes[2].state.zTest, CompareFunc::NotEqual);
    EXPECT_EQ(second.passes[3].state.blend->src, BlendFactor::DstColor);  // the SubShader's
    EXPECT_EQ(second.passes[3].state.blend->dst, BlendFactor::Zero);
    EXPECT_EQ(second.passes[3].state.zTest, CompareFunc::Never);
    EXPECT_EQ(second.passes[3].lightMode, LightMode::Always);  // the default
    EXPECT_EQ(fx->fallback, "");                               // Fallback Off
}

TEST(EffectParser, QueueNamesTakeOffsets) {
    const std::pair<const char*, int> cases[] = {{"Background", 1000},
                                                 {"Geometry+1", 2001},
                                                 {"AlphaTest", 2450},
                                                 {"Transparent - 5", 2995},
                                                 {"Overlay", 4000}};
    for (auto [queue, expected] : cases) {
        auto p = parse("Shader \"T\" {\nSubShader {\nTags { \"Queue\" = \"" + std::string(queue) +
                       "\" }\nPass {\n" + program() + "}\n}\n}\n");
        ASSERT_TRUE(p.effect);
        EXPECT_TRUE(p.problems.empty()) << queue;
        EXPECT_EQ(p.effect->subShaders.at(0).queue, expected) << queue;
    }
    auto bad = parse("Shader \"T\" {\nSubShader {\nTags { \"Queue\" = \"geometry\" }\nPass {\n" +
                     program() + "}\n}\n}\n");
    ASSERT_EQ(withCode(bad.problems, DiagnosticCode::EffectBadTag).size(), 1u);  // case matters
    EXPECT_EQ(withCode(bad.problems, DiagnosticCode::EffectBadTag)[0]->where.line, 3);
    EXPECT_EQ(withCode(bad.problems, DiagnosticCode::EffectBadTag)[0]->where.column, 18);
}

TEST(EffectParser, MinimalFileWithBracesOnTheirOwnLines) {
    std::vector<Diagnostic> problems;
    auto fx = loadEffectFile(kCorpus + "/valid/minimal.shader", problems);
    ASSERT_TRUE(fx);
    EXPECT_TRUE(problems.empty()) << problems.front().format();
    EXPECT_EQ(fx->fallback, "Loom/Error");  // the trailing `, 0` is accepted
    EXPECT_TRUE(fx->properties.empty());
    ASSERT_EQ(fx->subShaders.at(0).passes.size(), 1u);
    EXPECT_TRUE(fx->subShaders[0].passes[0].keywordSets.empty());
}

// [SECTION] Keywords
TEST(EffectParser, KeywordSetsKeepOrderAndStages) {
    std::vector<Diagnostic> problems;
    auto fx = loadEffectFile(kCorpus + "/valid/glossy.shader", problems);
    ASSERT_TRUE(fx);
    const std::vector<KeywordSet>& sets = fx->subShaders[0].passes[1].keywordSets;
    ASSERT_EQ(sets.size(), 4u);
    EXPECT_EQ(sets[0].keywords, (std::vector<std::string>{"POINT", "SPOT", "DIRECTIONAL"}));
    EXPECT_EQ(sets[0].stages, kBothStages);
    EXPECT_EQ(sets[0].where.line, 43);
    EXPECT_EQ(sets[1].keywords, (std::vector<std::string>{"SHADOW", "NOSHADOW"}));
    EXPECT_EQ(sets[1].stages, kFragmentStage);
    EXPECT_EQ(sets[2].keywords, (std::vector<std::string>{"_", "HDR"}));
    // The included file's set comes where its #include is, and names that file.
    EXPECT_EQ(sets[3].keywords, (std::vector<std::string>{"_", "SKINNED"}));
    EXPECT_EQ(sets[3].stages, kVertexStage);
    EXPECT_EQ(fs::path(sets[3].where.file).filename(), "corpus_lighting.glsl");
    EXPECT_EQ(sets[3].where.line, 2);
}

TEST(EffectParser, UnderscoresAloneMeanNoKeyword) {
    auto p = parse(shaderWithPass("",
                                  "#pragma multi_compile __ A // trailing comment\n"
                                  "#pragma multi_compile_vertex ___ B\n"));
    ASSERT_TRUE(p.effect);
    EXPECT_TRUE(p.problems.empty()) << p.problems.front().format();
    const auto& sets = p.effect->subShaders[0].passes[0].keywordSets;
    ASSERT_EQ(sets.size(), 2u);
    EXPECT_EQ(sets[0].keywords, (std::vector<std::string>{"_", "A"}));
    EXPECT_EQ(sets[1].keywords, (std::vector<std::string>{"_", "B"}));
}

TEST(EffectParser, KeywordDeclaredTwiceInAPassIsReportedAtTheSecond) {
    auto p = parse(shaderWithPass("", "#pragma multi_compile A B\n#pragma multi_compile C A\n"));
    auto dups = withCode(p.problems, DiagnosticCode::EffectDuplicateKeyword);
    ASSERT_EQ(dups.size(), 1u);
    EXPECT_EQ(dups[0]->where.line, 6);
    EXPECT_EQ(dups[0]->where.column, 25);
    // Another pass may use the same keyword.
    auto two =
        parse("Shader \"T\" {\nSubShader {\nPass {\n" + program("#pragma multi_compile A B\n") +
              "}\nPass {\n" + program("#pragma multi_compile A B\n") + "}\n}\n}\n");
    EXPECT_TRUE(two.problems.empty()) << two.problems.front().format();
}

TEST(EffectParser, BadKeywordsAndPragmasPointAtTheWord) {
    auto p = parse(shaderWithPass("",
                                  "#pragma multi_compile 3D OK\n#pragma multi_compile\n"
                                  "#pragma multi_compile_vertex VERTEX\n"));
    auto bad = withCode(p.problems, DiagnosticCode::EffectBadKeyword);
    ASSERT_EQ(bad.size(), 2u);
    EXPECT_EQ(bad[0]->where.line, 5);
    EXPECT_EQ(bad[0]->where.column, 23);
    EXPECT_EQ(bad[1]->where.line, 7);
    auto pragma = withCode(p.problems, DiagnosticCode::EffectBadPragma);
    ASSERT_EQ(pragma.size(), 1u);
    EXPECT_EQ(pragma[0]->where.line, 6);
    EXPECT_EQ(pragma[0]->where.column, 9);
    ASSERT_TRUE(p.effect);  // the good keyword is still read
    EXPECT_EQ(p.effect->subShaders[0].passes[0].keywordSets.at(0).keywords,
              (std::vector<std::string>{"OK"}));
}

TEST(EffectParser, MoreThan65536VariantsInAPassIsAnError) {
    std::string sixteen;
    for (int i = 0; i < 16; ++i) sixteen += "#pragma multi_compile _ K" + std::to_string(i) + "\n";
    EXPECT_TRUE(parse(shaderWithPass("", sixteen)).problems.empty());  // exactly 65536
    auto p = parse(shaderWithPass("", sixteen + "#pragma multi_compile _ K16\n"));
    auto many = withCode(p.problems, DiagnosticCode::EffectTooManyVariants);
    ASSERT_EQ(many.size(), 1u);
    EXPECT_EQ(many[0]->where.line, 5 + 16);
}

// [SECTION] Programs, includes and #line
TEST(EffectParser, ProgramStartsWithLineDirectiveOfItsFirstLine) {
    auto p = parse(shaderWithPass("Cull Back\n"));
    ASSERT_TRUE(p.effect);
    const ProgramSource& program = p.effect->subShaders[0].passes[0].program;
    EXPECT_EQ(program.glsl.rfind("#line 6 0\n", 0), 0u) << program.glsl;
    EXPECT_EQ(program.where.line, 5);  // the GLSLPROGRAM line
    ASSERT_EQ(program.files.size(), 1u);
    EXPECT_EQ(program.files[0], "test.shader");
    EXPECT_EQ(originOf(program.glsl, "#ifdef FRAGMENT").line, 9);
    EXPECT_EQ(program.glsl.find("GLSLPROGRAM"), std::string::npos);
    EXPECT_EQ(program.glsl.find("ENDGLSL"), std::string::npos);
}

TEST(EffectParser, PragmaLinesAreBlankedSoLinesStayInPlace) {
    auto p = parse(shaderWithPass("", "#pragma multi_compile A B\n#pragma optimize(off)\n"));
    ASSERT_TRUE(p.effect);
    const std::string& glsl = p.effect->subShaders[0].passes[0].program.glsl;
    EXPECT_EQ(glsl.find("multi_compile"), std::string::npos);
    EXPECT_NE(glsl.find("#pragma optimize(off)"), std::string::npos);  // others are kept
    EXPECT_EQ(originOf(glsl, "#pragma optimize").line, 6);
    EXPECT_EQ(originOf(glsl, "#ifdef VERTEX").line, 7);
}

TEST(EffectParser, IncludesExpandWithLineDirectivesBackToEachFile) {
    auto includes =
        mapResolver({{"Lib.glsl", "float lib1;\n#include \"Inner.glsl\"\nfloat lib3;\n"},
                     {"Inner.glsl", "float inner1;\nfloat inner2;"}});
    auto p =
        parse(shaderWithPass("", "#include \"Lib.glsl\"\nfloat after;\n#include \"Inner.glsl\"\n"),
              includes);
    ASSERT_TRUE(p.effect);
    EXPECT_TRUE(p.problems.empty()) << p.problems.front().format();
    const ProgramSource& program = p.effect->subShaders[0].passes[0].program;
    EXPECT_EQ(program.files, (std::vector<std::string>{"test.shader", "Lib.glsl", "Inner.glsl"}));
    EXPECT_EQ(program.glsl.find("#include"), std::string::npos);
    EXPECT_EQ(originOf(program.glsl, "lib1").file, 1);
    EXPECT_EQ(originOf(program.glsl, "lib1").line, 1);
    EXPECT_EQ(originOf(program.glsl, "inner2").file, 2);
    EXPECT_EQ(originOf(program.glsl, "inner2").line, 2);
    EXPECT_EQ(originOf(program.glsl, "lib3").file, 1);
    EXPECT_EQ(originOf(program.glsl, "lib3").line, 3);
    EXPECT_EQ(originOf(program.glsl, "after").file, 0);
    EXPECT_EQ(originOf(program.glsl, "after").line, 6);
    EXPECT_EQ(originOf(program.glsl, "#ifdef VERTEX").file, 0);
    EXPECT_EQ(originOf(program.glsl, "#ifdef VERTEX").line, 8);
}

TEST(EffectParser, StagesMayComeFromAnIncludedFile) {
    auto includes =
        mapResolver({{"Stages.glsl", "#ifdef VERTEX\n#endif\n#if defined(FRAGMENT)\n#endif\n"}});
    auto p = parse(
        "Shader \"T\" {\nSubShader {\nPass {\nGLSLPROGRAM\n#include \"Stages.glsl\"\n"
        "ENDGLSL\n}\n}\n}\n",
        includes);
    EXPECT_TRUE(p.problems.empty()) << p.problems.front().format();
}

TEST(EffectParser, MissingIncludePointsAtTheIncludeLine) {
    auto p = parse(shaderWithPass("", "  #include \"Nope.glsl\"\n"));
    auto missing = withCode(p.problems, DiagnosticCode::EffectIncludeNotFound);
    ASSERT_EQ(missing.size(), 1u);
    EXPECT_EQ(missing[0]->where.file, "test.shader");
    EXPECT_EQ(missing[0]->where.line, 5);
    EXPECT_EQ(missing[0]->where.column, 12);
    EXPECT_EQ(missing[0]->sourceLine, "  #include \"Nope.glsl\"");
    ASSERT_TRUE(p.effect);
    EXPECT_EQ(originOf(p.effect->subShaders[0].passes[0].program.glsl, "#ifdef VERTEX").line, 6);
}

TEST(EffectParser, IncludeCycleIsReportedAndNotFollowed) {
    auto includes = mapResolver(
        {{"A.glsl", "#include \"B.glsl\"\n"}, {"B.glsl", "float b;\n#include \"A.glsl\"\n"}});
    auto p = parse(shaderWithPass("", "#include \"A.glsl\"\n"), includes);
    auto cycles = withCode(p.problems, DiagnosticCode::EffectIncludeCycle);
    ASSERT_EQ(cycles.size(), 1u);
    EXPECT_EQ(cycles[0]->where.file, "B.glsl");
    EXPECT_EQ(cycles[0]->where.line, 2);
    auto self = parse(shaderWithPass("", "#include \"S.glsl\"\n"),
                      mapResolver({{"S.glsl", "#include \"S.glsl\"\n"}}));
    EXPECT_EQ(withCode(self.problems, DiagnosticCode::EffectIncludeCycle).size(), 1u);
}

TEST(EffectParser, CommentedOutIncludeIsNotExpanded) {
    auto p =
        parse(shaderWithPass("", "/*\n#include \"Nope.glsl\"\n*/\n// #include \"Nope.glsl\"\n"));
    EXPECT_TRUE(p.problems.empty()) << p.problems.front().format();
}

TEST(EffectParser, MissingStagesAreReportedAtGlslProgram) {
    auto p = parse(
        "Shader \"T\" {\nSubShader {\nPass {\n  GLSLPROGRAM\nvoid main() {}\nENDGLSL\n"
        "}\n}\n}\n");
    auto missing = withCode(p.problems, DiagnosticCode::EffectMissingStage);
    ASSERT_EQ(missing.size(), 2u);  // VERTEX and FRAGMENT
    EXPECT_EQ(missing[0]->where.line, 4);
    EXPECT_EQ(missing[0]->where.column, 3);
}

// [SECTION] Errors and recovery
TEST(EffectParser, UnclosedBlockIsReportedAtItsOpeningBrace) {
    auto p = parse("Shader \"T\" {\nSubShader {\nPass {\n" + program() + "Pass {\n" + program() +
                   "}\n}\n}\n");
    auto unclosed = withCode(p.problems, DiagnosticCode::EffectUnclosedBlock);
    ASSERT_EQ(unclosed.size(), 1u);
    EXPECT_EQ(unclosed[0]->where.line, 3);
    EXPECT_EQ(unclosed[0]->where.column, 6);
    ASSERT_TRUE(p.effect);
    EXPECT_EQ(p.effect->subShaders.at(0).passes.size(), 2u);  // both passes are still read
    EXPECT_EQ(errorCodeSet(p.problems), std::set<std::string>{"effect.unclosed_block"});
}

TEST(EffectParser, CollectsEveryErrorAndKeepsReading) {
    auto p = parse(R"fx(Shader "T" {
    Properties {
        _A ("A", Float) = oops
        _B ("B", Float) = 2
        _C ("C", Colour) = (1, 1, 1)
        _D ("D", Color) = (1, 1, 1)
    }
    SubShader {
        Pass {
            Cull Sideways
            ZTest Maybe
            ZWrite Off
)fx" + program() + R"fx(        }
    }
})fx");
    ASSERT_TRUE(p.effect);
    std::vector<std::pair<int, int>> positions;
    for (const Diagnostic& d : p.problems) positions.push_back({d.where.line, d.where.column});
    EXPECT_EQ(positions, (std::vector<std::pair<int, int>>{{3, 27}, {5, 18}, {10, 18}, {11, 19}}));
    EXPECT_TRUE(p.effect->findProperty("_B"));  // lines after an error are still read
    EXPECT_TRUE(p.effect->findProperty("_D"));
    EXPECT_FALSE(p.effect->findProperty("_A"));
    EXPECT_EQ(p.effect->subShaders.at(0).passes.at(0).state.zWrite, false);
}

TEST(EffectParser, StatesAndTagsNeedKnownValues) {
    const std::pair<const char*, DiagnosticCode> cases[] = {
        {"Cull Sideways", DiagnosticCode::EffectBadStateValue},
        {"Blend One Banana", DiagnosticCode::EffectBadStateValue},
        {"Blend One", DiagnosticCode::EffectBadStateValue},
        {"ZTest Maybe", DiagnosticCode::EffectBadStateValue},
        {"ColorMask RR", DiagnosticCode::EffectBadStateValue},
        {"Offset 1 2", DiagnosticCode::EffectBadStateValue},
        {"Culling Off", DiagnosticCode::EffectUnknownState},
        {"Pas { }", DiagnosticCode::EffectUnknownBlock},
        {"Tags { \"LightMode\" = \"Forward\" }", DiagnosticCode::EffectBadTag},
        {"Tags { \"Queue\" = \"Geometry+\" }", DiagnosticCode::EffectBadTag},
        {"Tags { Queue = \"Geometry\" }", DiagnosticCode::EffectSyntax},
        {"Name BASE", DiagnosticCode::EffectSyntax},
    };
    for (auto [line, code] : cases) {
        auto p = parse(shaderWithPass(std::string(line) + "\n"));
        ASSERT_TRUE(p.effect) << line;
        EXPECT_EQ(errorCodeSet(p.problems), std::set<std::string>{std::string(codeName(code))})
            << line;
        ASSERT_FALSE(p.problems.empty()) << line;
        EXPECT_EQ(p.problems[0].where.line, 4) << line;
    }
}

TEST(EffectParser, LightModeValuesCompareCaseInsensitively) {
    auto p = parse(shaderWithPass("Tags { \"LightMode\" = \"lIGHT\" }\n"));
    ASSERT_TRUE(p.effect);
    EXPECT_TRUE(p.problems.empty());
    EXPECT_EQ(p.effect->subShaders[0].passes[0].lightMode, LightMode::Light);
    EXPECT_EQ(p.effect->subShaders[0].passes[0].tags.at("LightMode"), "lIGHT");  // as written
}

TEST(EffectParser, PropertyLinesNeedTheirParts) {
    const std::pair<const char*, DiagnosticCode> cases[] = {
        {"_C (\"C\", Color) = (1, 1)", DiagnosticCode::EffectBadPropertyDefault},
        {"_C (\"C\", Color) = (1, 1, 1, 1, 1)", DiagnosticCode::EffectBadPropertyDefault},
        {"_V (\"V\", Vector) = (1)", DiagnosticCode::EffectBadPropertyDefault},
        {"_F (\"F\", Float) = \"one\"", DiagnosticCode::EffectBadPropertyDefault},
        {"_T (\"T\", 2D) = \"red\"", DiagnosticCode::EffectBadPropertyDefault},
        {"_T (\"T\", 2D) = 1", DiagnosticCode::EffectBadPropertyDefault},
        {"_R (\"R\", Range(1, 0)) = 0.5", DiagnosticCode::EffectBadPropertyType},
        {"_X (\"X\", Texture) = \"white\"", DiagnosticCode::EffectBadPropertyType},
        {"_F (\"F\", Float)", DiagnosticCode::EffectBadProperty},
        {"_F \"F\", Float) = 1", DiagnosticCode::EffectBadProperty},
        {"_F (F, Float) = 1", DiagnosticCode::EffectBadProperty},
        {"_F (\"F\", Float) = 1 2", DiagnosticCode::EffectBadProperty},
        {"2F (\"F\", Float) = 1", DiagnosticCode::EffectBadProperty},
    };
    for (auto [line, code] : cases) {
        auto p = parse("Shader \"T\" {\nProperties {\n" + std::string(line) +
                       "\n}\nSubShader {\nPass {\n" + program() + "}\n}\n}\n");
        ASSERT_TRUE(p.effect) << line;
        EXPECT_EQ(errorCodeSet(p.problems), std::set<std::string>{std::string(codeName(code))})
            << line;
        ASSERT_FALSE(p.problems.empty()) << line;
        EXPECT_EQ(p.problems[0].where.line, 3) << line;
        EXPECT_TRUE(p.effect->properties.empty()) << line;
    }
}

TEST(EffectParser, DuplicatePropertyKeepsTheFirst) {
    auto p = parse(
        "Shader \"T\" {\nProperties {\n_A (\"A\", Float) = 1\n_A (\"A2\", Float) = 2\n}\n"
        "SubShader {\nPass {\n" +
        program() + "}\n}\n}\n");
    auto dups = withCode(p.problems, DiagnosticCode::EffectDuplicateProperty);
    ASSERT_EQ(dups.size(), 1u);
    EXPECT_EQ(dups[0]->where.line, 4);
    EXPECT_EQ(dups[0]->where.column, 1);
    ASSERT_EQ(p.effect->properties.size(), 1u);
    EXPECT_FLOAT_EQ(p.effect->properties[0].value.x, 1.0f);
}

TEST(EffectParser, ReturnsAnEffectOnceTheHeaderIsRead) {
    auto noSub = parse("Shader \"Only/Header\" {\n}\n");
    ASSERT_TRUE(noSub.effect);
    EXPECT_EQ(noSub.effect->name, "Only/Header");
    EXPECT_EQ(errorCodeSet(noSub.problems), std::set<std::string>{"effect.no_subshader"});
    EXPECT_EQ(noSub.problems[0].where.line, 1);

    auto noName = parse("Shader {\n}\n");
    ASSERT_TRUE(noName.effect);
    EXPECT_TRUE(withCode(noName.problems, DiagnosticCode::EffectMissingName).size() == 1);

    for (const char* text : {"", "   \n// only a comment\n", "Material \"X\" {}", "Shader \"X\""}) {
        auto p = parse(text);
        EXPECT_FALSE(p.effect) << text;
        EXPECT_EQ(errorCodeSet(p.problems), std::set<std::string>{"effect.syntax"}) << text;
        EXPECT_GT(p.problems.at(0).where.line, 0) << text;
    }
}

TEST(EffectParser, UnclosedProgramIsOneError) {
    auto p = parse("Shader \"T\" {\nSubShader {\nPass {\n    GLSLPROGRAM\n#ifdef VERTEX\n");
    ASSERT_TRUE(p.effect);
    EXPECT_EQ(errorCodeSet(p.problems), std::set<std::string>{"effect.unclosed_program"});
    EXPECT_EQ(p.problems.at(0).where.line, 4);
    EXPECT_EQ(p.problems.at(0).where.column, 5);
}

// [SECTION] Corpus
std::vector<CorpusEntry> readExpected() {
    return test::corpusEntries(kCorpus);
}

TEST(EffectCorpus, EveryBrokenFileYieldsExactlyItsListedCodes) {
    std::vector<CorpusEntry> entries = readExpected();
    ASSERT_GE(entries.size(), 25u);
    for (const CorpusEntry& e : entries) {
        ASSERT_FALSE(e.codes.empty()) << e.file;
        std::vector<Diagnostic> problems;
        loadEffectFile(kCorpus + "/" + e.file, problems);
        EXPECT_EQ(errorCodeSet(problems), e.codes) << e.file;
        for (const Diagnostic& d : problems) {
            EXPECT_GT(d.where.line, 0) << e.file << ": " << d.format();
            EXPECT_GT(d.where.column, 0) << e.file << ": " << d.format();
        }
    }
}

TEST(EffectCorpus, EveryFileInTheCorpusIsListed) {
    std::set<std::string> listed;
    for (const CorpusEntry& e : readExpected()) {
        EXPECT_TRUE(listed.insert(e.file).second) << e.file << " is listed twice";
        EXPECT_TRUE(fs::is_regular_file(kCorpus + "/" + e.file)) << e.file << " does not exist";
    }
    for (const fs::directory_entry& f : fs::directory_iterator(kCorpus)) {
        std::string name = f.path().filename().string();
        if (!f.is_regular_file() || name == "expected.txt" || f.path().extension() == ".glsl")
            continue;  // .glsl files are included by the listed ones
        EXPECT_TRUE(listed.count(name)) << name << " is missing from expected.txt";
    }
}

TEST(EffectCorpus, ValidFilesHaveNoProblems) {
    for (const fs::directory_entry& f : fs::directory_iterator(kCorpus + "/valid")) {
        if (f.path().extension() != ".shader") continue;
        std::vector<Diagnostic> problems;
        EXPECT_TRUE(loadEffectFile(f.path().string(), problems)) << f.path();
        EXPECT_TRUE(problems.empty()) << problems.front().format();
    }
}

// [SECTION] Robustness
std::vector<std::string> validTexts() {
    std::vector<std::string> texts;
    for (const char* name : {"glossy.shader", "all_states.shader", "minimal.shader"})
        texts.push_back(readText(kCorpus + "/valid/" + name));
    return texts;
}

const IncludeResolver& robustnessIncludes() {
    static const IncludeResolver includes =
        mapResolver({{"corpus_lighting.glsl", readText(kCorpus + "/valid/corpus_lighting.glsl")}});
    return includes;
}

// Every diagnostic points into the text it was made from (or nowhere).
void expectSanePositions(const std::string& text, const std::vector<Diagnostic>& problems) {
    for (const Diagnostic& d : problems) {
        if (d.where.file != "test.shader") continue;  // an included file
        EXPECT_GE(d.where.line, 1);
        EXPECT_LE(d.where.line, lineCount(text));
        EXPECT_GE(d.where.column, 1);
    }
}

TEST(EffectRobustness, EveryTruncationIsReadWithoutCrashingAndRejected) {
    for (const std::string& text : validTexts()) {
        size_t lastBrace = text.rfind('}');
        for (size_t n = 0; n < text.size(); ++n) {
            std::string prefix = text.substr(0, n);
            auto p = parse(prefix, robustnessIncludes());
            expectSanePositions(prefix, p.problems);
            if (n <= lastBrace) {
                ASSERT_TRUE(hasErrors(p.problems)) << "prefix of " << n;
            }
        }
    }
}

TEST(EffectRobustness, RandomByteMutationsNeverCrash) {
    std::mt19937 random(20240601);
    std::vector<std::string> texts = validTexts();
    for (int i = 0; i < 2000; ++i) {
        std::string text = texts[size_t(i) % texts.size()];
        int edits = 1 + int(random() % 8);
        for (int e = 0; e < edits && !text.empty(); ++e) {
            size_t at = random() % text.size();
            char byte = char(random() % 256);
            switch (random() % 4) {
                case 0: text[at] = byte; break;
                case 1: text.insert(text.begin() + long(at), byte); break;
                case 2: text.erase(at, 1 + random() % 16); break;
                default: text.insert(at, text.substr(random() % text.size(), random() % 64));
            }
        }
        auto p = parse(text, robustnessIncludes());
        expectSanePositions(text, p.problems);
    }
}

TEST(EffectRobustness, DeepNestingIsReportedNotRecursedInto) {
    const std::string header = "Shader \"Deep\" {\n";
    for (const char* opener : {"{", "Foo {", "Category {", "SubShader { Pass {", "Tags {"}) {
        std::string text = header;
        for (int i = 0; i < 20000; ++i) text += std::string(opener) + "\n";
        auto p = parse(text);
        ASSERT_TRUE(p.effect) << opener;
        EXPECT_TRUE(hasErrors(p.problems)) << opener;
        EXPECT_LE(p.problems.size(), 101u) << opener;  // capped, not one per line
    }
    std::string braces = header + std::string(100000, '{') + std::string(100000, '}') + "\n}\n";
    auto p = parse(braces);
    ASSERT_TRUE(p.effect);
    auto syntax = withCode(p.problems, DiagnosticCode::EffectSyntax);
    ASSERT_FALSE(syntax.empty());
    EXPECT_EQ(syntax.back()->where.line, 2);  // the nesting limit, on the line of braces
}

TEST(EffectRobustness, GarbageBytesAreRejectedQuickly) {
    std::mt19937 random(7);
    for (int i = 0; i < 50; ++i) {
        std::string text = "Shader \"G\" {\n";
        for (int j = 0; j < 20000; ++j) text += char(random() % 256);
        auto p = parse(text);
        EXPECT_TRUE(hasErrors(p.problems));
        EXPECT_LE(p.problems.size(), 101u);
        expectSanePositions(text, p.problems);
    }
}

// [SECTION] Files and diagnostics
TEST(EffectFiles, MissingFileIsFileNotFound) {
    std::vector<Diagnostic> problems;
    EXPECT_FALSE(loadEffectFile(kCorpus + "/does_not_exist.shader", problems));
    EXPECT_EQ(errorCodeSet(problems), std::set<std::string>{"file.not_found"});
    EXPECT_EQ(problems.at(0).where.file, kCorpus + "/does_not_exist.shader");
}

TEST(EffectFiles, DirectoryIsFileUnreadable) {
    std::vector<Diagnostic> problems;
    EXPECT_FALSE(loadEffectFile(kCorpus + "/valid", problems));
    EXPECT_EQ(errorCodeSet(problems), std::set<std::string>{"file.unreadable"});
}

TEST(EffectFiles, IncludesAreFoundBesideTheIncludingFile) {
    std::vector<Diagnostic> problems;
    auto fx = loadEffectFile(kCorpus + "/valid/glossy.shader", problems);
    ASSERT_TRUE(fx);
    const ProgramSource& program = fx->subShaders[0].passes[0].program;
    ASSERT_EQ(program.files.size(), 2u);
    EXPECT_EQ(program.files[0], kCorpus + "/valid/glossy.shader");
    EXPECT_TRUE(fs::equivalent(program.files[1], kCorpus + "/valid/corpus_lighting.glsl"));
    EXPECT_EQ(originOf(program.glsl, "vec4 ambient()").file, 1);
    EXPECT_EQ(originOf(program.glsl, "vec4 ambient()").line, 3);
    EXPECT_EQ(originOf(program.glsl, "layout(location = 0)").line, 28);
}

TEST(EffectFiles, TheGlslLibraryIsEngineGlsl) {
    EXPECT_EQ(fs::path(glslLibraryDir()), fs::path(LOOM_SOURCE_DIR) / "engine" / "glsl");
    // Not in the library: found beside the including file.
    fs::path dir = fs::temp_directory_path() / "loom_effect_parser_test";
    fs::create_directories(dir);
    std::ofstream(dir / "lib.glsl") << "beside\n";
    auto found = defaultIncludeResolver()("lib.glsl", (dir / "x.shader").string());
    ASSERT_TRUE(found);
    EXPECT_EQ(found->text, "beside\n");
    EXPECT_FALSE(defaultIncludeResolver()("nope.glsl", (dir / "x.shader").string()));
    fs::remove_all(dir);
}

TEST(Diagnostic, FormatShowsFileLineColumnAndACaretUnderTheColumn) {
    auto p = parse(shaderWithPass("    Cull Sideways\n"));
    ASSERT_EQ(p.problems.size(), 1u);
    const Diagnostic& d = p.problems[0];
    std::string text = d.format();
    EXPECT_EQ(text.rfind("test.shader:4:10: error: ", 0), 0u) << text;
    EXPECT_NE(text.find("[effect.bad_state_value]"), std::string::npos);
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    ASSERT_EQ(lines.size(), 3u);
    EXPECT_EQ(lines[1], "        Cull Sideways");
    EXPECT_EQ(lines[2], std::string(4 + 9, ' ') + "^");  // under the S of Sideways
}

}  // namespace
}  // namespace loom
