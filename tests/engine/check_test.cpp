// The bad-input corpus through `loom check`'s path (engine checkFile): every broken effect,
// GLSL, material and glTF file yields the codes (and lines) its folder's expected.txt lists,
// without crashing; every valid file checks clean.
#include <engine/check.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include <plugin/graph_materials.h>

#include "../test_support.h"

// The content has graph materials: load them as `loom` does.
static const bool kGraphMaterials = (loom::plugin::registerGraphMaterials(), true);

namespace loom {
namespace {

namespace fs = std::filesystem;

const char* kFolders[] = {"effects", "glsl", "materials", "gltf"};

fs::path corpus(const std::string& folder) {
    return fs::path(LOOM_TEST_DIR) / "corpus" / folder;
}

struct Expectation {
    std::string folder, file;
    std::set<std::string> codes;  // "glsl.error" or "glsl.error:11"
};

std::vector<Expectation> readExpectations() {
    std::vector<Expectation> all;
    for (const char* folder : kFolders)
        for (const test::CorpusEntry& entry : test::corpusEntries(corpus(folder)))
            all.push_back({folder, entry.file, entry.codes});
    return all;
}

void PrintTo(const Expectation& e, std::ostream* os) {
    *os << e.folder << "/" << e.file;
}

bool isCorpusInput(const std::string& folder, const fs::path& file) {
    std::string ext = file.extension().string();
    if (folder == "gltf") return ext == ".gltf" || ext == ".glb";
    if (folder == "materials") return ext == ".mat";
    return ext == ".shader";
}

class BrokenFile : public testing::TestWithParam<Expectation> {};

TEST_P(BrokenFile, ReportsTheListedCodes) {
    const Expectation& e = GetParam();
    std::vector<Diagnostic> problems = checkFile((corpus(e.folder) / e.file).string());
    ASSERT_FALSE(e.codes.empty());
    std::set<std::string> codes, codesAtLines;
    for (const Diagnostic& d : problems) {
        codes.insert(std::string(codeName(d.code)));
        codesAtLines.insert(std::string(codeName(d.code)) + ":" + std::to_string(d.where.line));
        EXPECT_FALSE(d.where.file.empty()) << d.format();
    }
    for (const std::string& code : e.codes) {
        bool hasLine = code.find(':') != std::string::npos;
        EXPECT_TRUE(hasLine ? codesAtLines.count(code) : codes.count(code))
            << e.folder << "/" << e.file << " should report " << code << "; got:\n"
            << test::describe(problems);
    }
}

std::string testName(const testing::TestParamInfo<Expectation>& info) {
    std::string name = info.param.folder + "_" + info.param.file;
    for (char& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    return name;
}

INSTANTIATE_TEST_SUITE_P(Corpus, BrokenFile, testing::ValuesIn(readExpectations()), testName);

TEST(Corpus, EveryBrokenFileIsListedAndThereAreAtLeastThirty) {
    std::set<std::pair<std::string, std::string>> listed;
    for (const Expectation& e : readExpectations()) listed.insert({e.folder, e.file});
    EXPECT_GE(listed.size(), 30u);
    for (const char* folder : kFolders)
        for (const auto& entry : fs::directory_iterator(corpus(folder))) {
            if (!entry.is_regular_file() || !isCorpusInput(folder, entry.path())) continue;
            std::string name = entry.path().filename().string();
            EXPECT_TRUE(listed.count({folder, name})) << folder << "/" << name << " is not in "
                                                      << "expected.txt";
        }
}

TEST(Corpus, ValidFilesAndTheContentCheckClean) {
    std::vector<fs::path> files;
    for (const char* folder : kFolders)
        if (fs::exists(corpus(folder) / "valid"))
            for (const auto& entry : fs::directory_iterator(corpus(folder) / "valid"))
                if (isCorpusInput(folder, entry.path())) files.push_back(entry.path());
    for (const char* dir :
         {"content/shaders", "content/materials", "content/scenes", "engine/shaders"})
        if (fs::exists(fs::path(LOOM_SOURCE_DIR) / dir))
            for (const auto& entry : fs::directory_iterator(fs::path(LOOM_SOURCE_DIR) / dir)) {
                std::string ext = entry.path().extension().string();
                if (ext == ".shader" || ext == ".mat" || ext == ".gltf" || ext == ".glb")
                    files.push_back(entry.path());
            }
    EXPECT_GE(files.size(), 8u);
    for (const fs::path& file : files) {
        std::vector<Diagnostic> problems = checkFile(file.string());
        for (const Diagnostic& d : problems) EXPECT_NE(d.severity, Severity::Error) << d.format();
    }
}

}  // namespace
}  // namespace loom
