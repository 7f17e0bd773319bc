// Images, cube maps and built-in textures (engine/core/src/image.cpp) and `.mat` material assets
// (engine/effects/src/material_asset.cpp).
#include <gtest/gtest.h>

#include <unistd.h>
#include "test_files.h"

#include <OpenImageIO/imageio.h>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "engine/assets.h"
#include "engine/content_file.h"
#include "engine/material_instance.h"

namespace fs = std::filesystem;
using Json = nlohmann::json;
using namespace loom;

namespace {

// [SECTION] Helpers
using loom::test::codeSet;
using loom::test::describe;
using loom::test::testDir;

// Writes any pixel format with OpenImageIO directly, to test the conversions on reading.
template <typename T>
std::string writeRaw(const std::string& name, int w, int h, int channels,
                     const std::vector<T>& pixels, OIIO::TypeDesc type) {
    std::string path = (testDir() / name).string();
    auto out = OIIO::ImageOutput::create(path);
    EXPECT_TRUE(out);
    OIIO::ImageSpec spec(w, h, channels, type);
    spec.attribute("oiio:UnassociatedAlpha", 1);
    EXPECT_TRUE(out->open(path, spec));
    EXPECT_TRUE(out->write_image(type, pixels.data()));
    out->close();
    return path;
}

Image solid(int w, int h, std::array<uint8_t, 4> color) {
    Image image{w, h, {}};
    for (int i = 0; i < w * h; ++i) image.rgba.insert(image.rgba.end(), color.begin(), color.end());
    return image;
}

std::string writeImage(const std::string& name, const Image& image) {
    std::string path = (testDir() / name).string();
    EXPECT_TRUE(writePng(path, image));
    return path;
}

}  // namespace

// [SECTION] Images
TEST(ImageTest, GrayBecomesRgbWithOpaqueAlpha) {
    auto path = writeRaw<uint8_t>("gray.png", 2, 1, 1, {10, 200}, OIIO::TypeDesc::UINT8);
    std::vector<Diagnostic> problems;
    auto image = loadImage(path, problems);
    ASSERT_TRUE(image) << describe(problems);
    EXPECT_EQ(image->rgba, (std::vector<uint8_t>{10, 10, 10, 255, 200, 200, 200, 255}));
}

TEST(ImageTest, GrayAlphaKeepsItsAlpha) {
    auto path = writeRaw<uint8_t>("ga.png", 1, 1, 2, {90, 60}, OIIO::TypeDesc::UINT8);
    std::vector<Diagnostic> problems;
    auto image = loadImage(path, problems);
    ASSERT_TRUE(image);
    EXPECT_EQ(image->rgba, (std::vector<uint8_t>{90, 90, 90, 60}));
}

TEST(ImageTest, RgbGetsOpaqueAlphaAndRowsStayTopToBottom) {
    auto path = writeRaw<uint8_t>("rgb.png", 1, 2, 3, {1, 2, 3, 4, 5, 6}, OIIO::TypeDesc::UINT8);
    std::vector<Diagnostic> problems;
    auto image = loadImage(path, problems);
    ASSERT_TRUE(image);
    EXPECT_EQ(image->width, 1);
    EXPECT_EQ(image->height, 2);
    EXPECT_EQ(image->rgba, (std::vector<uint8_t>{1, 2, 3, 255, 4, 5, 6, 255}));
}

TEST(ImageTest, SixteenBitAndFloatBecomeEightBit) {
    auto png16 =
        writeRaw<uint16_t>("deep.png", 1, 1, 4, {65535, 0, 32896, 65535}, OIIO::TypeDesc::UINT16);
    auto tif = writeRaw<float>("float.tif", 1, 1, 3, {1.0f, 0.5f, 2.0f}, OIIO::TypeDesc::FLOAT);
    std::vector<Diagnostic> problems;
    EXPECT_EQ(loadImage(png16, problems)->rgba, (std::vector<uint8_t>{255, 0, 128, 255}));
    EXPECT_EQ(loadImage(tif, problems)->rgba, (std::vector<uint8_t>{255, 128, 255, 255}));
    EXPECT_TRUE(problems.empty()) << describe(problems);
}

TEST(ImageTest, WritePngRoundTripsStraightAlpha) {
    Image image{2, 1, {255, 255, 255, 128, 10, 20, 30, 0}};
    std::string path = writeImage("alpha.png", image);
    std::vector<Diagnostic> problems;
    auto back = loadImage(path, problems);
    ASSERT_TRUE(back);
    EXPECT_EQ(back->rgba, image.rgba);
    EXPECT_FALSE(writePng(path, Image{2, 2, {1, 2, 3}}));  // wrong pixel count
}

TEST(ImageTest, DecodesFromMemory) {
    Image image = solid(3, 2, {9, 8, 7, 255});
    auto bytes = loom::test::readBytes(writeImage("memory.png", image));
    std::vector<Diagnostic> problems;
    auto decoded = decodeImage(bytes.data(), bytes.size(), "scene.glb#image0", problems);
    ASSERT_TRUE(decoded) << describe(problems);
    EXPECT_EQ(decoded->rgba, image.rgba);
    auto jpg = loom::test::readBytes(
        writeRaw<uint8_t>("memory.jpg", 1, 1, 3, {200, 10, 10}, OIIO::TypeDesc::UINT8));
    auto fromJpeg = decodeImage(jpg.data(), jpg.size(), "jpeg", problems);
    ASSERT_TRUE(fromJpeg) << describe(problems);
    EXPECT_NEAR(fromJpeg->rgba[0], 200, 8);
}

TEST(ImageTest, BadBytesAndMissingFilesAreReported) {
    std::vector<Diagnostic> problems;
    const uint8_t junk[] = {0x89, 'P', 'N', 'G', 1, 2, 3};
    EXPECT_FALSE(decodeImage(junk, sizeof(junk), "junk#image1", problems));
    EXPECT_FALSE(decodeImage(nullptr, 0, "empty", problems));
    EXPECT_FALSE(loadImage((testDir() / "none.png").string(), problems));
    std::ofstream(testDir() / "text.png") << "hello";
    EXPECT_FALSE(loadImage((testDir() / "text.png").string(), problems));
    ASSERT_EQ(problems.size(), 4u);
    EXPECT_EQ(problems[0].code, DiagnosticCode::TextureBadImage);
    EXPECT_EQ(problems[0].where.file, "junk#image1");
    EXPECT_EQ(problems[1].code, DiagnosticCode::TextureBadImage);
    EXPECT_EQ(problems[2].code, DiagnosticCode::TextureNotFound);
    EXPECT_EQ(problems[3].code, DiagnosticCode::TextureBadImage);
    EXPECT_FALSE(loadTexture((testDir() / "none.png").string(), ColorSpace::Srgb, problems));
}

TEST(ImageTest, LoadTextureKeepsPathAndColorSpace) {
    std::string path = writeImage("t.png", solid(2, 2, {1, 2, 3, 4}));
    std::vector<Diagnostic> problems;
    auto texture = loadTexture(path, ColorSpace::Linear, problems);
    ASSERT_TRUE(texture);
    EXPECT_EQ(texture->path, path);
    EXPECT_EQ(texture->kind, TextureKind::Texture2D);
    EXPECT_EQ(texture->colorSpace, ColorSpace::Linear);
    ASSERT_EQ(texture->faces.size(), 1u);
}

TEST(ImageTest, BuiltinTextures) {
    std::map<std::string, std::vector<uint8_t>> expected = {{"white", {255, 255, 255, 255}},
                                                            {"black", {0, 0, 0, 255}},
                                                            {"gray", {128, 128, 128, 255}},
                                                            {"bump", {128, 128, 255, 255}}};
    for (const auto& [name, rgba] : expected) {
        auto flat = builtinTexture(name, TextureKind::Texture2D);
        ASSERT_TRUE(flat) << name;
        ASSERT_EQ(flat->faces.size(), 1u);
        EXPECT_EQ(flat->faces[0].rgba, rgba) << name;
        auto cube = builtinTexture(name, TextureKind::Cube);
        EXPECT_EQ(cube->kind, TextureKind::Cube);
        ASSERT_EQ(cube->faces.size(), 6u);
        EXPECT_EQ(cube->faces[5].rgba, rgba);
    }
    EXPECT_EQ(builtinTexture("bump", TextureKind::Texture2D)->colorSpace, ColorSpace::Linear);
    EXPECT_FALSE(builtinTexture("purple", TextureKind::Texture2D));
}

// [SECTION] Cube maps
namespace {

// The OpenGL cube-map convention (GL 4.5 spec, table 8.19), written out independently of the
// engine: the direction through face texel (s, t), both in -1..1, t = -1 on the first row.
glm::vec3 openglFaceDirection(int face, float s, float t) {
    switch (face) {
        case 0: return {1, -t, -s};    // +X: sc = -rz, tc = -ry
        case 1: return {-1, -t, s};    // -X: sc = +rz, tc = -ry
        case 2: return {s, 1, t};      // +Y: sc = +rx, tc = +rz
        case 3: return {s, -1, -t};    // -Y: sc = +rx, tc = -rz
        case 4: return {s, -t, 1};     // +Z: sc = +rx, tc = -ry
        default: return {-s, -t, -1};  // -Z: sc = -rx, tc = -ry
    }
}

std::array<uint8_t, 4> encode(glm::vec3 d) {
    d = glm::normalize(d);
    auto c = [](float v) { return uint8_t(std::lround((v + 1.0f) * 127.5f)); };
    return {c(d.x), c(d.y), c(d.z), 255};
}

glm::vec3 texelDirection(int face, int x, int y, int size) {
    return openglFaceDirection(face, 2.0f * (x + 0.5f) / size - 1.0f,
                               2.0f * (y + 0.5f) / size - 1.0f);
}

// Largest channel difference between each face texel and the color of its GL direction.
int worstFaceError(const Texture& cube) {
    int worst = 0;
    for (int face = 0; face < 6; ++face) {
        const Image& image = cube.faces[size_t(face)];
        for (int y = 0; y < image.height; ++y)
            for (int x = 0; x < image.width; ++x) {
                auto want = encode(texelDirection(face, x, y, image.width));
                for (int c = 0; c < 3; ++c)
                    worst =
                        std::max(worst, std::abs(int(image.rgba[(y * image.width + x) * 4 + c]) -
                                                 int(want[size_t(c)])));
            }
    }
    return worst;
}

struct Block {
    int face, column, row;
    bool rotated;
};

// The usual cross layouts: -X +Z +X in the middle row, +Y above +Z and -Y below it; the
// horizontal cross ends with -Z, the vertical one hangs -Z, upside down, under -Y.
const std::vector<Block> kHorizontal = {{0, 2, 1, false}, {1, 0, 1, false}, {2, 1, 0, false},
                                        {3, 1, 2, false}, {4, 1, 1, false}, {5, 3, 1, false}};
const std::vector<Block> kVertical = {{0, 2, 1, false}, {1, 0, 1, false}, {2, 1, 0, false},
                                      {3, 1, 2, false}, {4, 1, 1, false}, {5, 1, 3, true}};

Image paintCross(int columns, int rows, int size, const std::vector<Block>& blocks) {
    Image cross = solid(columns * size, rows * size, {0, 0, 0, 255});
    for (const Block& b : blocks)
        for (int y = 0; y < size; ++y)
            for (int x = 0; x < size; ++x) {
                int fx = b.rotated ? size - 1 - x : x, fy = b.rotated ? size - 1 - y : y;
                auto color = encode(texelDirection(b.face, fx, fy, size));
                size_t at = (size_t(b.row * size + y) * cross.width + b.column * size + x) * 4;
                std::copy(color.begin(), color.end(), cross.rgba.begin() + ptrdiff_t(at));
            }
    return cross;
}

// Neighbouring texels of the cross that both lie on faces must show nearby directions: this
// checks that the layout above really folds into a cube.
int worstSeamJump(const Image& cross, int size, const std::vector<Block>& blocks) {
    auto onFace = [&](int x, int y) {
        return std::any_of(blocks.begin(), blocks.end(), [&](const Block& b) {
            return x / size == b.column && y / size == b.row;
        });
    };
    int worst = 0;
    for (int y = 0; y < cross.height; ++y)
        for (int x = 0; x < cross.width; ++x)
            for (auto [nx, ny] : {std::pair{x + 1, y}, std::pair{x, y + 1}}) {
                if (nx >= cross.width || ny >= cross.height || !onFace(x, y) || !onFace(nx, ny))
                    continue;
                for (int c = 0; c < 3; ++c)
                    worst =
                        std::max(worst, std::abs(int(cross.rgba[(y * cross.width + x) * 4 + c]) -
                                                 int(cross.rgba[(ny * cross.width + nx) * 4 + c])));
            }
    return worst;
}

}  // namespace

TEST(CubeTest, HorizontalCrossFollowsTheGlConvention) {
    const int size = 16;
    Image cross = paintCross(4, 3, size, kHorizontal);
    EXPECT_LT(worstSeamJump(cross, size, kHorizontal), 24);
    std::vector<Diagnostic> problems;
    auto cube = loadCubeTexture({writeImage("hcross.png", cross)}, problems);
    ASSERT_TRUE(cube) << describe(problems);
    EXPECT_EQ(cube->kind, TextureKind::Cube);
    ASSERT_EQ(cube->faces.size(), 6u);
    EXPECT_EQ(cube->faces[0].width, size);
    EXPECT_EQ(worstFaceError(*cube), 0);
}

TEST(CubeTest, VerticalCrossFollowsTheGlConvention) {
    const int size = 16;
    Image cross = paintCross(3, 4, size, kVertical);
    EXPECT_LT(worstSeamJump(cross, size, kVertical), 24);
    std::vector<Diagnostic> problems;
    auto cube = loadCubeTexture({writeImage("vcross.png", cross)}, problems);
    ASSERT_TRUE(cube) << describe(problems);
    EXPECT_EQ(worstFaceError(*cube), 0);
}

TEST(CubeTest, EquirectangularIsResampledToSixFaces) {
    // Longitude 0 (the center column) looks down -Z and grows toward +X; the top row is +Y.
    const int w = 128, h = 64;
    Image panorama = solid(w, h, {0, 0, 0, 255});
    const float pi = 3.14159265f;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            float lon = ((x + 0.5f) / w - 0.5f) * 2.0f * pi, lat = (0.5f - (y + 0.5f) / h) * pi;
            glm::vec3 d(std::cos(lat) * std::sin(lon), std::sin(lat),
                        -std::cos(lat) * std::cos(lon));
            auto color = encode(d);
            std::copy(color.begin(), color.end(), panorama.rgba.begin() + (y * w + x) * 4);
        }
    std::vector<Diagnostic> problems;
    auto cube = loadCubeTexture({writeImage("equirect.png", panorama)}, problems);
    ASSERT_TRUE(cube) << describe(problems);
    ASSERT_EQ(cube->faces.size(), 6u);
    EXPECT_EQ(cube->faces[0].width, h / 2);
    EXPECT_LE(worstFaceError(*cube), 12);
}

TEST(CubeTest, SixFilesInPlusXMinusXOrder) {
    std::vector<std::string> paths;
    for (uint8_t i = 0; i < 6; ++i)
        paths.push_back(writeImage("face" + std::to_string(i) + ".png",
                                   solid(4, 4, {uint8_t(i * 40), 0, 0, 255})));
    std::vector<Diagnostic> problems;
    auto cube = loadCubeTexture(paths, problems);
    ASSERT_TRUE(cube) << describe(problems);
    for (size_t i = 0; i < 6; ++i) EXPECT_EQ(cube->faces[i].rgba[0], i * 40);
}

TEST(CubeTest, WrongShapesAreBadCubes) {
    std::string square = writeImage("square.png", solid(4, 4, {1, 1, 1, 255}));
    std::string wide = writeImage("wide.png", solid(8, 4 + 1, {1, 1, 1, 255}));
    std::string small = writeImage("small.png", solid(2, 2, {1, 1, 1, 255}));
    std::vector<std::vector<std::string>> cases = {
        {square},                                          // 1:1 is no cube layout
        {wide},                                            // nor is 8:5
        {square, square},                                  // two files
        {},                                                // none
        {square, square, square, wide, square, square},    // a face not square
        {square, square, small, square, square, square}};  // faces of different sizes
    for (const auto& paths : cases) {
        std::vector<Diagnostic> problems;
        EXPECT_FALSE(loadCubeTexture(paths, problems)) << paths.size();
        ASSERT_EQ(problems.size(), 1u) << describe(problems);
        EXPECT_EQ(problems[0].code, DiagnosticCode::TextureBadCube);
        EXPECT_NE(problems[0].message.find("found"), std::string::npos);
    }
    std::vector<Diagnostic> problems;
    EXPECT_FALSE(loadCubeTexture({(testDir() / "none.png").string()}, problems));
    EXPECT_EQ(codeSet(problems), std::set<std::string>{"texture.not_found"});
}

// [SECTION] Materials
namespace {

const fs::path kMaterialCorpus = fs::path(LOOM_TEST_DIR) / "corpus" / "materials";

struct Parsed {
    bool ok = false;
    std::vector<Diagnostic> problems;
};

// Parses `json` as if it were the file `name` in the test's folder.
Parsed parseIn(const std::string& name, const std::string& json, AssetCache& assets,
               Material& into) {
    Parsed out;
    std::string path = (testDir() / name).string();
    std::ofstream(path) << json;
    out.ok = parseMaterial(json, path, assets, into, out.problems);
    return out;
}

// The corpus effect, copied beside the test's materials: references stay inside the folder.
std::string validShader() {
    fs::copy_file(kMaterialCorpus / "valid.shader", testDir() / "valid.shader",
                  fs::copy_options::skip_existing);
    return "valid.shader";
}

template <typename T>
T value(const Material& m, const std::string& name) {
    return std::get<T>(m.values.at(name));
}

}  // namespace

TEST(MaterialTest, ReadsEveryValueShape) {
    std::string tex = writeImage("tex.png", solid(2, 2, {5, 6, 7, 255}));
    for (int i = 0; i < 6; ++i) {
        std::string face = "f";  // built piecewise: GCC 12 warns falsely on "f" + to_string(i)
        face += std::to_string(i);
        writeImage(face + ".png", solid(2, 2, {}));
    }
    Json doc = {
        {"shader", validShader()},
        {"properties",
         {{"_Color", {1, 0.5, 0.25}},
          {"_Shininess", 0.3},
          {"_Scale", 4},
          {"_Offset", {1, 2, 3}},
          {"_MainTex", {{"path", "tex.png"}, {"linear", true}}},
          {"_Env", {{"faces", {"f0.png", "f1.png", "f2.png", "f3.png", "f4.png", "f5.png"}}}}}},
        {"keywords", {{"SHADOW", false}, {"NOSHADOW", true}}}};
    AssetCache assets;
    Material m;
    auto parsed = parseIn("shiny.mat", doc.dump(2), assets, m);
    EXPECT_TRUE(parsed.ok);
    EXPECT_TRUE(parsed.problems.empty()) << describe(parsed.problems);
    EXPECT_EQ(m.name, "shiny");
    ASSERT_TRUE(m.effect && m.effect->effect);
    EXPECT_EQ(m.effect->effect->name, "Test/Valid");
    EXPECT_EQ(value<glm::vec4>(m, "_Color"), glm::vec4(1, 0.5, 0.25, 1));  // opaque
    EXPECT_EQ(value<glm::vec4>(m, "_Offset"), glm::vec4(1, 2, 3, 0));      // direction
    EXPECT_FLOAT_EQ(value<float>(m, "_Shininess"), 0.3f);
    EXPECT_FLOAT_EQ(value<float>(m, "_Scale"), 4.0f);
    auto main = value<std::shared_ptr<Texture>>(m, "_MainTex");
    EXPECT_EQ(main->colorSpace, ColorSpace::Linear);
    EXPECT_EQ(main->faces.at(0).rgba[0], 5);
    auto env = value<std::shared_ptr<Texture>>(m, "_Env");
    EXPECT_EQ(env->kind, TextureKind::Cube);
    EXPECT_EQ(env->faces.size(), 6u);
    EXPECT_EQ(m.keywords, (KeywordSwitches{{"SHADOW", false}, {"NOSHADOW", true}}));
    EXPECT_GT(m.revision, 0u);
}

TEST(MaterialTest, ReparsingReplacesValuesAndKeepsTheObject) {
    AssetCache assets;
    Material m;
    parseIn("m.mat",
            Json{{"shader", validShader()},
                 {"properties", {{"_Scale", 2}}},
                 {"keywords", {{"SHADOW", true}}}}
                .dump(),
            assets, m);
    uint64_t first = m.revision;
    auto parsed = parseIn(
        "m.mat", Json{{"shader", validShader()}, {"properties", {{"_Shininess", 0.5}}}}.dump(),
        assets, m);
    EXPECT_TRUE(parsed.ok);
    EXPECT_FALSE(m.values.count("_Scale"));
    EXPECT_TRUE(m.values.count("_Shininess"));
    EXPECT_TRUE(m.keywords.empty());
    EXPECT_GT(m.revision, first);
}

TEST(MaterialTest, BrokenJsonKeepsTheLastGoodContents) {
    AssetCache assets;
    Material m;
    parseIn("m.mat", Json{{"shader", validShader()}, {"properties", {{"_Scale", 2}}}}.dump(),
            assets, m);
    auto effect = m.effect;
    auto parsed = parseIn("m.mat", "{ \"shader\": ", assets, m);
    EXPECT_FALSE(parsed.ok);
    EXPECT_EQ(codeSet(parsed.problems), std::set<std::string>{"material.bad_json"});
    EXPECT_EQ(m.effect, effect);
    EXPECT_TRUE(m.values.count("_Scale"));
}

// Hot reload asks again: a material replaced by a symlink out of the project after it loaded
// (a `git pull` of a hostile change) is not read; the problem quotes none of the target.
TEST(MaterialTest, AFileReplacedByASymlinkOutOfTheProjectIsNotReloaded) {
    AssetCache assets;
    std::string path = (testDir() / "m.mat").string();
    std::ofstream(path) << Json{{"shader", validShader()}}.dump();
    auto material = assets.material(path);
    ASSERT_TRUE(material->effect && material->effect->effect) << describe(assets.problems());
    fs::remove(path);
    fs::create_symlink("/etc/passwd", path);
    std::vector<std::string> reloaded;
    for (int i = 0; i < 50 && reloaded.empty(); ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        reloaded = assets.poll(std::chrono::milliseconds(0));
    }
    ASSERT_FALSE(reloaded.empty());
    EXPECT_EQ(codeSet(assets.problems()), std::set<std::string>{"path.outside_project"});
    for (const Diagnostic& d : assets.problems())
        EXPECT_EQ(d.format().find("root:"), std::string::npos);
    EXPECT_TRUE(material->effect && material->effect->effect);  // the last good one draws on
}

TEST(MaterialTest, BadJsonNamesLineAndColumn) {
    AssetCache assets;
    Material m;
    std::string text =
        "{\n    \"shader\": \"x.shader\",\n    \"properties\": { \"_A\": [1, 2 3] }\n}\n";
    auto parsed = parseIn("bad.mat", text, assets, m);
    ASSERT_EQ(parsed.problems.size(), 1u);
    const Diagnostic& d = parsed.problems[0];
    EXPECT_EQ(d.code, DiagnosticCode::MaterialBadJson);
    EXPECT_EQ(d.where.line, 3);
    EXPECT_EQ(d.where.column, 33);  // the `3` that should have been preceded by a comma
    EXPECT_EQ(d.sourceLine, "    \"properties\": { \"_A\": [1, 2 3] }");
}

TEST(MaterialTest, ProblemsPointAtTheirProperty) {
    AssetCache assets;
    Material m;
    std::string text = "{\n  \"shader\": \"" + validShader() +
                       "\",\n  \"properties\": {\n    \"_Scale\": 1,\n    \"_Nope\": 2,\n"
                       "    \"_Color\": \"red\"\n  }\n}\n";
    auto parsed = parseIn("m.mat", text, assets, m);
    EXPECT_TRUE(parsed.ok);  // still drawable
    ASSERT_EQ(parsed.problems.size(), 2u) << describe(parsed.problems);
    std::map<std::string, int> lines;
    for (const auto& d : parsed.problems) lines[std::string(codeName(d.code))] = d.where.line;
    EXPECT_EQ(lines["material.unknown_property"], 5);
    EXPECT_EQ(lines["material.bad_value"], 6);
    EXPECT_TRUE(m.values.count("_Scale"));
}

TEST(MaterialTest, RangeOutsideItsBoundsIsAWarning) {
    AssetCache assets;
    Material m;
    auto parsed = parseIn(
        "m.mat", Json{{"shader", validShader()}, {"properties", {{"_Shininess", 3}}}}.dump(),
        assets, m);
    ASSERT_EQ(parsed.problems.size(), 1u);
    EXPECT_EQ(parsed.problems[0].code, DiagnosticCode::MaterialBadValue);
    EXPECT_EQ(parsed.problems[0].severity, Severity::Warning);
}

TEST(MaterialTest, BuiltinShaderName) {
    AssetCache assets;
    Material m;
    auto parsed = parseIn("m.mat", R"({"shader": "builtin:Default"})", assets, m);
    EXPECT_EQ(m.effect, assets.builtinEffect("Default"));
    EXPECT_TRUE(parsed.ok) << describe(parsed.problems);
}

TEST(MaterialTest, BrokenEffectKeepsTheValuesItCan) {
    AssetCache assets;
    Material m;
    std::vector<Diagnostic> problems;
    std::string path = (kMaterialCorpus / "broken_shader.mat").string();
    EXPECT_FALSE(parseMaterial(loom::test::readText(path), path, assets, m, problems));
    EXPECT_EQ(codeSet(problems), std::set<std::string>{"material.bad_shader"});
    ASSERT_TRUE(m.effect);
    EXPECT_FALSE(m.effect->effect);
    EXPECT_EQ(value<glm::vec4>(m, "_Color"), glm::vec4(1, 0, 0, 1));
}

TEST(MaterialTest, AssetCacheLoadsTheValidCorpusMaterial) {
    AssetCache assets;
    auto m = assets.material((kMaterialCorpus / "valid" / "glossy.mat").string());
    ASSERT_TRUE(m && m->effect && m->effect->effect);
    EXPECT_TRUE(assets.problems().empty()) << describe(assets.problems());
    EXPECT_EQ(m->name, "glossy");
    auto env = value<std::shared_ptr<Texture>>(*m, "_Env");
    EXPECT_EQ(env->faces.size(), 6u);
    EXPECT_EQ(env->faces[0].width, 2);  // from an 8x6 cross
}

// [SECTION] Corpus
namespace {

std::vector<Diagnostic> loadCorpusMaterial(const fs::path& file) {
    AssetCache assets;
    Material m;
    std::vector<Diagnostic> problems;
    parseMaterial(loom::test::readText(file), file.string(), assets, m, problems);
    return problems;
}

}  // namespace

TEST(MaterialCorpus, EveryBrokenFileGivesExactlyItsListedCodes) {
    loom::test::expectListedCodes(kMaterialCorpus, 6, loadCorpusMaterial);
}

TEST(MaterialCorpus, EveryBrokenFileIsListed) {
    loom::test::expectListed(kMaterialCorpus,
                             loom::test::filesWithExtension(kMaterialCorpus, {".mat"}));
}

TEST(MaterialCorpus, ValidFilesHaveNoProblems) {
    int count = 0;
    for (const auto& entry : fs::directory_iterator(kMaterialCorpus / "valid")) {
        if (entry.path().extension() != ".mat") continue;
        ++count;
        auto problems = loadCorpusMaterial(entry.path());
        EXPECT_TRUE(problems.empty()) << entry.path() << ":\n" << describe(problems);
    }
    EXPECT_GT(count, 0);
}

// [SECTION] Effect importers (how graph materials reach the engine)
TEST(MaterialImporter, ASectionWithAnImporterBecomesTheMaterialsEffect) {
    static int calls = 0;
    registerEffectImporter("testgraph", [](const Json& section, const std::string& path,
                                           std::vector<Diagnostic>& problems) {
        ++calls;
        if (!section.contains("color")) {
            problems.push_back(makeDiagnostic(DiagnosticCode::MaterialBadValue, Severity::Error,
                                              path, "", 0, 0, "no color"));
            return std::optional<ImportedEffect>();
        }
        ImportedEffect imported;
        imported.properties = {{"_Tint", {0, 0, 1, 1}}};
        imported.text = std::string(
            "Shader \"Generated\" { Properties { _Tint (\"Tint\", Color) = (1, 1, 1, 1) }\n"
            "SubShader { Pass {\nGLSLPROGRAM\n#ifdef VERTEX\nvoid main() { gl_Position = "
            "vec4(0.0); }\n#endif\n#ifdef FRAGMENT\nout vec4 c;\nvoid main() { c = vec4(" +
            section["color"].get<std::string>() + "); }\n#endif\nENDGLSL\n} } }\n");
        return std::optional<ImportedEffect>(imported);
    });
    fs::path dir = testDir();
    std::ofstream(dir / "generated.mat")
        << R"({"testgraph": {"color": "1.0"}, "properties": {"_Tint": [1, 0, 0, 1]}})";
    AssetCache assets;
    auto material = assets.material((dir / "generated.mat").string());
    ASSERT_TRUE(material->effect);
    ASSERT_TRUE(material->effect->effect);
    EXPECT_EQ(material->effect->effect->name, "Generated");
    EXPECT_NE(material->effect->path.find("generated.mat#testgraph"), std::string::npos);
    EXPECT_EQ(std::get<glm::vec4>(material->values.at("_Tint")), glm::vec4(1, 0, 0, 1));
    EXPECT_FALSE(hasErrors(assets.problems()));
    EXPECT_EQ(calls, 1);
    // The importer's values are defaults: the file's own "properties" win over them.
    std::ofstream(dir / "defaults.mat") << R"({"testgraph": {"color": "1.0"}})";
    auto defaults = assets.material((dir / "defaults.mat").string());
    EXPECT_EQ(std::get<glm::vec4>(defaults->values.at("_Tint")), glm::vec4(0, 0, 1, 1));

    std::ofstream(dir / "broken.mat") << R"({"testgraph": {}})";
    AssetCache other;
    auto broken = other.material((dir / "broken.mat").string());
    EXPECT_FALSE(broken->effect);
    EXPECT_TRUE(hasErrors(other.problems()));
}

TEST(MaterialImporter, AGraphMaterialWithoutThePluginSaysSo) {
    fs::path dir = testDir();
    std::ofstream(dir / "graph.mat") << R"({"graph": {"nodes": []}})";
    AssetCache assets;
    assets.material((dir / "graph.mat").string());
    auto problems = assets.problems();
    ASSERT_FALSE(problems.empty());
    EXPECT_EQ(problems[0].code, DiagnosticCode::MaterialNoShader);
    EXPECT_NE(problems[0].message.find("shader graph plugin"), std::string::npos);
}

// [SECTION] Material instances (docs/materials.md, "Material instances")
namespace {

// Writes `json` as the file `name` in the test's folder; returns its path.
std::string writeMaterial(const std::string& name, const Json& json) {
    std::string path = (testDir() / name).string();
    std::ofstream(path) << json.dump(2);
    return path;
}

// Polls until `assets` reloads something (a changed stamp is seen within a second).
std::vector<std::string> pollUntilReloaded(AssetCache& assets) {
    std::vector<std::string> reloaded;
    for (int i = 0; i < 50 && reloaded.empty(); ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        reloaded = assets.poll(std::chrono::milliseconds(0));
    }
    return reloaded;
}

// Rewrites a file with a stamp later than its last one, so a poll sees the change at once.
void rewrite(const std::string& path, const Json& json) {
    fs::file_time_type before = fs::last_write_time(path);
    std::ofstream(path) << json.dump(2);
    fs::last_write_time(path, before + std::chrono::seconds(1));
}

}  // namespace

TEST(MaterialInstance, InheritsTheParentsEffectValuesAndKeywords) {
    AssetCache assets;
    writeMaterial("base.mat", {{"shader", validShader()},
                               {"properties", {{"_Color", {0, 1, 0}}, {"_Scale", 3}}},
                               {"keywords", {{"SHADOW", false}}}});
    std::string path =
        writeMaterial("red.mat", {{"parent", "base.mat"}, {"properties", {{"Color", {1, 0, 0}}}}});
    auto parent = assets.material((testDir() / "base.mat").string());
    uint64_t effectRevision = parent->effect->revision;
    auto instance = assets.material(path);
    EXPECT_TRUE(assets.problems().empty()) << describe(assets.problems());
    EXPECT_EQ(instance->effect, parent->effect);  // shared: nothing parsed or compiled for it
    EXPECT_EQ(parent->effect->revision, effectRevision);
    EXPECT_EQ(instance->parent, parent->path);
    EXPECT_EQ(value<glm::vec4>(*instance, "_Color"), glm::vec4(1, 0, 0, 1));  // by display name
    EXPECT_EQ(value<float>(*instance, "_Scale"), 3.0f);                       // inherited
    EXPECT_EQ(instance->keywords.at("SHADOW"), false);
    EXPECT_EQ(value<glm::vec4>(*parent, "_Color"), glm::vec4(0, 1, 0, 1));  // untouched
    ASSERT_EQ(assets.parentChain(*instance).size(), 1u);
    EXPECT_EQ(assets.parentChain(*instance)[0], parent);
    EXPECT_TRUE(assets.parentChain(*parent).empty());
}

TEST(MaterialInstance, AnInstanceOfAnInstanceOverridesItsKeywordsAndValues) {
    AssetCache assets;
    writeMaterial("base.mat", {{"shader", validShader()}, {"properties", {{"_Scale", 3}}}});
    writeMaterial("mid.mat", {{"parent", "base.mat"}, {"keywords", {{"SHADOW", false}}}});
    std::string path = writeMaterial(
        "top.mat",
        {{"parent", "mid.mat"}, {"keywords", {{"SHADOW", true}}}, {"properties", {{"_Scale", 5}}}});
    auto top = assets.material(path);
    EXPECT_TRUE(assets.problems().empty()) << describe(assets.problems());
    EXPECT_EQ(top->keywords.at("SHADOW"), true);
    EXPECT_EQ(value<float>(*top, "_Scale"), 5.0f);
    auto chain = assets.parentChain(*top);
    ASSERT_EQ(chain.size(), 2u);
    EXPECT_EQ(chain[0]->name, "mid");
    EXPECT_EQ(chain[1]->name, "base");
    EXPECT_EQ(top->effect, chain[1]->effect);
}

TEST(MaterialInstance, AnOverrideTheParentLacksIsAWarningAndIsKept) {
    AssetCache assets;
    writeMaterial("base.mat", {{"shader", validShader()}});
    Material m;
    auto parsed = parseIn(
        "odd.mat", Json{{"parent", "base.mat"}, {"properties", {{"_Gone", {1, 2, 3}}}}}.dump(),
        assets, m);
    EXPECT_TRUE(parsed.ok);
    ASSERT_EQ(codeSet(parsed.problems), std::set<std::string>{"material.unknown_property"});
    EXPECT_EQ(parsed.problems[0].severity, Severity::Warning);
    EXPECT_NE(parsed.problems[0].message.find("_Gone"), std::string::npos);
    EXPECT_FALSE(m.values.count("_Gone"));
    EXPECT_EQ(m.unknownOverrides.at("_Gone"), "[1,2,3]");
}

TEST(MaterialInstance, CyclesMissingAndOutsideParentsAreErrors) {
    AssetCache assets;
    std::string a = writeMaterial("a.mat", {{"parent", "b.mat"}});
    writeMaterial("b.mat", {{"parent", "a.mat"}});
    std::string self = writeMaterial("self.mat", {{"parent", "self.mat"}});
    std::string missing = writeMaterial("lost.mat", {{"parent", "nowhere.mat"}});
    std::string outside = writeMaterial("out.mat", {{"parent", "../../../x.mat"}});
    std::string shader = writeMaterial("both.mat", {{"parent", "a.mat"}, {"shader", "x.shader"}});
    auto codesOf = [&](const std::string& path) {
        AssetCache fresh;
        auto m = fresh.material(path);
        EXPECT_FALSE(m->effect) << path;
        std::set<std::string> codes;
        for (const Diagnostic& d : fresh.problems())
            if (d.where.file == m->path) codes.insert(std::string(codeName(d.code)));
        return codes;
    };
    EXPECT_EQ(codesOf(a), std::set<std::string>{"material.parent_cycle"});
    EXPECT_EQ(codesOf(self), std::set<std::string>{"material.parent_cycle"});
    EXPECT_EQ(codesOf(missing), std::set<std::string>{"material.parent_not_found"});
    EXPECT_EQ(codesOf(outside), std::set<std::string>{"path.outside_project"});
    EXPECT_EQ(codesOf(shader), std::set<std::string>{"material.bad_parent"});
    // Both ends of the cycle report it; neither reads the other for ever.
    auto m = assets.material(a);
    EXPECT_EQ(codeSet(assets.problems()), std::set<std::string>{"material.parent_cycle"});
    EXPECT_EQ(assets.problems().size(), 2u);
    EXPECT_TRUE(assets.parentChain(*m).size() <= 1u);
}

TEST(MaterialInstance, AParentWithErrorsIsABadParent) {
    AssetCache assets;
    writeMaterial("broken.mat", {{"shader", "missing.shader"}});
    Material m;
    auto parsed = parseIn("child.mat", Json{{"parent", "broken.mat"}}.dump(), assets, m);
    EXPECT_FALSE(parsed.ok);
    EXPECT_EQ(codeSet(parsed.problems), std::set<std::string>{"material.bad_parent"});
}

TEST(MaterialInstance, AChangeOfTheParentOnDiskReloadsTheInstance) {
    AssetCache assets;
    std::string base =
        writeMaterial("base.mat", {{"shader", validShader()}, {"properties", {{"_Scale", 3}}}});
    std::string path = writeMaterial("child.mat", {{"parent", "base.mat"}});
    std::string grandchild = writeMaterial("grandchild.mat", {{"parent", "child.mat"}});
    auto instance = assets.material(path);
    auto last = assets.material(grandchild);
    EXPECT_EQ(value<float>(*instance, "_Scale"), 3.0f);
    uint64_t revision = instance->revision;
    rewrite(base, {{"shader", validShader()}, {"properties", {{"_Scale", 7}}}});
    std::vector<std::string> reloaded = pollUntilReloaded(assets);
    EXPECT_EQ(reloaded.size(), 3u);
    EXPECT_GT(instance->revision, revision);
    EXPECT_EQ(value<float>(*instance, "_Scale"), 7.0f);
    EXPECT_EQ(value<float>(*last, "_Scale"), 7.0f);
    EXPECT_TRUE(assets.problems().empty()) << describe(assets.problems());
}

// [SECTION] Instance files as the editor writes them (engine/material_instance.h)
namespace {

const Property& propertyOf(const Material& m, const std::string& name) {
    const Property* p = m.effect->effect->findProperty(name);
    EXPECT_TRUE(p) << name;
    return *p;
}

std::string readText(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

TEST(InstanceFile, AnInstanceSavedUnchangedIsByteIdentical) {
    // What the editor's Create Material Instance writes, a file with overrides and keywords,
    // and the corpus's valid instance: each parsed and written again gives the same bytes.
    InstanceFile made = InstanceFile::of("silver.mat");
    EXPECT_EQ(made.text(), "{\n  \"parent\": \"silver.mat\",\n  \"properties\": {}\n}\n");
    std::vector<std::string> texts = {made.text(),
                                      readText(kMaterialCorpus / "valid/instance.mat")};
    texts.push_back(
        "{\n  \"parent\": \"a.mat\",\n  \"properties\": {\n    \"Main Color\": [0.8, 0.1, 0.1],\n"
        "    \"_MainTex\": {\"path\": \"../t.png\", \"linear\": true}\n  },\n  \"keywords\": {\n"
        "    \"SHADOW\": false\n  }\n}\n");
    for (const std::string& text : texts) {
        std::optional<InstanceFile> file = InstanceFile::parse(text);
        ASSERT_TRUE(file) << text;
        EXPECT_EQ(file->text(), text);
    }
    EXPECT_FALSE(InstanceFile::parse(R"({"shader": "x.shader"})"));  // no instance
    EXPECT_FALSE(InstanceFile::parse(R"({"parent": 3})"));
    EXPECT_FALSE(InstanceFile::parse("{\"parent\": \"a.mat\", \"properties\": ["));
    EXPECT_FALSE(InstanceFile::parse(std::string(100000, '[')));  // too deep: no recursion
}

TEST(InstanceFile, ChangingOneValueChangesOneLine) {
    AssetCache assets;
    writeMaterial("base.mat", {{"shader", validShader()}});
    auto parent = assets.material((testDir() / "base.mat").string());
    ASSERT_TRUE(parent->effect && parent->effect->effect);
    InstanceFile file = InstanceFile::of("base.mat");
    file.setOverride(propertyOf(*parent, "_Color"), numberArray({0.8f, 0.1f, 0.1f}), false);
    file.setOverride(propertyOf(*parent, "_Scale"), jsonNumber(2.5f), false);
    std::string before = file.text();
    EXPECT_NE(before.find("\"_Color\": [0.8, 0.1, 0.1]"), std::string::npos) << before;
    file.setOverride(propertyOf(*parent, "_Color"), numberArray({0.2f, 0.1f, 0.1f}), false);
    std::string after = file.text();
    std::istringstream a(before), b(after);
    int changed = 0, lines = 0;
    for (std::string x, y; std::getline(a, x) && std::getline(b, y); ++lines) changed += x != y;
    EXPECT_EQ(changed, 1);
    EXPECT_EQ(lines, 7);
    EXPECT_EQ(std::count(before.begin(), before.end(), '\n'),
              std::count(after.begin(), after.end(), '\n'));
    // The override kept its place and name: "Color" (the display name) is the same property.
    file.setOverride(propertyOf(*parent, "_Color"), numberArray({1, 1, 1}), true);
    EXPECT_LT(file.text().find("_Color"), file.text().find("_Scale"));
    EXPECT_EQ(file.text().find("\"Color\""), std::string::npos);
}

TEST(InstanceFile, RevertToParentGivesTheParentsValue) {
    AssetCache assets;
    writeMaterial("base.mat", {{"shader", validShader()},
                               {"properties", {{"_Color", {0, 1, 0}}, {"_Scale", 3}}}});
    std::string path = (testDir() / "child.mat").string();
    auto parent = assets.material((testDir() / "base.mat").string());
    InstanceFile file = InstanceFile::of("base.mat");
    file.setOverride(propertyOf(*parent, "_Color"), numberArray({1, 0, 0}), true);
    file.setOverride(propertyOf(*parent, "_Scale"), jsonNumber(9), false);
    ASSERT_TRUE(writeFileAtomically(path, file.text()));
    auto instance = assets.material(path);
    EXPECT_TRUE(assets.problems().empty()) << describe(assets.problems());
    EXPECT_EQ(value<glm::vec4>(*instance, "_Color"), glm::vec4(1, 0, 0, 1));
    EXPECT_EQ(value<float>(*instance, "_Scale"), 9.0f);
    EXPECT_TRUE(file.overrideOf(propertyOf(*parent, "_Color")));
    EXPECT_TRUE(file.revert(propertyOf(*parent, "_Color")));
    EXPECT_FALSE(file.revert(propertyOf(*parent, "_Color")));  // nothing left to revert
    EXPECT_FALSE(file.overrideOf(propertyOf(*parent, "_Color")));
    ASSERT_TRUE(writeFileAtomically(path, file.text()));
    std::vector<std::string> reloaded = assets.reloadNow(path);
    EXPECT_EQ(reloaded, std::vector<std::string>{instance->path});
    EXPECT_EQ(value<glm::vec4>(*instance, "_Color"), glm::vec4(0, 1, 0, 1));  // the parent's
    EXPECT_EQ(value<float>(*instance, "_Scale"), 9.0f);                       // still its own
    EXPECT_TRUE(assets.reloadNow((testDir() / "unknown.mat").string()).empty());
}

TEST(MaterialInstance, AParentChangedInMemoryShowsOnItsInstancesAtTheNextPoll) {
    // The graph editor sets its material's values in memory and writes the file itself
    // (AssetCache::wrote): the instances read the parent's values again all the same.
    AssetCache assets;
    writeMaterial("base.mat", {{"shader", validShader()}, {"properties", {{"_Scale", 3}}}});
    std::string path = writeMaterial("child.mat", {{"parent", "base.mat"}});
    std::string last = writeMaterial("grandchild.mat", {{"parent", "child.mat"}});
    auto child = assets.material(path), grandchild = assets.material(last);
    auto parent = assets.loadedMaterial((testDir() / "base.mat").string());
    ASSERT_TRUE(parent);
    parent->setFloat("_Scale", 7.0f);
    std::vector<std::string> reloaded = assets.poll(std::chrono::hours(1));
    EXPECT_EQ(reloaded.size(), 2u);
    EXPECT_EQ(value<float>(*child, "_Scale"), 7.0f);
    EXPECT_EQ(value<float>(*grandchild, "_Scale"), 7.0f);
    EXPECT_TRUE(assets.poll(std::chrono::hours(1)).empty());  // read once, not every frame
}
