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

class MeshoptScene : public ::testing::TestWithParam<const char*> {};
class DracoScene : public ::testing::TestWithParam<const char*> {};

}  // namespace

// gltfpack -cc: EXT_meshopt_compression with its filters, over KHR_mesh_quantization.
TEST_P(MeshoptScene, GltfpackCcRendersWithin40DbOfTheOriginal) {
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

// draco_transcoder (Debian's draco): KHR_draco_mesh_compression at its default quantization.
TEST_P(DracoScene, DracoTranscoderRendersWithin40DbOfTheOriginal) {
    if (!haveTool("draco_transcoder"))
        GTEST_SKIP() << "draco_transcoder is not installed (Debian's draco, tools/deps.sh)";
    fs::path scenes = project() / "scenes";
    fs::path original = scenes / (std::string(GetParam()) + ".gltf");
    fs::path packed = scenes / (std::string(GetParam()) + "-draco.gltf");
    ASSERT_EQ(run("draco_transcoder -i '" + original.string() + "' -o '" + packed.string() + "'"),
              0);
    restoreCamerasAndExtras(original, packed);
    EXPECT_TRUE(mentions(readJson(packed)["extensionsRequired"], "KHR_draco_mesh_compression"));
    expectNoErrors(packed);
    double db = loom::test::psnr(render(original), render(packed));
    RecordProperty("psnr_db", std::to_string(db));
    EXPECT_GE(db, 40.0) << GetParam();
}

// gltf-pipeline -d (npm, where node is): Draco as three.js pipelines write it, into a .glb.
TEST_P(DracoScene, GltfPipelineDracoRendersWithin40DbOfTheOriginal) {
    std::string package = gltfPipeline();
    if (package.empty())
        GTEST_SKIP() << "set LOOM_GLTF_PIPELINE to the gltf-pipeline npm package, with node";
    fs::path scenes = project() / "scenes";
    fs::path original = scenes / (std::string(GetParam()) + ".gltf");
    fs::path packed = scenes / (std::string(GetParam()) + "-pipeline.glb");
    ASSERT_EQ(run("node '" + package + "/bin/gltf-pipeline.js' -i '" + original.string() +
                  "' -o '" + packed.string() + "' -d"),
              0);
    EXPECT_TRUE(mentions(readJson(packed)["extensionsRequired"], "KHR_draco_mesh_compression"));
    expectNoErrors(packed);
    double db = loom::test::psnr(render(original), render(packed));
    RecordProperty("psnr_db", std::to_string(db));
    EXPECT_GE(db, 40.0) << GetParam();
}

// gltfpack drops the texture coordinates of materials it sees untextured: lights' materials
// are glTF's own.
INSTANTIATE_TEST_SUITE_P(Content, MeshoptScene, ::testing::Values("lights"));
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
// is its own, so the first save changes the text, not the JSON), its buffers untouched, and
// saved again the same bytes.
void expectUnchangedSaveKeepsTheFile(const fs::path& file, const fs::path& bin) {
    std::string binBefore = bytesOf(bin);
    Json before = readJson(file);
    AssetCache assets;
    auto scene = loadScene(file, assets);
    ASSERT_TRUE(scene && save(*scene, file));
    EXPECT_EQ(readJson(file), before) << file;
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
