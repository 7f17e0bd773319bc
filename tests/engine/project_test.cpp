// The project boundary's names for files (engine/core/src/project.cpp): what the editor shows.
#include <engine/project.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;
using namespace loom;

namespace {

fs::path scratchProject(const std::string& name) {
    fs::path root = fs::temp_directory_path() / ("loom-project-test-" + name);
    fs::remove_all(root);
    fs::create_directories(root / "materials");
    std::ofstream(root / std::string(kProjectMarker)) << "";
    std::ofstream(root / "materials/silver.mat") << "{}";
    return root;
}

}  // namespace

TEST(ProjectNames, AFileIsNamedByItsPathFromTheProjectRoot) {
    fs::path root = scratchProject("inside");
    EXPECT_EQ(pathInProject(root / "materials/silver.mat"), "materials/silver.mat");
    EXPECT_EQ(pathInProject(root / "materials/../materials/silver.mat"), "materials/silver.mat");
    EXPECT_EQ(pathInProject(LOOM_SOURCE_DIR "/content/materials/silver.mat"),
              "materials/silver.mat");
}

TEST(ProjectNames, AFileOutsideItsRootIsNamedByItsFileNameOnly) {
    fs::path root = scratchProject("outside");
    setProjectRoot(root);
    std::string name = pathInProject(LOOM_SOURCE_DIR "/content/materials/silver.mat");
    setProjectRoot({});
    EXPECT_EQ(name, "silver.mat") << "nothing of the machine's folders is shown";
}
