// The image module (docs/textures.md): OpenImageIO is loaded the first time an image other
// than a plain PNG is read, and not before, so a process that reads no such image never pays
// for it (plain PNGs, the content's textures, are read with libpng). Each test runs in a
// process of its own, so "not yet loaded" means this process has read no such image.
#include <engine/image.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "render_support.h"

namespace loom {
namespace {

using namespace loom::test;

bool mapped(const std::string& library) {
    std::ifstream maps("/proc/self/maps");
    std::stringstream text;
    text << maps.rdbuf();
    return text.str().find(library) != std::string::npos;
}

// A 2x2 24-bit BMP: bottom row blue, green; top row red, white.
std::vector<uint8_t> tinyBmp() {
    std::vector<uint8_t> b = {'B', 'M', 70, 0, 0, 0,  0, 0, 0, 0,    54,   0, 0, 0,  // file header
                              40,  0,   0,  0, 2, 0,  0, 0, 2, 0,    0,    0, 1, 0,    24,
                              0,   0,   0,  0, 0, 16, 0, 0, 0, 0x13, 0x0b, 0, 0, 0x13, 0x0b,
                              0,   0,   0,  0, 0, 0,  0, 0, 0, 0};
    const uint8_t rows[] = {255, 0, 0,   0,   255, 0,   0, 0,  // BGR: blue, green, padding
                            0,   0, 255, 255, 255, 255, 0, 0};
    b.insert(b.end(), std::begin(rows), std::end(rows));
    return b;
}

TEST(ImageModule, OpenImageIOLoadsWithTheFirstImageThatIsNoPlainPngAndNotBefore) {
    EXPECT_FALSE(mapped("libOpenImageIO")) << "linked into the program, or loaded at start";
    EXPECT_FALSE(mapped("libloom_image_oiio"));
    std::vector<Diagnostic> problems;
    auto image = loadImage(sourcePath("content/textures/brick-color.png"), problems);
    ASSERT_TRUE(image) << (problems.empty() ? "" : problems[0].format());
    EXPECT_EQ(image->width, 512);
    EXPECT_EQ(image->height, 512);
    EXPECT_FALSE(mapped("libloom_image_oiio")) << "a plain PNG is read with libpng";
    std::vector<uint8_t> bmp = tinyBmp();
    auto decoded = decodeImage(bmp.data(), bmp.size(), "tiny.bmp", problems);
    ASSERT_TRUE(decoded) << (problems.empty() ? "" : problems[0].format());
    EXPECT_EQ(decoded->rgba, (std::vector<uint8_t>{255, 0, 0, 255, 255, 255, 255, 255,  //
                                                   0, 0, 255, 255, 0, 255, 0, 255}));
    EXPECT_TRUE(mapped("libloom_image_oiio"));
    EXPECT_TRUE(mapped("libOpenImageIO"));
}

TEST(ImageModule, AWrittenPngReadsBackTheSamePixels) {
    Image square{2, 2, {255, 0, 0, 255, 0, 255, 0, 128, 0, 0, 255, 0, 10, 20, 30, 40}};
    std::string path = (scratchDir("image-module") / "square.png").string();
    ASSERT_TRUE(writePng(path, square));
    std::vector<Diagnostic> problems;
    auto back = loadImage(path, problems);
    ASSERT_TRUE(back);
    EXPECT_EQ(back->rgba, square.rgba);  // straight alpha both ways: nothing premultiplied
}

}  // namespace
}  // namespace loom
