// The example game, examples/keyword-game, as its user builds it: against the installed
// package, outside this tree (tests/cli/example_game_build.sh, the fixture that runs first).
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "engine/image.h"

namespace {

const std::string kWork = LOOM_GAME_WORK;
const std::string kGame = kWork + "/build/keyword-game";

// Runs a command; its standard output, and its exit status in `status`.
std::string run(const std::string& command, int& status) {
    std::string out;
    FILE* pipe = popen((command + " 2>&1").c_str(), "r");
    if (!pipe) return status = -1, out;
    char buffer[4096];
    for (size_t n; (n = fread(buffer, 1, sizeof buffer, pipe)) > 0;) out.append(buffer, n);
    status = pclose(pipe);
    return out;
}

loom::Image screenshot(const std::string& name, const std::string& extra) {
    std::string file = kWork + "/" + name + ".png";
    int status = 0;
    std::string out = run(kGame + " " + LOOM_SOURCE_DIR "/content/scenes/shadows.gltf" +
                              " --frames 4 --screenshot " + file + extra,
                          status);
    EXPECT_EQ(status, 0) << out;
    std::vector<loom::Diagnostic> problems;
    std::optional<loom::Image> image = loom::loadImage(file, problems);
    EXPECT_TRUE(image) << file;
    return image ? *image : loom::Image{};
}

}  // namespace

// S (here: --toggle-shadows-at 2) switches the global SHADOW keyword off: every pixel that
// changes gets lighter (shadows are gone, nothing else is), and there are many of them.
TEST(KeywordGame, SwitchingShadowsOffFromGameCodeLightsTheShadowedPixels) {
    loom::Image on = screenshot("shadows-on", "");
    loom::Image off = screenshot("shadows-off", " --toggle-shadows-at 2");
    ASSERT_EQ(on.width, 640);
    ASSERT_EQ(on.height, 360);
    ASSERT_EQ(off.rgba.size(), on.rgba.size());
    long changed = 0, darker = 0;
    for (size_t p = 0; p < on.rgba.size(); p += 4) {
        int before = on.rgba[p] + on.rgba[p + 1] + on.rgba[p + 2];
        int after = off.rgba[p] + off.rgba[p + 1] + off.rgba[p + 2];
        if (before == after) continue;
        ++changed;
        if (after < before - 3) ++darker;  // 1 step per channel of rounding
    }
    long pixels = long(on.width) * on.height;
    EXPECT_GT(changed, pixels / 50) << "the shadows of three lights cover more than 2 %";
    EXPECT_EQ(darker, 0) << "switching shadows off only lights pixels";
}

// The same frames draw the same pixels: the screenshot is the game's, not chance.
TEST(KeywordGame, TheSameRunDrawsTheSameFrame) {
    loom::Image a = screenshot("repeat-a", " --toggle-shadows-at 2");
    loom::Image b = screenshot("repeat-b", " --toggle-shadows-at 2");
    EXPECT_EQ(a.rgba, b.rgba);
}

// A game that only draws scenes links neither the editor's ImGui nor the reference's Embree.
TEST(KeywordGame, LinksNeitherImGuiNorEmbree) {
    int status = 0;
    std::string needed = run("readelf -d " + kGame, status);
    ASSERT_EQ(status, 0) << needed;
    EXPECT_NE(needed.find("(NEEDED)"), std::string::npos) << needed;
    EXPECT_NE(needed.find("libglfw"), std::string::npos) << "the runtime opens windows";
    EXPECT_EQ(needed.find("imgui"), std::string::npos) << needed;
    EXPECT_EQ(needed.find("embree"), std::string::npos) << needed;
    std::string symbols = run("nm -C " + kGame, status);
    ASSERT_EQ(status, 0);
    EXPECT_NE(symbols.find("loom::Renderer::render"), std::string::npos);
    EXPECT_NE(symbols.find("loom::plugin::registerGraphMaterials"), std::string::npos);
    EXPECT_EQ(symbols.find("ImGui"), std::string::npos);
    EXPECT_EQ(symbols.find("rtcNewDevice"), std::string::npos);
    EXPECT_EQ(symbols.find("embree"), std::string::npos);
    EXPECT_EQ(symbols.find("loom::ShadowReference"), std::string::npos);
}

TEST(KeywordGame, HelpSaysHowToPlayAndBadUsageExits2) {
    int status = 0;
    std::string help = run(kGame + " --help", status);
    EXPECT_EQ(status, 0);
    EXPECT_NE(help.find("S: shadows on/off"), std::string::npos) << help;
    run(kGame, status);
    EXPECT_EQ(WEXITSTATUS(status), 2);
}
