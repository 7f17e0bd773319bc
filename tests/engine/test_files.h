#pragma once
// Where tests write files: one folder per test under one folder per process, removed when
// the process ends. With it, the helpers every suite shares (../test_support.h).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include <engine/diagnostics.h>

#include "../test_support.h"

namespace loom::test {

struct TempRoot {
    std::filesystem::path path =
        std::filesystem::temp_directory_path() / ("loom_test_" + std::to_string(getpid()));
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

}  // namespace loom::test
