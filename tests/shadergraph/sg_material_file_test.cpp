// Graph materials on disk: canonical saving (load then save gives the same bytes, one node
// per block), and loading broken or hostile files (tests/corpus/graphs): diagnostics by
// code, a partial graph, never a crash.
//
// LOOM_UPDATE_DOCS=1 rewrites tests/corpus/graphs/valid/parallax.mat from the code.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "sg_test_util.h"
#include "shadergraph/material_file.h"

using namespace loom::sg;
using loom::sg::test::Editor;
using loom::test::codeSet;
using loom::test::describe;
using loom::test::readText;
namespace fs = std::filesystem;

namespace {

const fs::path kSource = LOOM_SOURCE_DIR;
const fs::path kCorpus = kSource / "tests/corpus/graphs";

// The thesis's silver material (fig. 8.4) with a group, published properties, a hidden
// transform, a forced wire, window modes and a custom node: everything a file can hold.
Document silver() {
    Editor e;
    NodeId heightMap = e.add("Normal Map", kNoNode, {0, 0}),
           parallax = e.add("Parallax Offset", kNoNode, {200, 0}),
           normalMap = e.add("Normal Map", kNoNode, {400, 0}),
           texture = e.add("Texture 2D", kNoNode, {400, 200}),
           blinn = e.add("Blinn-Phong", kNoNode, {600, 100}),
           view = e.add("View Direction", kNoNode, {0, 400}),
           invert = e.add("Negate", kNoNode, {200, 400}),
           reflect = e.add("Reflect", kNoNode, {400, 400}),
           env = e.add("Cube Map", kNoNode, {600, 400}),
           scale = e.add("Color", kNoNode, {600, 550}),
           envScale = e.add("Multiply", kNoNode, {800, 450}),
           output = e.add("Output", kNoNode, {1000, 200}),
           custom = e.add("Custom GLSL", kNoNode, {800, 650});
    EXPECT_TRUE(e.set(view, "Space", std::string("object")).applied);
    e.wire(heightMap, "Alpha", parallax, "Height");
    e.wire(parallax, "Parallax UV", normalMap, "UV");
    e.wire(parallax, "Parallax UV", texture, "UV");
    e.wire(texture, "Color", blinn, "Diffuse");
    e.wire(texture, "Alpha", blinn, "Gloss");
    e.wire(normalMap, "Normal", blinn, "Normal");
    e.wire(normalMap, "Normal", reflect, "Normal");
    e.wire(view, "Direction", invert, "In");
    NodeId toTangent = e.wire(invert, "Out", reflect, "In").created.at(0);
    e.wire(reflect, "Out", env, "Direction");
    e.wire(env, "Color", envScale, "A");
    e.wire(scale, "Out", envScale, "B");
    e.wire(envScale, "Out", output, "Emission");
    e.wire(blinn, "Color", output, "Color");
    EXPECT_TRUE(e.set(custom, "Outputs", std::string("Out: float")).applied);
    EXPECT_TRUE(e.set(custom, "Code", std::string("{Out} = 0.5 + 0.5 * sin($time);")).applied);
    EXPECT_TRUE(e.set(output, "Cull", std::string("off")).applied);
    EXPECT_TRUE(e.apply(op::Publish{{scale, "Color"}, "Env Scale", {}}).applied);
    EXPECT_TRUE(e.apply(op::Publish{{parallax, "Scale"}, "Parallax", Range{0, 0.06}}).applied);
    EXPECT_TRUE(
        e.apply(op::SetValue{{heightMap, "Texture"}, std::string("../textures/stone-normal.png")})
            .applied);
    EXPECT_TRUE(
        e.apply(op::SetValue{{normalMap, "Texture"}, std::string("../textures/stone-normal.png")})
            .applied);
    EXPECT_TRUE(
        e.apply(op::SetValue{{texture, "Texture"}, std::string("../textures/stone.png")}).applied);
    EXPECT_TRUE(e.apply(op::SetValue{{env, "Cube"}, std::string("../textures/sky.png")}).applied);
    EXPECT_TRUE(e.apply(op::Publish{{texture, "Texture"}, "Base (RGB) Gloss (A)", {}}).applied);
    NodeId glossy = e.apply(op::Group{{texture, blinn}, "Glossy"}).created.at(0);
    EXPECT_TRUE(e.apply(op::SetLayout{toTangent, {{300, 420}, WindowMode::Normal, true}}).applied);
    EXPECT_TRUE(e.apply(op::SetLayout{glossy, {{600, 150}, WindowMode::Maximized, false}}).applied);
    EXPECT_TRUE(e.apply(op::SetLayout{custom, {{800, 650}, WindowMode::Minimized, false}}).applied);
    NodeId fresnel = e.add("Fresnel", kNoNode, {800, 800});
    NodeId normal = e.add("Normal Map", kNoNode, {600, 800});
    e.connect(normal, "Normal", fresnel, "Normal", true);  // forced: tangent into world
    return e.doc;
}

MaterialAsset silverAsset() {
    MaterialAsset asset;
    asset.document = silver();
    asset.properties = {{"_EnvScale", {0.5, 0.5, 0.5}}, {"_Parallax", 0.02}};
    asset.keywords = {{"SHADOW", true}};
    return asset;
}

LoadOptions corpusOptions(const fs::path& file) {
    LoadOptions options;
    options.file = file;
    options.projectRoot = kCorpus;
    return options;
}

// [SECTION] Saving
TEST(MaterialFile, SaveThenLoadGivesTheSameDocumentAndBytes) {
    MaterialAsset asset = silverAsset();
    std::string text = saveMaterial(asset);
    Diagnostics problems;
    MaterialAsset loaded = parseMaterial(text, test::library(), {}, problems);
    EXPECT_TRUE(problems.empty()) << describe(problems);
    EXPECT_EQ(loaded.document, asset.document);
    EXPECT_EQ(loaded.properties, asset.properties);
    EXPECT_EQ(loaded.keywords, asset.keywords);
    EXPECT_EQ(saveMaterial(loaded), text);
}

TEST(MaterialFile, TheCheckedInValidFileIsWhatTheCodeSaves) {
    fs::path file = kCorpus / "valid/parallax.mat";
    std::string text = saveMaterial(silverAsset());
    if (std::getenv("LOOM_UPDATE_DOCS")) std::ofstream(file, std::ios::binary) << text;
    EXPECT_EQ(readText(file), text) << "run with LOOM_UPDATE_DOCS=1 to regenerate " << file;
}

TEST(MaterialFile, EveryValidFileLoadsCleanAndSavesToTheSameBytes) {
    int files = 0;
    for (const auto& entry : fs::directory_iterator(kCorpus / "valid")) {
        Diagnostics problems;
        MaterialAsset asset =
            loadMaterial(entry.path(), test::library(), corpusOptions(entry.path()), problems);
        EXPECT_TRUE(problems.empty()) << entry.path() << "\n" << describe(problems);
        EXPECT_EQ(saveMaterial(asset), readText(entry.path())) << entry.path();
        ++files;
    }
    EXPECT_GE(files, 1);
}

// The graph materials the content ships (content/materials/*.mat with a "graph"; the others
// name an effect file) load without a problem and are saved exactly as they are on disk.
TEST(MaterialFile, EveryContentGraphMaterialLoadsCleanAndSavesToTheSameBytes) {
    int graphs = 0;
    bool silverHasGlossy = false;
    for (const auto& entry : fs::directory_iterator(kSource / "content/materials")) {
        if (entry.path().extension() != ".mat") continue;
        std::string text = readText(entry.path());
        if (text.find("\"graph\"") == std::string::npos) continue;
        LoadOptions options;
        options.file = entry.path();
        options.projectRoot = kSource;
        Diagnostics problems;
        MaterialAsset asset = loadMaterial(entry.path(), test::library(), options, problems);
        EXPECT_TRUE(problems.empty()) << entry.path() << "\n" << describe(problems);
        EXPECT_EQ(saveMaterial(asset), text) << entry.path();
        if (entry.path().filename() == "silver.mat") {
            for (const Node& node : asset.document.graph.nodes)
                silverHasGlossy |= node.isGroup() && node.name == "Glossy";
        }
        ++graphs;
    }
    EXPECT_GE(graphs, 8);
    EXPECT_TRUE(silverHasGlossy) << "content/materials/silver.mat needs the group \"Glossy\"";
}

TEST(MaterialFile, OneNodePerBlockSoAnEditIsASmallDiff) {
    MaterialAsset asset = silverAsset();
    std::string before = saveMaterial(asset);
    Editor e;
    e.doc = asset.document;
    NodeId scale = 10;
    ASSERT_EQ(e.node(scale).type, "Color");
    ASSERT_TRUE(
        e.apply(op::SetValue{{scale, "Color"}, std::vector<double>{0.25, 0.5, 0.75}}).applied);
    ASSERT_TRUE(e.apply(op::Move{scale, {610, 560}}).applied);
    asset.document = e.doc;
    std::string after = saveMaterial(asset);
    auto lines = [](const std::string& text) {
        std::vector<std::string> out;
        std::stringstream in(text);
        for (std::string line; std::getline(in, line);) out.push_back(line);
        return out;
    };
    auto a = lines(before), b = lines(after);
    ASSERT_EQ(a.size(), b.size());
    int changed = 0;
    for (size_t i = 0; i < a.size(); ++i) changed += a[i] != b[i];
    EXPECT_EQ(changed, 2);  // the value's line and the position's line
}

// The example in docs/shadergraph.md is a real file: it loads cleanly and is canonical.
TEST(MaterialFile, TheDocumentedExampleIsWhatLoomWrites) {
    std::string page = readText(kSource / "docs/shadergraph.md");
    size_t section = page.find("## The graph in a `.mat` file");
    ASSERT_NE(section, std::string::npos);
    size_t begin = page.find("```json\n", section) + 8;
    size_t end = page.find("```", begin);
    std::string example = page.substr(begin, end - begin);
    Diagnostics problems;
    MaterialAsset asset = parseMaterial(example, test::library(), {}, problems);
    EXPECT_TRUE(problems.empty()) << describe(problems);
    EXPECT_EQ(saveMaterial(asset), example);
    auto properties = materialProperties(asset.document.graph);
    ASSERT_EQ(properties.size(), 1u);
    EXPECT_EQ(properties[0].name, "_TintColor");
}

// A stage override is saved right after the settings, and only when there is one.
TEST(MaterialFile, AStageOverrideSavesAndLoadsToTheSameBytes) {
    Editor e;
    NodeId custom = e.add("Custom GLSL"), sin = e.add("Sin");
    ASSERT_TRUE(e.apply(op::SetStage{custom, Stage::Fragment}).applied);
    ASSERT_TRUE(e.apply(op::SetStage{sin, Stage::Vertex}).applied);
    MaterialAsset asset;
    asset.document = e.doc;
    std::string text = saveMaterial(asset);
    EXPECT_NE(text.find("\"stage\": \"fragment\""), std::string::npos) << text;
    EXPECT_LT(text.find("\"settings\""), text.find("\"stage\""));
    EXPECT_LT(text.find("\"stage\""), text.find("\"inputs\""));
    Diagnostics problems;
    MaterialAsset loaded = parseMaterial(text, test::library(), {}, problems);
    EXPECT_TRUE(problems.empty()) << describe(problems);
    EXPECT_EQ(loaded.document, asset.document);
    EXPECT_EQ(findNode(loaded.document.graph, sin)->stage, Stage::Vertex);
    EXPECT_EQ(saveMaterial(loaded), text);
    ASSERT_TRUE(e.apply(op::SetStage{sin, Stage::Either}).applied);
    ASSERT_TRUE(e.apply(op::SetStage{custom, Stage::Either}).applied);
    asset.document = e.doc;
    EXPECT_EQ(saveMaterial(asset).find("\"stage\""), std::string::npos);
}

TEST(MaterialFile, AnUnknownStageIsADiagnosticAndTheNodeKeepsEither) {
    std::string text = R"({"graph": {"version": 1, "nodes": [
        {"id": 1, "type": "Multiply", "stage": "sideways"}]}})";
    Diagnostics problems;
    MaterialAsset asset = parseMaterial(text, test::library(), {}, problems);
    ASSERT_EQ(problems.size(), 1u) << describe(problems);
    EXPECT_EQ(problems[0].code, Code::NodeBadStage);
    EXPECT_EQ(problems[0].node, 1);
    ASSERT_EQ(asset.document.graph.nodes.size(), 1u);
    EXPECT_EQ(asset.document.graph.nodes[0].stage, Stage::Either);
}

TEST(MaterialFile, SavingIsAtomic) {
    fs::path dir =
        fs::temp_directory_path() /
        ("loom_sg_save_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
    fs::create_directories(dir);
    fs::path file = dir / "silver.mat";
    Diagnostics problems;
    ASSERT_TRUE(saveMaterialFile(file, silverAsset(), problems)) << describe(problems);
    EXPECT_EQ(readText(file), saveMaterial(silverAsset()));
    EXPECT_FALSE(fs::exists(dir / "silver.mat.saving"));
    fs::remove_all(dir);
}

TEST(MaterialFile, FormatIsStable) {
    nlohmann::ordered_json value = {{"a", 1}, {"b", {1.5, 2.0}}, {"c", {{"d", {{"e", true}}}}}};
    EXPECT_EQ(formatJson(value),
              "{\n  \"a\": 1,\n  \"b\": [1.5, 2.0],\n  \"c\": {\"d\": {\"e\": true}}\n}\n");
    EXPECT_EQ(formatJson(nlohmann::ordered_json::array()), "[]\n");
    std::vector<double> wide(40, 0.125);  // too wide for one line: one number per line
    std::string text = formatJson(nlohmann::ordered_json(wide));
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 42);
}

// [SECTION] Broken and hostile files
using loom::test::CorpusEntry;

std::vector<CorpusEntry> corpus() {
    return loom::test::corpusEntries(kCorpus);
}

class Corpus : public ::testing::TestWithParam<CorpusEntry> {};

TEST_P(Corpus, LoadsWithTheExpectedDiagnosticsAndNoCrash) {
    const CorpusEntry& c = GetParam();
    fs::path file = kCorpus / c.file;
    ASSERT_TRUE(fs::exists(file)) << file;
    Diagnostics problems;
    MaterialAsset asset = loadMaterial(file, test::library(), corpusOptions(file), problems);
    EXPECT_EQ(codeSet(problems), c.codes) << describe(problems);
    for (const auto& d : problems) {
        Code code;
        EXPECT_TRUE(codeFromName(codeName(d.code), code));
        EXPECT_FALSE(d.message.empty());
    }
    // What was kept is a sound graph that saves and loads again.
    EXPECT_TRUE(invariantViolations(asset.document).empty());
    std::string saved = saveMaterial(asset);
    Diagnostics again;
    MaterialAsset reloaded = parseMaterial(saved, test::library(), {}, again);
    EXPECT_EQ(reloaded.document, asset.document) << describe(again);
}

INSTANTIATE_TEST_SUITE_P(Graphs, Corpus, ::testing::ValuesIn(corpus()), [](const auto& testInfo) {
    std::string name = testInfo.param.file.substr(0, testInfo.param.file.find('.'));
    for (char& ch : name) {
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
    }
    return name;
});

TEST(CorpusFiles, EveryFileIsListedAndThereAreAtLeast30) {
    std::set<std::string> listed;
    for (const auto& c : corpus()) listed.insert(c.file);
    int files = 0;
    for (const auto& entry : fs::directory_iterator(kCorpus)) {
        if (!entry.is_regular_file() || entry.path().filename() == "expected.txt") continue;
        ++files;
        EXPECT_TRUE(listed.count(entry.path().filename().string()))
            << entry.path() << " is not in expected.txt";
    }
    EXPECT_GE(files, 30);
}

TEST(HostileFiles, TooLargeIsRefusedBeforeParsing) {
    LoadOptions options;
    options.limits.maxBytes = 1000;
    Diagnostics problems;
    parseMaterial(std::string(2000, ' '), test::library(), options, problems);
    EXPECT_EQ(codeSet(problems), (std::set<std::string>{"file.too_large"}));
}

TEST(HostileFiles, AMissingFileIsADiagnostic) {
    Diagnostics problems;
    loadMaterial(kCorpus / "no-such-file.mat", test::library(), {}, problems);
    EXPECT_EQ(codeSet(problems), (std::set<std::string>{"file.not_found"}));
}

TEST(HostileFiles, PathsInsideTheProjectAreFine) {
    Diagnostics problems;
    std::string text = R"({"graph": {"version": 1, "nodes": [
        {"id": 1, "type": "Texture 2D",
         "inputs": {"Texture": {"value": "valid/../textures/a.png"}}}]}})";
    LoadOptions options = corpusOptions(kCorpus / "x.mat");
    MaterialAsset asset = parseMaterial(text, test::library(), options, problems);
    EXPECT_TRUE(problems.empty()) << describe(problems);
    EXPECT_EQ(findNode(asset.document.graph, 1)->findSlot("Texture")->value,
              Value(std::string("valid/../textures/a.png")));
}

TEST(HostileFiles, APartialGraphKeepsWhatIsSound) {
    Diagnostics problems;
    MaterialAsset asset = loadMaterial(kCorpus / "unknown_node_type.mat", test::library(),
                                       corpusOptions(kCorpus / "unknown_node_type.mat"), problems);
    ASSERT_EQ(asset.document.graph.nodes.size(), 1u);
    EXPECT_EQ(asset.document.graph.nodes[0].type, "Output");
    EXPECT_FALSE(asset.document.graph.nodes[0].findSlot("Color")->connection);
}

}  // namespace
