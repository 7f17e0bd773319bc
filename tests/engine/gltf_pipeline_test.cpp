// glTF as the usual pipelines write it (docs/gltf.md, "Compressed and optimized files"): the
// content scenes compressed or optimized by the real tools at run time, in a scratch copy of
// the project (so that the scenes' `.mat` references resolve as in content/), then drawn by
// `loom render` at 640 x 360 and compared with the originals by PSNR.
//
//   gltfpack (Debian's, tools/deps.sh)        EXT_meshopt_compression (-cc), and -ke -noq
//   draco_transcoder (Debian's draco)         KHR_draco_mesh_compression
//   gltf-pipeline (npm, LOOM_GLTF_PIPELINE)   KHR_draco_mesh_compression (-d)
//
// A test whose tool is missing is skipped and names it. draco_transcoder keeps neither cameras
// nor extras: the test gives its output the original's cameras (by node name) and material
// extras (by material name) back, so that it is drawn from the same place with Loom's
// materials; the meshes are the tool's.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <functional>
#include <limits>
#include <sstream>

#include <sys/wait.h>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "engine/check.h"
#include "engine/image.h"
#include "engine/scene.h"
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

// The gltf-pipeline npm package's folder (…/node_modules/gltf-pipeline), with node; or "".
std::string gltfPipeline() {
    const char* package = std::getenv("LOOM_GLTF_PIPELINE");
    if (!package || !fs::exists(fs::path(package) / "bin" / "gltf-pipeline.js") ||
        !haveTool("node"))
        return "";
    return package;
}

// The @gltf-transform/cli npm package's folder (…/node_modules/@gltf-transform/cli), with node;
// or "".
std::string gltfTransform() {
    const char* package = std::getenv("LOOM_GLTF_TRANSFORM");
    if (!package || !fs::exists(fs::path(package) / "bin" / "cli.js") || !haveTool("node"))
        return "";
    return package;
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

// A .gltf's JSON, or a .glb's JSON chunk.
Json readJson(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (bytes.rfind("glTF", 0) != 0) return Json::parse(bytes);
    uint32_t length = 0;
    std::memcpy(&length, bytes.data() + 12, 4);
    return Json::parse(bytes.substr(20, length));
}

void writeJson(const fs::path& file, const Json& json) {
    std::ofstream(file) << json.dump(1);
}

bool mentions(const Json& list, const std::string& name) {
    return list.is_array() && std::find(list.begin(), list.end(), Json(name)) != list.end();
}

// `loom check` has no error for the file.
void expectNoErrors(const fs::path& file) {
    std::vector<Diagnostic> problems = checkFile(file.string());
    EXPECT_FALSE(hasErrors(problems)) << file << ":\n" << loom::test::describe(problems);
}

// draco_transcoder's output with the original's cameras and extras put back: the scenes',
// and the nodes' and materials' by name.
void restoreCamerasAndExtras(const fs::path& original, const fs::path& made) {
    Json source = readJson(original), out = readJson(made);
    if (source.contains("cameras")) out["cameras"] = source["cameras"];
    for (size_t s = 0; s < source["scenes"].size() && s < out["scenes"].size(); ++s)
        if (source["scenes"][s].contains("extras"))
            out["scenes"][s]["extras"] = source["scenes"][s]["extras"];
    for (const char* list : {"nodes", "materials"})
        for (const Json& item : source.value(list, Json::array()))
            for (Json& mine : out[list])
                if (mine.value("name", "") == item.value("name", ""))
                    for (const char* key : {"camera", "extras"})
                        if (item.contains(key)) mine[key] = item[key];
    writeJson(made, out);
}

// [SECTION] Compressed files
struct Compression {
    const char* name;
    const char* extension;  // what the file must then require
};

// A real tool's output from content scene `name`: `tool` makes it (its command given the
// original's and the output's paths; `fix` then runs on the output, when given), it requires
// `extension`, has no errors, and renders within 40 dB of the original.
void expectToolOutputWithin40Db(
    const std::string& name, const std::string& suffix, const char* extension,
    const std::function<std::string(const fs::path&, const fs::path&)>& tool,
    const std::function<void(const fs::path&, const fs::path&)>& fix = nullptr) {
    fs::path scenes = project() / "scenes";
    fs::path original = scenes / (name + ".gltf");
    fs::path made = scenes / (name + suffix);
    ASSERT_EQ(run(tool(original, made)), 0);
    if (fix) fix(original, made);
    EXPECT_TRUE(mentions(readJson(made)["extensionsRequired"], extension));
    expectNoErrors(made);
    double db = loom::test::psnr(render(original), render(made));
    ::testing::Test::RecordProperty("psnr_db", std::to_string(db));
    EXPECT_GE(db, 40.0) << name;
}

class MeshoptScene : public ::testing::TestWithParam<const char*> {};
class TransformScene : public ::testing::TestWithParam<const char*> {};
class DracoScene : public ::testing::TestWithParam<const char*> {};

}  // namespace

// gltfpack -cc: EXT_meshopt_compression with its filters, over KHR_mesh_quantization.
TEST_P(MeshoptScene, GltfpackCcRendersWithin40DbOfTheOriginal) {
    if (!haveTool("gltfpack")) GTEST_SKIP() << "gltfpack is not installed (tools/deps.sh)";
    expectToolOutputWithin40Db(GetParam(), "-meshopt.gltf", "EXT_meshopt_compression",
                               [](const fs::path& in, const fs::path& out) {
                                   return "gltfpack -i '" + in.string() + "' -o '" + out.string() +
                                          "' -cc -ke";
                               });
}

// draco_transcoder (Debian's draco): KHR_draco_mesh_compression at its default quantization.
TEST_P(DracoScene, DracoTranscoderRendersWithin40DbOfTheOriginal) {
    if (!haveTool("draco_transcoder"))
        GTEST_SKIP() << "draco_transcoder is not installed (Debian's draco, tools/deps.sh)";
    expectToolOutputWithin40Db(
        GetParam(), "-draco.gltf", "KHR_draco_mesh_compression",
        [](const fs::path& in, const fs::path& out) {
            return "draco_transcoder -i '" + in.string() + "' -o '" + out.string() + "'";
        },
        restoreCamerasAndExtras);
}

// gltf-pipeline -d (npm, where node is): Draco as three.js pipelines write it, into a .glb.
TEST_P(DracoScene, GltfPipelineDracoRendersWithin40DbOfTheOriginal) {
    std::string package = gltfPipeline();
    if (package.empty())
        GTEST_SKIP() << "set LOOM_GLTF_PIPELINE to the gltf-pipeline npm package, with node";
    expectToolOutputWithin40Db(GetParam(), "-pipeline.glb", "KHR_draco_mesh_compression",
                               [&](const fs::path& in, const fs::path& out) {
                                   return "node '" + package + "/bin/gltf-pipeline.js' -i '" +
                                          in.string() + "' -o '" + out.string() + "' -d";
                               });
}

// gltf-transform optimize (npm, where node is), as web pipelines run it: dedup, flatten, join,
// weld, simplify, prune, meshopt compression, its images embedded. What a stand-in names keeps
// its UVs through prune, so the Loom materials draw as they did.
TEST_P(TransformScene, GltfTransformOptimizeRendersWithin40DbOfTheOriginal) {
    std::string package = gltfTransform();
    if (package.empty())
        GTEST_SKIP() << "set LOOM_GLTF_TRANSFORM to the @gltf-transform/cli npm package, with node";
    expectToolOutputWithin40Db(GetParam(), "-transformed.glb", "EXT_meshopt_compression",
                               [&](const fs::path& in, const fs::path& out) {
                                   return "node '" + package + "/bin/cli.js' optimize '" +
                                          in.string() + "' '" + out.string() +
                                          "' --compress meshopt --texture-compress false";
                               });
}

// gltfpack flattens the node hierarchy (docs/gltf.md): at 40 dB, the scenes it leaves alike
// (not magnify, whose graph reads object-space position; not shadows, whose ward-sphere.mat makes
// its anisotropic tangents from UVs that gltfpack drops, its stand-in having no texture).
INSTANTIATE_TEST_SUITE_P(Content, MeshoptScene,
                         ::testing::Values("lights", "effects", "entrance", "ship"));
INSTANTIATE_TEST_SUITE_P(Content, TransformScene,
                         ::testing::Values("lights", "effects", "entrance", "ship"));
INSTANTIATE_TEST_SUITE_P(Content, DracoScene,
                         ::testing::Values("lights", "entrance", "shadows", "magnify", "ship"));

// [SECTION] Saving a compressed scene
namespace {

std::string bytesOf(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::unique_ptr<Scene> loadScene(const fs::path& file, AssetCache& assets) {
    std::vector<Diagnostic> problems;
    auto scene = loadGltfScene(file.string(), assets, problems);
    EXPECT_FALSE(hasErrors(problems)) << file << ":\n" << loom::test::describe(problems);
    return scene;
}

bool save(const Scene& scene, const fs::path& file) {
    std::vector<Diagnostic> problems;
    bool ok = saveGltfScene(scene, file.string(), problems);
    EXPECT_TRUE(ok) << file << ":\n" << loom::test::describe(problems);
    return ok;
}

// The Khronos validator's error count for `file` (-1 when it could not say), with
// LOOM_GLTF_VALIDATOR set as for tests/engine/khronos_validate.js; nullopt without it.
std::optional<int> khronosErrors(const fs::path& file) {
    const char* package = std::getenv("LOOM_GLTF_VALIDATOR");
    if (!package || !fs::exists(fs::path(package) / "package.json") || !haveTool("node"))
        return std::nullopt;
    std::string command = "node '" +
                          (fs::path(LOOM_TEST_DIR) / "engine" / "khronos_validate.js").string() +
                          "' '" + file.string() + "'";
    FILE* out = popen(command.c_str(), "r");
    char line[8192] = {};
    int errors = -1;
    if (out && std::fgets(line, sizeof line, out)) {
        std::string text = line;
        size_t space = text.find(' ');
        if (space != std::string::npos) errors = std::atoi(text.c_str() + space + 1);
    }
    if (out) pclose(out);
    return errors;
}

// A compressed file from a tool, loaded and saved unchanged: the same document (Loom's layout
// is its own, so the first save changes the text; it gives Loom's materials their stand-ins,
// with their images and textures: all else is as it was), its buffers untouched, and saved
// again the same bytes.
void expectUnchangedSaveKeepsTheFile(const fs::path& file, const fs::path& bin) {
    std::string binBefore = bytesOf(bin);
    auto withoutMaterials = [](Json document) {
        for (const char* key : {"materials", "images", "textures"}) document.erase(key);
        return document;
    };
    Json before = readJson(file);
    AssetCache assets;
    auto scene = loadScene(file, assets);
    ASSERT_TRUE(scene && save(*scene, file));
    EXPECT_EQ(withoutMaterials(readJson(file)), withoutMaterials(before)) << file;
    EXPECT_EQ(readJson(file)["materials"].size(), before["materials"].size()) << file;
    EXPECT_EQ(bytesOf(bin), binBefore) << bin;
    std::string saved = bytesOf(file);
    AssetCache again;
    auto reloaded = loadScene(file, again);
    ASSERT_TRUE(reloaded && save(*reloaded, file));
    EXPECT_EQ(bytesOf(file), saved) << file;
    if (std::optional<int> errors = khronosErrors(file)) {
        EXPECT_EQ(*errors, 0) << file;
    }
}

}  // namespace

TEST(CompressedSave, AMeshoptSceneSavedUnchangedKeepsItsDocumentAndItsBuffers) {
    if (!haveTool("gltfpack")) GTEST_SKIP() << "gltfpack is not installed (tools/deps.sh)";
    fs::path scenes = project() / "scenes";
    fs::path packed = scenes / "lights-meshopt.gltf";
    ASSERT_EQ(run("gltfpack -i '" + (scenes / "lights.gltf").string() + "' -o '" + packed.string() +
                  "' -cc -ke"),
              0);
    expectUnchangedSaveKeepsTheFile(packed, scenes / "lights-meshopt.bin");
}

// An edited mesh is written plainly (into <stem>.editor.bin), the others stay compressed.
TEST(CompressedSave, ADracoSceneKeepsItsCompressedMeshesAndWritesAnEditedOnePlainly) {
    if (!haveTool("draco_transcoder"))
        GTEST_SKIP() << "draco_transcoder is not installed (Debian's draco, tools/deps.sh)";
    fs::path scenes = project() / "scenes";
    fs::path packed = scenes / "entrance-draco.gltf";
    ASSERT_EQ(run("draco_transcoder -i '" + (scenes / "entrance.gltf").string() + "' -o '" +
                  packed.string() + "'"),
              0);
    restoreCamerasAndExtras(scenes / "entrance.gltf", packed);
    expectUnchangedSaveKeepsTheFile(packed, scenes / "entrance-draco.bin");

    AssetCache assets;
    auto scene = loadScene(packed, assets);
    ASSERT_TRUE(scene);
    NodeId floor = scene->find("Floor");
    ASSERT_NE(floor, kNoNode);
    Mesh& mesh = *scene->node(floor).renderers.at(0).mesh;
    glm::vec3 raised = mesh.vertices[0].position + glm::vec3(0.0f, 0.5f, 0.0f);
    mesh.vertices[0].position = raised;
    ++mesh.revision;
    fs::path edited = scenes / "entrance-edited.gltf";
    ASSERT_TRUE(save(*scene, edited));
    Json document = readJson(edited);
    size_t compressed = 0;
    for (const Json& m : document["meshes"])
        for (const Json& p : m["primitives"])
            compressed +=
                p.contains("extensions") && p["extensions"].contains("KHR_draco_mesh_compression");
    long long floorMesh = -1;
    for (const Json& node : document["nodes"])
        if (node.value("name", "") == "Floor") floorMesh = node["mesh"].get<long long>();
    ASSERT_GE(floorMesh, 0);
    EXPECT_FALSE(document["meshes"][size_t(floorMesh)]["primitives"][0].contains("extensions"));
    EXPECT_EQ(compressed, document["meshes"].size() - 1);
    AssetCache again;
    auto reloaded = loadScene(edited, again);
    ASSERT_TRUE(reloaded);
    const Mesh& back = *reloaded->node(reloaded->find("Floor")).renderers.at(0).mesh;
    EXPECT_NEAR(glm::distance(back.vertices[0].position, raised), 0.0f, 1e-6f);
    expectNoErrors(edited);
    if (std::optional<int> errors = khronosErrors(edited)) {
        EXPECT_EQ(*errors, 0) << edited;
    }
}

// [SECTION] What a material reads, the mesh must have
// What `loom check FILE` prints, and its exit status.
std::pair<int, std::string> loomCheck(const fs::path& file) {
    std::string command = std::string(LOOM_COMMAND) + " check '" + file.string() + "' 2>&1";
    FILE* out = popen(command.c_str(), "r");
    std::string text;
    char buffer[4096];
    while (out && std::fgets(buffer, sizeof buffer, out)) text += buffer;
    int status = out ? pclose(out) : -1;
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text};
}

// The entrance as an optimizer that saw the floor's material untextured leaves it: the floor
// without TEXCOORD_0. stone-floor.mat samples its textures with them.
TEST(MaterialReads, AFloorThatLostItsUvsIsAWarningNamingFloorItsMaterialAndTexcoord0) {
    fs::path scenes = project() / "scenes";
    Json scene = readJson(scenes / "entrance.gltf");
    ASSERT_EQ(scene["meshes"][0]["name"], "Floor");
    scene["meshes"][0]["primitives"][0]["attributes"].erase("TEXCOORD_0");
    fs::path file = scenes / "entrance-no-floor-uvs.gltf";
    writeJson(file, scene);
    auto [status, output] = loomCheck(file);
    EXPECT_EQ(status, 0) << output;  // a warning: the floor still draws
    std::istringstream lines(output);
    bool named = false;
    for (std::string line; std::getline(lines, line);)
        named = named || (line.find("warning") != std::string::npos &&
                          line.find("\"Floor\"") != std::string::npos &&
                          line.find("stone-floor.mat") != std::string::npos &&
                          line.find("TEXCOORD_0") != std::string::npos &&
                          line.find("[gltf.missing_attribute]") != std::string::npos);
    EXPECT_TRUE(named) << output;
    // The scene as it is reads what its meshes have.
    std::vector<Diagnostic> problems = checkFile((scenes / "entrance.gltf").string());
    EXPECT_EQ(loom::test::codeSet(problems).count("gltf.missing_attribute"), 0u)
        << loom::test::describe(problems);
}

// The pillars and the pedestal are drawn with a glTF material of their own (Concrete: the
// Default effect, no texture), so their UVs are read by nothing that shows: an optimizer drops
// them (gltfpack did) and the scene must draw as before. Tangents are still made, perpendicular to
// the normal; the Default effect's tangent frame used to turn a +X face's default +X tangent into
// NaN and draw it black (27.6 dB against the original).
TEST(MaterialReads, UntexturedMeshesThatLostTheirUvsDrawAsBefore) {
    fs::path scenes = project() / "scenes";
    Json scene = readJson(scenes / "entrance.gltf");
    int stripped = 0;
    for (Json& mesh : scene["meshes"])
        if (mesh["name"] == "Pillar Left" || mesh["name"] == "Pillar Right" ||
            mesh["name"] == "Pedestal") {
            mesh["primitives"][0]["attributes"].erase("TEXCOORD_0");
            ++stripped;
        }
    ASSERT_EQ(stripped, 3);
    fs::path file = scenes / "entrance-no-pillar-uvs.gltf";
    writeJson(file, scene);
    Image original = render(scenes / "entrance.gltf");
    Image withoutUvs = render(file);
    EXPECT_EQ(loom::test::psnr(original, withoutUvs), std::numeric_limits<double>::infinity());
}

// [SECTION] KHR_texture_transform and KHR_materials_emissive_strength
namespace {

std::string base64(const std::string& bytes) {
    static const char* kDigits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (size_t i = 0; i < bytes.size(); i += 3) {
        size_t n = std::min<size_t>(3, bytes.size() - i);
        uint32_t v = 0;
        for (size_t k = 0; k < 3; ++k) v = v << 8 | (k < n ? uint8_t(bytes[i + k]) : 0u);
        for (size_t k = 0; k < 4; ++k) out += k <= n ? kDigits[(v >> (18 - 6 * k)) & 63] : '=';
    }
    return out;
}

// A 2 x 2 quad facing an orthographic camera, drawn with glTF material `material` (the
// brick texture as its base colour, when the material names texture 0), UVs `uvs` (4 pairs).
Json quadScene(const std::vector<float>& uvs, const Json& material) {
    std::vector<float> positions{-1, -1, 0, 1, -1, 0, -1, 1, 0, 1, 1, 0};
    std::vector<float> normals{0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
    std::vector<uint16_t> indices{0, 1, 2, 2, 1, 3};
    std::string bytes;
    auto put = [&](const void* data, size_t size) {
        bytes.append(static_cast<const char*>(data), size);
    };
    put(positions.data(), 48);
    put(normals.data(), 48);
    put(uvs.data(), 32);
    put(indices.data(), 12);
    Json views = Json::array();
    for (auto [offset, length] : {std::pair{0, 48}, {48, 48}, {96, 32}, {128, 12}})
        views.push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", length}});
    return {
        {"asset", {{"version", "2.0"}}},
        {"scene", 0},
        {"scenes", {{{"nodes", {0, 1, 2}}}}},
        {"nodes",
         {{{"name", "Quad"}, {"mesh", 0}},
          {{"name", "Camera"}, {"translation", {0, 0, 3}}, {"camera", 0}},
          {{"name", "Sun"},
           {"translation", {0, 0, 3}},
           {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}}}},
        {"extensionsUsed",
         {"KHR_lights_punctual", "KHR_texture_transform", "KHR_materials_emissive_strength"}},
        {"extensions",
         {{"KHR_lights_punctual", {{"lights", {{{"type", "directional"}, {"intensity", 3.0}}}}}}}},
        {"cameras",
         {{{"type", "orthographic"},
           {"orthographic", {{"xmag", 1.2}, {"ymag", 1.2}, {"znear", 0.1}, {"zfar", 10}}}}}},
        {"meshes",
         {{{"primitives",
            {{{"attributes", {{"POSITION", 0}, {"NORMAL", 1}, {"TEXCOORD_0", 2}}},
              {"indices", 3},
              {"material", 0}}}}}}},
        {"materials", {material}},
        {"images", {{{"uri", "../textures/brick-color.png"}}}},
        {"textures", {{{"source", 0}}}},
        {"accessors",
         {{{"bufferView", 0},
           {"componentType", 5126},
           {"count", 4},
           {"type", "VEC3"},
           {"min", {-1, -1, 0}},
           {"max", {1, 1, 0}}},
          {{"bufferView", 1}, {"componentType", 5126}, {"count", 4}, {"type", "VEC3"}},
          {{"bufferView", 2}, {"componentType", 5126}, {"count", 4}, {"type", "VEC2"}},
          {{"bufferView", 3}, {"componentType", 5123}, {"count", 6}, {"type", "SCALAR"}}}},
        {"bufferViews", views},
        {"buffers",
         {{{"byteLength", bytes.size()},
           {"uri", "data:application/octet-stream;base64," + base64(bytes)}}}}};
}

const std::vector<float> kQuadUvs{0, 1, 1, 1, 0, 0, 1, 0};

}  // namespace

// The base colour texture with offset, rotation and scale draws as the same quad with its UVs
// moved by that transform (T * R * S, counter-clockwise), and not as the untransformed one.
TEST(TextureTransform, ATransformedTextureDrawsAsItsUvsTransformedInTheMesh) {
    fs::path scenes = project() / "scenes";
    const float ox = 0.25f, oy = 0.1f, rotation = 0.3f, sx = 2.0f, sy = 1.5f;
    Json transform = {{"offset", {ox, oy}}, {"rotation", rotation}, {"scale", {sx, sy}}};
    Json textured = {{"pbrMetallicRoughness",
                      {{"baseColorTexture",
                        {{"index", 0}, {"extensions", {{"KHR_texture_transform", transform}}}}}}}};
    writeJson(scenes / "transformed.gltf", quadScene(kQuadUvs, textured));
    std::vector<float> moved;
    float c = std::cos(rotation), s = std::sin(rotation);
    for (size_t i = 0; i < kQuadUvs.size(); i += 2) {
        float u = kQuadUvs[i], v = kQuadUvs[i + 1];
        moved.push_back(c * sx * u + s * sy * v + ox);
        moved.push_back(-s * sx * u + c * sy * v + oy);
    }
    Json plain = {{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}};
    writeJson(scenes / "baked.gltf", quadScene(moved, plain));
    writeJson(scenes / "untransformed.gltf", quadScene(kQuadUvs, plain));
    expectNoErrors(scenes / "transformed.gltf");
    Image transformed = render(scenes / "transformed.gltf");
    EXPECT_GE(loom::test::psnr(render(scenes / "baked.gltf"), transformed), 40.0);
    EXPECT_LT(loom::test::psnr(render(scenes / "untransformed.gltf"), transformed), 25.0);
}

// emissiveFactor x emissiveStrength: a factor of 0.2 at strength 4 glows as 0.8 does (on a
// black surface, so that only the emission shows).
TEST(TextureTransform, EmissiveStrengthScalesTheEmissiveFactor) {
    fs::path scenes = project() / "scenes";
    auto glowing = [](Json factor, std::optional<double> strength) {
        Json material = {{"pbrMetallicRoughness", {{"baseColorFactor", {0, 0, 0, 1}}}},
                         {"emissiveFactor", factor}};
        if (strength)
            material["extensions"] = {
                {"KHR_materials_emissive_strength", {{"emissiveStrength", *strength}}}};
        return material;
    };
    writeJson(scenes / "strong.gltf", quadScene(kQuadUvs, glowing({0.2, 0.1, 0.05}, 4.0)));
    writeJson(scenes / "bright.gltf", quadScene(kQuadUvs, glowing({0.8, 0.4, 0.2}, {})));
    writeJson(scenes / "weak.gltf", quadScene(kQuadUvs, glowing({0.2, 0.1, 0.05}, {})));
    expectNoErrors(scenes / "strong.gltf");
    Image image = render(scenes / "strong.gltf");
    EXPECT_LE(loom::test::maxChannelDifference(render(scenes / "bright.gltf"), image), 1);
    EXPECT_LT(loom::test::psnr(render(scenes / "weak.gltf"), image), 30.0);
}

// [SECTION] Materials other tools can see
// Every glTF material of a content scene that names a `.mat` carries the PBR stand-in a save
// derives from it: stripped of its stand-ins, images and textures, the entrance saves back to
// the committed file, byte for byte.
TEST(StandIns, ASaveDerivesEachLoomMaterialsStandInAsTheContentHasIt) {
    fs::path scenes = project() / "scenes";
    fs::path file = scenes / "entrance.gltf";
    std::string committed = bytesOf(file);
    // In the file's own key order, which a save keeps.
    nlohmann::ordered_json scene = nlohmann::ordered_json::parse(committed);
    size_t stripped = 0;
    for (auto& material : scene["materials"])
        if (material.contains("extras") && material["extras"].contains("material")) {
            ASSERT_TRUE(material.contains("pbrMetallicRoughness"));
            material.erase("pbrMetallicRoughness");
            material.erase("normalTexture");
            material.erase("alphaMode");
            ++stripped;
        }
    EXPECT_EQ(stripped, 4u);
    scene.erase("images");
    scene.erase("textures");
    std::ofstream(file) << scene.dump(1);
    AssetCache assets;
    auto loaded = loadScene(file, assets);
    ASSERT_TRUE(loaded && save(*loaded, file));
    EXPECT_EQ(bytesOf(file), committed);
    // What the stand-ins say: the floor's stone textures, the steel's colour, blended glass.
    Json saved = readJson(file);
    auto uriOf = [&](const Json& info) {
        return saved["images"]
                    [saved["textures"][info["index"].get<size_t>()]["source"].get<size_t>()]["uri"]
                        .get<std::string>();
    };
    const Json& floor = saved["materials"][0];
    EXPECT_EQ(uriOf(floor["pbrMetallicRoughness"]["baseColorTexture"]),
              "../textures/stone-color.png");
    EXPECT_EQ(uriOf(floor["normalTexture"]), "../textures/stone-normal.png");
    const Json& steel = saved["materials"][1]["pbrMetallicRoughness"]["baseColorFactor"];
    EXPECT_NEAR(steel[0].get<double>(), 0.32, 1e-6);
    EXPECT_EQ(saved["materials"][2].value("alphaMode", ""), "BLEND");
    if (std::optional<int> errors = khronosErrors(file)) {
        EXPECT_EQ(*errors, 0) << file;
    }
}

namespace {

// What gltfpack -ke (keep extras; `extra` its other flags) makes of a Loom-saved content scene,
// against the original at 640 x 360. The bar is 30 dB; magnify falls short for a reason of
// gltfpack's, not Loom's (docs/gltf.md, "What the tools make of the content scenes"): it bakes
// every mesh drawn once into world space and merges the nodes, so magnify's graph, which reads
// object-space position, scales its shapes about the scene's origin instead of their own centres.
// With -kn (named nodes kept) it is within the bar (PackedScene.Gltfpack...KeepingNamedNodes).
double packedPsnr(const std::string& name, const std::string& extra) {
    fs::path scenes = project() / "scenes";
    fs::path original = scenes / (name + ".gltf");
    fs::path packed = scenes / (name + "-packed.gltf");
    EXPECT_EQ(
        run("gltfpack -i '" + original.string() + "' -o '" + packed.string() + "' -ke " + extra),
        0);
    expectNoErrors(packed);
    return loom::test::psnr(render(original), render(packed));
}

double packedBar(const std::string& name) {
    return name == "magnify" ? 18.0 : 30.0;
}

class PackedScene : public ::testing::TestWithParam<const char*> {};

}  // namespace

TEST_P(PackedScene, GltfpackKeNoqRendersWithin30DbOfTheOriginal) {
    if (!haveTool("gltfpack")) GTEST_SKIP() << "gltfpack is not installed (tools/deps.sh)";
    double db = packedPsnr(GetParam(), "-noq");
    RecordProperty("psnr_db", std::to_string(db));
    std::printf("gltfpack -ke -noq %s: %.1f dB\n", GetParam(), db);
    EXPECT_GE(db, packedBar(GetParam())) << GetParam();
}

// gltfpack merges the entrance's nodes into one and drops their extras, the glass doors'
// castShadows: false with them; the glass door's glTF material says it too (Loom writes it where
// no object drawn with the material casts) and gltfpack keeps a material's extras. Without it the
// doors shadowed the lobby behind them (33 dB).
TEST(PackedScene, GltfpackKeepsTheGlassDoorsFromCastingShadows) {
    if (!haveTool("gltfpack")) GTEST_SKIP() << "gltfpack is not installed (tools/deps.sh)";
    fs::path scenes = project() / "scenes";
    fs::path packed = scenes / "entrance-packed.gltf";
    ASSERT_EQ(run("gltfpack -i '" + (scenes / "entrance.gltf").string() + "' -o '" +
                  packed.string() + "' -ke -noq"),
              0);
    double db = loom::test::psnr(render(scenes / "entrance.gltf"), render(packed));
    std::printf("gltfpack -ke -noq entrance: %.1f dB\n", db);
    EXPECT_GE(db, 45.0);
    AssetCache assets;
    auto scene = loadScene(packed, assets);
    ASSERT_TRUE(scene);
    int glass = 0, others = 0;
    for (const Node& n : scene->nodes)
        for (const MeshRenderer& r : n.renderers) {
            bool isGlass = r.material && fs::path(r.material->path).filename() == "glass-door.mat";
            EXPECT_EQ(r.castShadows, !isGlass)
                << n.name << " " << (r.material ? r.material->path : "");
            ++(isGlass ? glass : others);
        }
    EXPECT_GT(glass, 0);
    EXPECT_GT(others, 0);
}

// The glass door's material says castShadows: false only while no object drawn with it casts:
// a door set to cast drops it (the node says so itself), both set back bring it back, and the
// file reads back as it was saved.
TEST(MaterialShadowFlags, AMaterialSaysItCastsNoShadowsOnlyWhileNoObjectWithItDoes) {
    fs::path file = project() / "scenes" / "entrance.gltf";
    auto glassFlag = [&] {
        Json document = readJson(file);
        for (const Json& m : document["materials"])
            if (m["name"] == "Glass Door")
                return m.contains("extras") && m["extras"].contains("castShadows")
                           ? m["extras"]["castShadows"].dump()
                           : std::string("absent");
        return std::string("no glass");
    };
    ASSERT_EQ(glassFlag(), "false");
    auto setDoor = [&](const char* name, bool casts) {
        AssetCache assets;
        auto scene = loadScene(file, assets);
        ASSERT_TRUE(scene);
        NodeId door = scene->find(name);
        ASSERT_NE(door, kNoNode);
        for (MeshRenderer& r : scene->node(door).renderers) r.castShadows = casts;
        ASSERT_TRUE(save(*scene, file));
        AssetCache again;
        auto reloaded = loadScene(file, again);
        ASSERT_TRUE(reloaded);
        EXPECT_EQ(reloaded->node(reloaded->find(name)).renderers.at(0).castShadows, casts);
    };
    std::string before = bytesOf(file);
    setDoor("Glass Door Left", true);
    EXPECT_EQ(glassFlag(), "absent");
    setDoor("Glass Door Left", false);
    EXPECT_EQ(glassFlag(), "false");
    EXPECT_EQ(bytesOf(file), before);
}

// gltfpack -kn keeps the named nodes, and with them each mesh in its own object space: magnify's
// graph then scales each shape about its own centre again, as in the original.
TEST(PackedScene, GltfpackKeepingNamedNodesKeepsMagnifysObjectSpace) {
    if (!haveTool("gltfpack")) GTEST_SKIP() << "gltfpack is not installed (tools/deps.sh)";
    double db = packedPsnr("magnify", "-kn -noq");
    RecordProperty("psnr_db", std::to_string(db));
    std::printf("gltfpack -ke -kn -noq magnify: %.1f dB\n", db);
    EXPECT_GE(db, 40.0);
}

// gltfpack's default quantization: positions and normals in fewer bits, UVs quantized with a
// KHR_texture_transform on the stand-in's textures that the loader applies to the `.mat`'s UVs.
TEST_P(PackedScene, GltfpackKeQuantizedRendersCloseToTheOriginal) {
    if (!haveTool("gltfpack")) GTEST_SKIP() << "gltfpack is not installed (tools/deps.sh)";
    double db = packedPsnr(GetParam(), "");
    RecordProperty("psnr_db", std::to_string(db));
    std::printf("gltfpack -ke %s: %.1f dB\n", GetParam(), db);
    EXPECT_GE(db, packedBar(GetParam())) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(Content, PackedScene,
                         ::testing::Values("effects", "entrance", "lights", "magnify", "shadows",
                                           "ship", "shadow-resting-directional",
                                           "shadow-resting-point", "shadow-resting-spot",
                                           "shadow-sphere-directional", "shadow-sphere-point",
                                           "shadow-sphere-spot", "shadow-wall-directional",
                                           "shadow-wall-point", "shadow-wall-spot"));
