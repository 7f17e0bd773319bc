#pragma once
// What every test suite asks of diagnostics and corpus folders, for the engine's
// (`loom::Diagnostic`) and the shader graph's (`loom::sg::Diagnostic`) alike: their codes by
// name (tests assert codes, never message text), a failure message listing them, a corpus
// folder's expected.txt, a file's text. It includes no engine or shader graph header: the
// shader graph's tests build without the engine.
//
//     EXPECT_EQ(loom::test::codeSet(problems), std::set<std::string>{"gltf.parse"})
//         << loom::test::describe(problems);
#include <gtest/gtest.h>

#include <algorithm>
#include <concepts>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <map>
#include <ranges>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace loom::test {

// [SECTION] Diagnostics
// A list of engine or shader graph diagnostics: each has a code that codeName() names (found
// by argument-dependent lookup in the diagnostic's own namespace), a severity and format().
template <class Problems>
concept ProblemList = std::ranges::range<Problems> &&
    requires(const std::ranges::range_value_t<Problems>& d) {
    { codeName(d.code) } -> std::convertible_to<std::string_view>;
    { d.format() } -> std::convertible_to<std::string>;
    d.severity;
};

// The distinct codes of `problems`, by name.
template <ProblemList Problems>
std::set<std::string> codeSet(const Problems& problems) {
    std::set<std::string> out;
    for (const auto& d : problems) out.insert(std::string(codeName(d.code)));
    return out;
}

// The codes of `problems`, each as often as it was reported.
template <ProblemList Problems>
std::multiset<std::string> codeMultiset(const Problems& problems) {
    std::multiset<std::string> out;
    for (const auto& d : problems) out.insert(std::string(codeName(d.code)));
    return out;
}

// The distinct codes of the errors among `problems` (warnings and notes left out).
template <ProblemList Problems>
std::set<std::string> errorCodeSet(const Problems& problems) {
    std::set<std::string> out;
    for (const auto& d : problems)
        if (d.severity == decltype(d.severity)::Error) out.insert(std::string(codeName(d.code)));
    return out;
}

// Every problem, formatted as the tools print it, a line each: for failure messages.
template <ProblemList Problems>
std::string describe(const Problems& problems) {
    std::string out;
    for (const auto& d : problems) out += d.format() + "\n";
    return out;
}

// [SECTION] Files and corpus folders
// The whole of a file, byte for byte; empty when it cannot be read.
inline std::string readText(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

// The same as bytes (an image to decode from memory).
inline std::vector<uint8_t> readBytes(const std::filesystem::path& path) {
    std::string text = readText(path);
    return std::vector<uint8_t>(text.begin(), text.end());
}

// The files of `folder` whose extension is one of `extensions` (".gltf"), sorted.
inline std::vector<std::filesystem::path> filesWithExtension(
    const std::filesystem::path& folder, std::initializer_list<std::string_view> extensions) {
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(folder))
        if (std::find(extensions.begin(), extensions.end(), entry.path().extension().string()) !=
            extensions.end())
            files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    return files;
}

// The .gltf and .glb files of `folder`, sorted.
inline std::vector<std::filesystem::path> gltfFiles(const std::filesystem::path& folder) {
    return filesWithExtension(folder, {".gltf", ".glb"});
}

// One line of a corpus folder's expected.txt: `<file> <code> [<code>...]`. A code may carry
// the line it is reported at ("glsl.error:11") where a test reads it so.
struct CorpusEntry {
    std::string file;
    std::set<std::string> codes;
};

// The lines of `folder`/expected.txt in their order; blank lines and `#` comments skipped.
inline std::vector<CorpusEntry> corpusEntries(const std::filesystem::path& folder) {
    std::vector<CorpusEntry> entries;
    std::ifstream in(folder / "expected.txt");
    for (std::string line; std::getline(in, line);) {
        std::istringstream words(line);
        CorpusEntry entry;
        if (!(words >> entry.file) || entry.file[0] == '#') continue;
        for (std::string code; words >> code;) entry.codes.insert(code);
        entries.push_back(entry);
    }
    return entries;
}

// The same by file name.
inline std::map<std::string, std::set<std::string>> expectedCodes(
    const std::filesystem::path& folder) {
    std::map<std::string, std::set<std::string>> expected;
    for (const CorpusEntry& entry : corpusEntries(folder))
        expected[entry.file].insert(entry.codes.begin(), entry.codes.end());
    return expected;
}

// Every file `folder`'s expected.txt lists (at least `atLeast` of them) gives exactly its
// listed codes when `load(path)` reads it.
template <class Load>
void expectListedCodes(const std::filesystem::path& folder, size_t atLeast, Load load) {
    auto expected = expectedCodes(folder);
    ASSERT_GE(expected.size(), atLeast);
    for (const auto& [file, want] : expected) {
        ASSERT_TRUE(std::filesystem::exists(folder / file)) << file;
        auto problems = load(folder / file);
        EXPECT_EQ(codeSet(problems), want) << file << ":\n" << describe(problems);
    }
}

// Every one of `files` is listed in `folder`'s expected.txt.
inline void expectListed(const std::filesystem::path& folder,
                         const std::vector<std::filesystem::path>& files) {
    auto expected = expectedCodes(folder);
    for (const std::filesystem::path& file : files)
        EXPECT_TRUE(expected.count(file.filename().string())) << file << " is not in expected.txt";
}

}  // namespace loom::test
