// The engine's own PNG reader (engine/core/src/png_reader.cpp): the pixels OpenImageIO gives for
// the same files (tests/corpus/png, values read with the image module), broken files as
// diagnostics, and no image module loaded for any of it.
#include <engine/image.h>
#include <gtest/gtest.h>

#include <zlib.h>

#include <fstream>
#include <sstream>

#include "render_support.h"

namespace loom {
namespace {

using namespace loom::test;
using Pixels = std::vector<uint8_t>;

Pixels rgbaOf(const std::string& file) {
    std::vector<Diagnostic> problems;
    auto image = loadImage(sourcePath("tests/corpus/png/" + file), problems);
    EXPECT_TRUE(image) << file << ": " << (problems.empty() ? "" : problems[0].format());
    return image ? image->rgba : Pixels{};
}

bool moduleLoaded() {
    std::ifstream maps("/proc/self/maps");
    std::stringstream text;
    text << maps.rdbuf();
    return text.str().find("libloom_image_oiio") != std::string::npos;
}

TEST(PngReader, ReadsWhatTheImageModuleReads) {
    EXPECT_EQ(rgbaOf("gray8.png"),
              (Pixels{0, 0, 0, 255, 85, 85, 85, 255, 170, 170, 170, 255, 255, 255, 255, 255}));
    EXPECT_EQ(rgbaOf("gray2.png"),
              (Pixels{0, 0, 0, 255, 85, 85, 85, 255, 170, 170, 170, 255, 255, 255, 255, 255}));
    EXPECT_EQ(rgbaOf("gray-alpha.png"), (Pixels{10, 10, 10, 20, 200, 200, 200, 255}));
    // A palette's tRNS chunk becomes alpha, with the colors kept under alpha 0.
    EXPECT_EQ(rgbaOf("palette-trns.png"), (Pixels{255, 0, 0, 255, 0, 255, 0, 128, 0, 0, 255, 0}));
    // A gamma chunk is not applied (values are sRGB-encoded as stored).
    EXPECT_EQ(rgbaOf("rgb-gama.png"), (Pixels{10, 20, 30, 255, 240, 250, 5, 255}));
    EXPECT_FALSE(moduleLoaded());
}

// A 16-bit PNG of every gray value (256 x 256, row y holding 256 y .. 256 y + 255), written here.
std::string everySixteenBitGray() {
    auto chunk = [](const std::string& type, const std::string& data) {
        auto be32 = [](uint32_t v) {
            return std::string{char(v >> 24), char(v >> 16), char(v >> 8), char(v)};
        };
        std::string body = type + data;
        uint32_t crc =
            uint32_t(::crc32(0, reinterpret_cast<const Bytef*>(body.data()), uInt(body.size())));
        return be32(uint32_t(data.size())) + body + be32(crc);
    };
    std::string raw;
    for (int y = 0; y < 256; ++y) {
        raw += '\0';
        for (int x = 0; x < 256; ++x) raw += {char(y), char(x)};
    }
    uLongf size = compressBound(uLong(raw.size()));
    std::string packed(size, '\0');
    compress(reinterpret_cast<Bytef*>(packed.data()), &size,
             reinterpret_cast<const Bytef*>(raw.data()), uLong(raw.size()));
    packed.resize(size);
    std::string header = {0, 0, 1, 0, 0, 0, 1, 0, 16, 0, 0, 0, 0};  // 256 x 256, gray, 16 bits
    return std::string("\x89PNG\r\n\x1a\n", 8) + chunk("IHDR", header) + chunk("IDAT", packed) +
           chunk("IEND", "");
}

// A 16-bit PNG is read by the engine too (no module, no libpng message of OpenImageIO's on the
// terminal for a broken one), each value v as the nearest 8-bit one, round(v / 257), as
// OpenImageIO gives it.
TEST(PngReader, ASixteenBitPngReadsAsTheNearestEightBitValues) {
    std::string bytes = everySixteenBitGray();
    std::vector<Diagnostic> problems;
    auto image = decodeImage(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(),
                             "gray16.png", problems);
    ASSERT_TRUE(image) << (problems.empty() ? "" : problems[0].format());
    ASSERT_EQ(image->width, 256);
    ASSERT_EQ(image->height, 256);
    int wrong = 0;
    for (int v = 0; v < 65536; ++v) {
        int expected = (v + 128) / 257;
        const uint8_t* p = &image->rgba[size_t(v) * 4];
        wrong += p[0] != expected || p[1] != expected || p[2] != expected || p[3] != 255;
    }
    EXPECT_EQ(wrong, 0);
    EXPECT_FALSE(moduleLoaded());
}

TEST(PngReader, ABrokenPngIsADiagnosticNamingTheFile) {
    std::ifstream in(sourcePath("content/textures/brick-color.png"), std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ASSERT_GT(bytes.size(), 4000u);
    for (size_t keep : {size_t(30), size_t(200), size_t(4000)}) {
        std::vector<Diagnostic> problems;
        auto image =
            decodeImage(reinterpret_cast<const uint8_t*>(bytes.data()), keep, "cut.png", problems);
        EXPECT_FALSE(image) << keep << " bytes";
        ASSERT_EQ(problems.size(), 1u) << keep << " bytes";
        EXPECT_EQ(problems[0].where.file, "cut.png");
        EXPECT_NE(problems[0].message.find("cannot decode image"), std::string::npos)
            << problems[0].message;
    }
    std::string corrupt = bytes;
    for (size_t i = 100; i < 400; ++i) corrupt[i] = char(i * 7);  // inside the first IDAT
    std::vector<Diagnostic> problems;
    auto image = decodeImage(reinterpret_cast<const uint8_t*>(corrupt.data()), corrupt.size(),
                             "corrupt.png", problems);
    EXPECT_FALSE(image);
    EXPECT_EQ(problems.size(), 1u);
    EXPECT_FALSE(moduleLoaded());
}

}  // namespace
}  // namespace loom
