#pragma once
// Where tests write files: one folder per test under one folder per process, removed when
// the process ends.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <engine/diagnostics.h>

namespace loom::test {

// The distinct codes of `problems`, by name.
inline std::set<std::string> codeSet(const std::vector<Diagnostic>& problems) {
    std::set<std::string> out;
    for (const auto& d : problems) out.insert(std::string(codeName(d.code)));
    return out;
}

// Every problem, formatted as `loom check` prints it: for failure messages.
inline std::string describe(const std::vector<Diagnostic>& problems) {
    std::string out;
    for (const auto& d : problems) out += d.format() + "\n";
    return out;
}

struct TempRoot {
    std::filesystem::path path = std::filesystem::temp_directory_path() /
                                 ("loom_test_" + std::to_string(getpid()));
    ~TempRoot() {
        std::error_code ec;
        std::filesystem::remove_all(path, ec);
    }
};

// "<temp>/loom_test_<pid>/<Suite>.<Test>", created.
inline std::filesystem::path testDir() {
    static TempRoot root;
    auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::filesystem::path dir =
        root.path / (std::string(info->test_suite_name()) + "." + info->name());
    std::filesystem::create_directories(dir);
    return dir;
}

// The .gltf and .glb files of `folder`, sorted.
inline std::vector<std::filesystem::path> gltfFiles(const std::filesystem::path& folder) {
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(folder))
        if (entry.path().extension() == ".gltf" || entry.path().extension() == ".glb")
            files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    return files;
}

// A corpus folder's expected.txt: `<file> <code> [<code>...]` a line, `#` comments.
inline std::map<std::string, std::set<std::string>> expectedCodes(
    const std::filesystem::path& folder) {
    std::map<std::string, std::set<std::string>> expected;
    std::ifstream in(folder / "expected.txt");
    std::string line;
    while (std::getline(in, line)) {
        std::istringstream words(line);
        std::string file, code;
        if (!(words >> file) || file[0] == '#') continue;
        while (words >> code) expected[file].insert(code);
    }
    return expected;
}

}  // namespace loom::test
