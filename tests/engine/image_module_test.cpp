// The image module (docs/textures.md): OpenImageIO is loaded the first time an image is read,
// and not before, so a process that reads no image never pays for it. Each test runs in a
// process of its own, so "not yet loaded" means this process has read no image.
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

TEST(ImageModule, OpenImageIOLoadsWithTheFirstImageReadAndNotBefore) {
    EXPECT_FALSE(mapped("libOpenImageIO")) << "linked into the program, or loaded at start";
    EXPECT_FALSE(mapped("libloom_image_oiio"));
    std::vector<Diagnostic> problems;
    auto image = loadImage(sourcePath("content/textures/brick-color.png"), problems);
    ASSERT_TRUE(image) << (problems.empty() ? "" : problems[0].format());
    EXPECT_EQ(image->width, 512);
    EXPECT_EQ(image->height, 512);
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
