// glTF as the usual pipelines write it (docs/gltf.md, "Compressed and optimized files"): the
// content scenes compressed or optimized by the real tools at run time, in a scratch copy of
// the project (so that the scenes' `.mat` references resolve as in content/), then drawn by
// `loom render` at 640 x 360 and compared with the originals by PSNR.
//
//   gltfpack (Debian's, tools/deps.sh)        EXT_meshopt_compression (-cc), and -ke -noq
//
// A test whose tool is missing is skipped and names it.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "engine/check.h"
#include "engine/image.h"
#include "plugin/graph_materials.h"
#include "render_support.h"

static const bool kGraphMaterials = (loom::plugin::registerGraphMaterials(), true);

namespace fs = std::filesystem;
using Json = nlohmann::json;
using namespace loom;

namespace {

// [SECTION] Helpers
bool haveTool(const std::string& name) {
    return std::system(("command -v " + name + " > /dev/null 2>&1").c_str()) == 0;
}

int run(const std::string& command) {
    return std::system((command + " > /dev/null 2>&1").c_str());
}

// A copy of content/ in this test's folder: <test>/content/scenes/... as in the project.
fs::path project() {
    fs::path root = loom::test::scratchDir("project") / "content";
    fs::copy(fs::path(LOOM_SOURCE_DIR) / "content", root, fs::copy_options::recursive);
    return root;
}

// What `loom render` draws of `scene` at 640 x 360.
Image render(const fs::path& scene) {
    fs::path png = fs::path(scene).replace_extension(".png");
    std::string command = std::string(LOOM_COMMAND) + " render '" + scene.string() + "' -o '" +
                          png.string() + "' --width 640 --height 360";
    EXPECT_EQ(run(command), 0) << command;
    std::vector<Diagnostic> problems;
    std::optional<Image> image = loadImage(png.string(), problems);
    EXPECT_TRUE(image) << png;
    return image ? *image : Image{};
}

Json readJson(const fs::path& file) {
    std::ifstream in(file);
    return Json::parse(in);
}

bool mentions(const Json& list, const std::string& name) {
    return list.is_array() && std::find(list.begin(), list.end(), Json(name)) != list.end();
}

// `loom check` has no error for the file.
void expectNoErrors(const fs::path& file) {
    std::vector<Diagnostic> problems = checkFile(file.string());
    EXPECT_FALSE(hasErrors(problems)) << file << ":\n" << loom::test::describe(problems);
}

// [SECTION] Compressed files
class CompressedScene : public ::testing::TestWithParam<const char*> {};

}  // namespace

// gltfpack -cc: EXT_meshopt_compression with its filters, over KHR_mesh_quantization.
TEST_P(CompressedScene, GltfpackCcRendersWithin40DbOfTheOriginal) {
    if (!haveTool("gltfpack")) GTEST_SKIP() << "gltfpack is not installed (tools/deps.sh)";
    fs::path scenes = project() / "scenes";
    fs::path original = scenes / (std::string(GetParam()) + ".gltf");
    fs::path packed = scenes / (std::string(GetParam()) + "-meshopt.gltf");
    ASSERT_EQ(run("gltfpack -i '" + original.string() + "' -o '" + packed.string() + "' -cc -ke"),
              0);
    EXPECT_TRUE(mentions(readJson(packed)["extensionsRequired"], "EXT_meshopt_compression"));
    expectNoErrors(packed);
    double db = loom::test::psnr(render(original), render(packed));
    RecordProperty("psnr_db", std::to_string(db));
    EXPECT_GE(db, 40.0) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(Content, CompressedScene,
                         ::testing::Values("lights"));
