// Golden images: content scenes rendered offscreen and compared with committed PNGs
// (tests/engine/golden/) within 2/255 per channel on all but 0.1 % of the pixels.
// New goldens: tools/accept-goldens.sh (renders and overwrites them; review the diff).
#include <gtest/gtest.h>

#include <cstdlib>

#include <plugin/graph_materials.h>

#include "render_support.h"

namespace loom {
namespace {

using namespace loom::test;
namespace fs = std::filesystem;

struct GoldenCase {
    std::string scene;   // under content/scenes
    std::string golden;  // under tests/engine/golden
    int width, height;
    std::vector<std::pair<std::string, bool>> globalKeywords;
};

void PrintTo(const GoldenCase& g, std::ostream* os) {
    *os << g.scene << " -> " << g.golden;
}

struct Difference {
    size_t overTolerance = 0;
    int worst = 0;
    Image image;  // red where a pixel is over tolerance
};

Difference compare(const Image& got, const Image& want, int tolerance) {
    Difference d;
    d.image = got;
    for (size_t i = 0; i < got.rgba.size(); i += 4) {
        int worst = 0;
        for (int c = 0; c < 3; ++c)
            worst = std::max(worst, std::abs(got.rgba[i + c] - want.rgba[i + c]));
        d.worst = std::max(d.worst, worst);
        if (worst > tolerance) {
            ++d.overTolerance;
            d.image.rgba[i] = 255, d.image.rgba[i + 1] = 0, d.image.rgba[i + 2] = 0;
        }
    }
    return d;
}

class Golden : public testing::TestWithParam<GoldenCase> {};

TEST_P(Golden, MatchesTheCommittedImage) {
    const GoldenCase& g = GetParam();
    gpu();
    plugin::registerGraphMaterials();  // the content's graph materials
    for (const auto& [k, on] : g.globalKeywords) setGlobalKeyword(k, on);
    AssetCache assets;
    std::vector<Diagnostic> problems;
    auto scene = loadGltfScene(sourcePath("content/scenes/" + g.scene), assets, problems);
    ASSERT_TRUE(scene);
    ASSERT_FALSE(hasErrors(problems)) << problems.front().format();
    Renderer renderer(assets);
    RenderTarget target(g.width, g.height);
    renderer.render(*scene,
                    sceneCameraView(*scene, scene->firstCamera(), float(g.width) / float(g.height)),
                    target);
    EXPECT_TRUE(renderer.problems().empty());
    for (const auto& [k, on] : g.globalKeywords) clearGlobalKeyword(k);
    Image got = target.readPixels();

    fs::path golden = fs::path(LOOM_TEST_DIR) / "engine" / "golden" / g.golden;
    if (std::getenv("LOOM_ACCEPT_GOLDENS")) {
        ASSERT_TRUE(writePng(golden.string(), got));
        std::cout << "accepted " << golden << '\n';
        return;
    }
    std::vector<Diagnostic> loadProblems;
    std::optional<Image> want = loadImage(golden.string(), loadProblems);
    ASSERT_TRUE(want) << "missing golden " << golden << ": run tools/accept-goldens.sh";
    ASSERT_EQ(want->width, got.width);
    ASSERT_EQ(want->height, got.height);
    Difference d = compare(got, *want, 2);
    size_t allowed = size_t(got.width) * got.height / 1000;  // 0.1 %
    if (d.overTolerance > allowed) {
        fs::path out = fs::current_path() / "golden-failures";
        fs::create_directories(out);
        writePng((out / ("actual-" + g.golden)).string(), got);
        writePng((out / ("diff-" + g.golden)).string(), d.image);
        ADD_FAILURE() << d.overTolerance << " pixels differ by more than 2/255 (allowed " << allowed
                      << "; worst " << d.worst << "/255); actual and diff in " << out;
    }
}

std::string caseName(const testing::TestParamInfo<GoldenCase>& info) {
    std::string name = info.param.golden.substr(0, info.param.golden.find('.'));
    for (char& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    return name;
}

INSTANTIATE_TEST_SUITE_P(
    Content, Golden,
    testing::Values(GoldenCase{"lights.gltf", "lights.png", 320, 180, {}},
                    GoldenCase{"lights.gltf", "lights-square.png", 256, 256, {}},
                    GoldenCase{"shadows.gltf", "shadows.png", 320, 180, {}},
                    GoldenCase{"shadows.gltf", "shadows-off.png", 320, 180, {{"SHADOW", false}}},
                    GoldenCase{"effects.gltf", "effects.png", 320, 180, {}},
                    GoldenCase{"entrance.gltf", "entrance.png", 320, 180, {}},
                    GoldenCase{"entrance.gltf", "entrance-off.png", 320, 180, {{"SHADOW", false}}},
                    GoldenCase{"ship.gltf", "ship.png", 320, 180, {}},
                    GoldenCase{"magnify.gltf", "magnify.png", 320, 180, {}}),
    caseName);

}  // namespace
}  // namespace loom
