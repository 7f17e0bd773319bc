// glTF validation in the Khronos validator's classes (engine/scene/src/gltf/gltf_validate*.cpp)
// through `loom check` (checkFile): the corpus of files the Khronos validator rejects
// (tests/corpus/gltf-invalid), the validator-clean ones, the content scenes, and small
// documents for the rules the corpus does not pin down (severity, what the loader reports,
// that the loader and the validator agree on which accessors can be read).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "engine/assets.h"
#include "engine/check.h"
#include "engine/scene.h"
#include "plugin/graph_materials.h"
#include "test_files.h"

// The content has graph materials: load them as `loom` does.
static const bool kGraphMaterials = (loom::plugin::registerGraphMaterials(), true);

namespace fs = std::filesystem;
using Json = nlohmann::json;
using namespace loom;
using loom::test::codeMultiset;
using loom::test::codeSet;
using loom::test::describe;

namespace {

// [SECTION] Helpers
const fs::path kCorpus = fs::path(LOOM_TEST_DIR) / "corpus" / "gltf-invalid";

// What `loom check FILE` prints.
std::vector<Diagnostic> load(const fs::path& file) {
    return checkFile(file.string());
}

using loom::test::gltfFiles;

// The problems `code` gave, with their severities.
std::vector<Severity> severities(const std::vector<Diagnostic>& problems, DiagnosticCode code) {
    std::vector<Severity> out;
    for (const auto& d : problems)
        if (d.code == code) out.push_back(d.severity);
    return out;
}

// The corpus's lit triangle (make.py), to break in one way per test.
Json triangle() {
    std::ifstream in(kCorpus / "valid" / "triangle_lit.gltf");
    return Json::parse(in);
}

std::vector<Diagnostic> loadJson(const Json& document, const std::string& name = "doc.gltf") {
    fs::path path = loom::test::testDir() / name;
    std::ofstream(path) << document.dump(1);
    return load(path);
}

}  // namespace

// [SECTION] The corpus
TEST(GltfInvalidCorpus, EveryFileGivesExactlyItsListedCodes) {
    loom::test::expectListedCodes(kCorpus, 30, load);
}

TEST(GltfInvalidCorpus, EveryFileIsListed) {
    loom::test::expectListed(kCorpus, gltfFiles(kCorpus));
}

// The done-when bar of issue 12: at least 90 % of the files the Khronos validator rejects
// give an error or a warning. All of them do.
TEST(GltfInvalidCorpus, EveryFileIsFlagged) {
    auto files = gltfFiles(kCorpus);
    ASSERT_GE(files.size(), 30u);
    size_t flagged = 0;
    for (const fs::path& file : files) {
        auto problems = load(file);
        bool any = std::any_of(problems.begin(), problems.end(),
                               [](const Diagnostic& d) { return d.severity != Severity::Note; });
        flagged += any;
        EXPECT_TRUE(any) << file << " passes without an error or warning";
    }
    EXPECT_GE(double(flagged) / double(files.size()), 0.9);
}

TEST(GltfInvalidCorpus, ValidatorCleanFilesHaveNoProblems) {
    auto files = gltfFiles(kCorpus / "valid");
    ASSERT_GE(files.size(), 5u);
    for (const fs::path& file : files) {
        auto problems = load(file);
        EXPECT_TRUE(problems.empty()) << file << ":\n" << describe(problems);
    }
}

TEST(GltfInvalidCorpus, ContentScenesHaveNoErrors) {
    auto files = gltfFiles(fs::path(LOOM_SOURCE_DIR) / "content" / "scenes");
    ASSERT_FALSE(files.empty());
    for (const fs::path& file : files) {
        auto problems = load(file);
        EXPECT_FALSE(hasErrors(problems)) << file << ":\n" << describe(problems);
    }
}

// [SECTION] Rules the corpus does not pin down
TEST(GltfValidate, ProblemsNameTheirPlaceByJsonPointer) {
    Json doc = triangle();
    doc["nodes"][0]["translation"] = "up";
    auto problems = loadJson(doc);
    ASSERT_EQ(codeSet(problems), std::set<std::string>{"gltf.type"}) << describe(problems);
    EXPECT_EQ(problems[0].message.rfind("/nodes/0/translation: ", 0), 0u) << problems[0].message;
}

TEST(GltfValidate, WhatLoomNeverReadsIsAWarning) {
    Json doc = triangle();
    doc["samplers"] = {{{"magFilter", 1}, {"wrapS", "REPEAT"}}};
    doc["textures"] = {{{"sampler", 3}}};
    doc["bufferViews"][0]["target"] = 1;
    auto problems = loadJson(doc);
    EXPECT_EQ(codeSet(problems),
              (std::set<std::string>{"gltf.enum", "gltf.type", "gltf.reference"}))
        << describe(problems);
    EXPECT_FALSE(hasErrors(problems)) << describe(problems);
}

TEST(GltfValidate, ADrawnTextureWithoutItsTexcoordsIsAnErrorAnUnusedOneAWarning) {
    Json doc = triangle();
    doc["images"] = {{{"uri",
                       "data:image/png;base64,iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJ"
                       "AAAADUlEQVR42mP8z8DwHwAFBQIAX8jx0gAAAABJRU5ErkJggg=="}}};
    doc["textures"] = {{{"source", 0}}};
    doc["materials"][0]["occlusionTexture"] = {{"index", 0}};
    auto problems = loadJson(doc);
    EXPECT_EQ(severities(problems, DiagnosticCode::GltfTexcoord),
              std::vector<Severity>{Severity::Warning})
        << describe(problems);
    doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}};
    problems = loadJson(doc);
    auto found = severities(problems, DiagnosticCode::GltfTexcoord);
    EXPECT_EQ(std::count(found.begin(), found.end(), Severity::Error), 1) << describe(problems);
}

// A dangling index in what the loader reads is the loader's to report (gltf.bad_mesh); in a
// node no scene reaches, the validator's (gltf.reference). Never both.
TEST(GltfValidate, ADanglingIndexIsReportedOnce) {
    Json doc = triangle();
    doc["nodes"][0]["mesh"] = 4;
    EXPECT_EQ(codeSet(loadJson(doc)), std::set<std::string>{"gltf.bad_mesh"});
    doc = triangle();
    doc["nodes"].push_back({{"mesh", 4}});
    EXPECT_EQ(codeSet(loadJson(doc)), std::set<std::string>{"gltf.reference"});
}

TEST(GltfValidate, DataProblemsInWhatAMeshDrawsAreErrorsElsewhereWarnings) {
    auto problems = load(kCorpus / "non_finite_position.gltf");
    EXPECT_EQ(severities(problems, DiagnosticCode::GltfNonFinite),
              std::vector<Severity>{Severity::Error})
        << describe(problems);
    // A NaN in an accessor no mesh uses (as an animation's would be).
    Json doc = triangle();
    doc["buffers"].push_back(
        {{"byteLength", 4}, {"uri", "data:application/gltf-buffer;base64,AADAfw=="}});
    doc["bufferViews"].push_back({{"buffer", 1}, {"byteLength", 4}});
    doc["accessors"].push_back(
        {{"bufferView", 5}, {"componentType", 5126}, {"count", 1}, {"type", "SCALAR"}});
    problems = loadJson(doc);
    EXPECT_EQ(severities(problems, DiagnosticCode::GltfNonFinite),
              std::vector<Severity>{Severity::Warning})
        << describe(problems);
    // Bounds Loom computes itself.
    doc = triangle();
    doc["accessors"][0].erase("max");
    problems = loadJson(doc);
    EXPECT_EQ(severities(problems, DiagnosticCode::GltfBounds),
              std::vector<Severity>{Severity::Warning})
        << describe(problems);
}

TEST(GltfValidate, ATinygltfRefusalStillSaysWhatIsWrong) {
    Json doc = triangle();
    doc["accessors"][0].erase("count");
    auto found = codeSet(loadJson(doc));
    EXPECT_TRUE(found.count("gltf.parse"));
    EXPECT_TRUE(found.count("gltf.required"));
}

TEST(GltfValidate, AHugeNumberIsAParseErrorNotAnException) {
    std::string text = triangle().dump(1);
    text.replace(text.find("\"max\": ["), 8, "\"max\": [1e999999,");
    fs::path path = loom::test::testDir() / "overflow.gltf";
    std::ofstream(path) << text;
    EXPECT_EQ(codeSet(load(path)), std::set<std::string>{"gltf.parse"});
}

TEST(GltfValidate, OnlyExtensionsLoomDrawsMayBeRequired) {
    Json doc = triangle();
    doc["extensionsUsed"] = {"KHR_texture_basisu", "KHR_mesh_quantization"};
    doc["extensionsRequired"] = {"KHR_texture_basisu", "KHR_mesh_quantization"};
    auto problems = loadJson(doc);
    EXPECT_EQ(codeSet(problems), std::set<std::string>{"gltf.unsupported"}) << describe(problems);
    EXPECT_EQ(problems.size(), 1u);
}

// A file that requires an extension Loom lacks is refused with that one error: what tinygltf
// would have said of the rest (here a buffer without a URI, as a compressed file's fallback
// buffer is) does not come before it, and nothing is drawn.
TEST(GltfValidate, ARequiredExtensionLoomLacksIsOneErrorWithNoParseErrorBeforeIt) {
    Json doc = triangle();
    doc["extensionsUsed"] = {"KHR_texture_basisu"};
    doc["extensionsRequired"] = {"KHR_texture_basisu"};
    doc["buffers"].push_back({{"byteLength", 64}});
    fs::path path = loom::test::testDir() / "requires.gltf";
    std::ofstream(path) << doc.dump(1);
    AssetCache assets;
    std::vector<Diagnostic> problems;
    EXPECT_EQ(loadGltfScene(path.string(), assets, problems), nullptr);
    ASSERT_EQ(codeMultiset(problems), std::multiset<std::string>{"gltf.unsupported"})
        << describe(problems);
    EXPECT_NE(problems[0].message.find("'KHR_texture_basisu'"), std::string::npos)
        << problems[0].message;
    EXPECT_EQ(codeMultiset(load(path)), std::multiset<std::string>{"gltf.unsupported"});
}

// [SECTION] The loader and the validator read accessors alike
// One decoder (engine/scene/src/gltf/gltf_accessor.h) reads accessors for both: an accessor
// the loader draws is one the validator has no error for, and one the loader refuses is
// reported once, by the loader (gltf.bad_accessor), not by the schema as well.
namespace {

std::string base64(const std::vector<uint8_t>& bytes) {
    static const char* kDigits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (size_t i = 0; i < bytes.size(); i += 3) {
        size_t n = std::min<size_t>(3, bytes.size() - i);
        uint32_t v = 0;
        for (size_t k = 0; k < 3; ++k) v = v << 8 | (k < n ? bytes[i + k] : 0u);
        for (size_t k = 0; k < 4; ++k) out += k <= n ? kDigits[(v >> (18 - 6 * k)) & 63] : '=';
    }
    return out;
}

// Accessor `index` of `doc` reads `values`, `components` to an element, stored as
// `componentType` (`size` bytes each, little endian), from a buffer of their own with elements
// `stride` bytes apart.
void storeAs(Json& doc, size_t index, int componentType, size_t size, size_t components,
             const std::vector<int>& values, size_t stride) {
    std::vector<uint8_t> bytes(values.size() / components * stride, 0);
    for (size_t i = 0; i < values.size(); ++i)
        for (size_t b = 0; b < size; ++b)
            bytes[i / components * stride + i % components * size + b] =
                uint8_t(uint32_t(values[i]) >> (8 * b));
    Json view = {{"buffer", doc["buffers"].size()}, {"byteLength", bytes.size()}};
    if (stride != size * components) view["byteStride"] = stride;
    doc["buffers"].push_back({{"byteLength", bytes.size()},
                              {"uri", "data:application/gltf-buffer;base64," + base64(bytes)}});
    doc["bufferViews"].push_back(view);
    doc["accessors"][index]["bufferView"] = doc["bufferViews"].size() - 1;
    doc["accessors"][index]["componentType"] = componentType;
}

// Whether the loader draws the triangle, and what `loom check` says of the same file.
struct Verdict {
    bool draws = false;
    std::vector<Diagnostic> problems;
};

Verdict loadAndCheck(const Json& document) {
    fs::path path = loom::test::testDir() / "accessor.gltf";
    std::ofstream(path) << document.dump(1);
    AssetCache assets;
    std::vector<Diagnostic> loaded;
    std::unique_ptr<Scene> scene = loadGltfScene(path.string(), assets, loaded);
    NodeId node = scene ? scene->find("Triangle") : kNoNode;
    return {node != kNoNode && !scene->node(node).renderers.empty(), load(path)};
}

const std::vector<int> kTriangle = {0, 0, 0, 1, 0, 0, 0, 1, 0};

}  // namespace

// glTF 2.0 has no INT (5124) component type (the Khronos validator: VALUE_NOT_IN_LIST). The
// loader used to read one as int32 and draw it while `loom check` called the file broken.
TEST(GltfAccessors, AnIntComponentTypeIsRefusedByTheLoaderAndReportedOnce) {
    Json doc = triangle();
    storeAs(doc, 0, 5124, 4, 3, kTriangle, 12);
    Verdict v = loadAndCheck(doc);
    EXPECT_FALSE(v.draws);
    EXPECT_EQ(codeMultiset(v.problems), std::multiset<std::string>{"gltf.bad_accessor"})
        << describe(v.problems);
}

// A sparse block of no elements (sparse.count is at least 1): refused by both, once.
TEST(GltfAccessors, AnEmptySparseBlockIsRefusedByTheLoaderAndReportedOnce) {
    Json doc = triangle();
    doc["accessors"][0]["sparse"] = {{"count", 0},
                                     {"indices", {{"bufferView", 3}, {"componentType", 5123}}},
                                     {"values", {{"bufferView", 0}}}};
    Verdict v = loadAndCheck(doc);
    EXPECT_FALSE(v.draws);
    EXPECT_EQ(codeMultiset(v.problems), std::multiset<std::string>{"gltf.bad_accessor"})
        << describe(v.problems);
}

// What glTF allows (KHR_mesh_quantization for integer positions) the loader draws and the
// validator passes.
TEST(GltfAccessors, EveryComponentTypeGltfAllowsDrawsWithoutProblems) {
    // Positions of every integer type, 4-byte aligned (the triangle's own are floats).
    for (auto [componentType, size] :
         {std::pair<int, size_t>{5120, 1}, {5121, 1}, {5122, 2}, {5123, 2}}) {
        Json doc = triangle();
        storeAs(doc, 0, componentType, size, 3, kTriangle, (3 * size + 3) / 4 * 4);
        doc["extensionsUsed"] = {"KHR_mesh_quantization"};
        doc["extensionsRequired"] = {"KHR_mesh_quantization"};
        Verdict v = loadAndCheck(doc);
        EXPECT_TRUE(v.draws) << componentType;
        EXPECT_TRUE(v.problems.empty()) << componentType << ":\n" << describe(v.problems);
    }
    // Indices of every unsigned type.
    for (auto [componentType, size] : {std::pair<int, size_t>{5121, 1}, {5123, 2}, {5125, 4}}) {
        Json doc = triangle();
        storeAs(doc, 3, componentType, size, 1, {0, 1, 2}, size);
        Verdict v = loadAndCheck(doc);
        EXPECT_TRUE(v.draws) << componentType;
        EXPECT_TRUE(v.problems.empty()) << componentType << ":\n" << describe(v.problems);
    }
}

// [SECTION] The Khronos validator as the oracle
// With LOOM_GLTF_VALIDATOR set to the npm package's folder (`npm install gltf-validator` in
// a scratch folder: .../node_modules/gltf-validator) and node on the PATH: every corpus file
// has an error by Khronos, every file in valid/ none. Skipped otherwise.
TEST(KhronosValidator, RejectsEveryCorpusFileAndPassesTheValidOnes) {
    const char* package = std::getenv("LOOM_GLTF_VALIDATOR");
    if (!package || !fs::exists(fs::path(package) / "package.json") ||
        std::system("node --version > /dev/null 2>&1") != 0)
        GTEST_SKIP() << "set LOOM_GLTF_VALIDATOR to the gltf-validator npm package, with node";
    std::string command = "node " +
                          (fs::path(LOOM_TEST_DIR) / "engine" / "khronos_validate.js").string() +
                          " " + kCorpus.string() + "/*.gl* " + kCorpus.string() + "/valid/*.gl*";
    std::map<std::string, int> errors;  // file -> the Khronos validator's error count
    FILE* out = popen(command.c_str(), "r");
    ASSERT_TRUE(out);
    char line[4096];
    while (std::fgets(line, sizeof line, out)) {
        std::istringstream words(line);
        std::string file;
        int count = -1;
        if (words >> file >> count) errors[file] = count;
    }
    pclose(out);
    for (const fs::path& file : gltfFiles(kCorpus)) EXPECT_GT(errors[file.string()], 0) << file;
    for (const fs::path& file : gltfFiles(kCorpus / "valid"))
        EXPECT_EQ(errors.count(file.string()) ? errors[file.string()] : -1, 0) << file;
}
