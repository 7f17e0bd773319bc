// Saving scenes (engine/scene/src/gltf_writer.cpp, docs/scene-files.md): an unchanged scene saves
// to the very bytes it was read from; an edit changes only the lines of what it edited; nodes
// added and deleted, and geometry made in code, save to files that load again, pass
// `loom check` and, where it is installed, the Khronos validator.
#include <gtest/gtest.h>

#include <glm/gtc/quaternion.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "engine/assets.h"
#include "engine/check.h"
#include "engine/scene.h"
#include "engine/scene_edit.h"
#include "gltf_json.h"  // engine/src: the serializer's number and string layout
#include "plugin/graph_materials.h"
#include "test_files.h"

// The content has graph materials: load them as `loom` does.
static const bool kGraphMaterials = (loom::plugin::registerGraphMaterials(), true);

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
using namespace loom;
using loom::test::describe;
using loom::test::readText;
using loom::test::testDir;

namespace {

// [SECTION] Helpers
// A scratch copy of content/, so saving never touches the tree.
fs::path scratchContent() {
    fs::path content = testDir() / "content";
    if (!fs::exists(content))
        fs::copy(fs::path(LOOM_SOURCE_DIR) / "content", content, fs::copy_options::recursive);
    return content;
}

std::unique_ptr<Scene> load(const fs::path& file, AssetCache& assets) {
    std::vector<Diagnostic> problems;
    auto scene = loadGltfScene(file.string(), assets, problems);
    EXPECT_TRUE(scene) << describe(problems);
    EXPECT_FALSE(hasErrors(problems)) << file << ":\n" << describe(problems);
    return scene;
}

bool save(const Scene& scene, const fs::path& file) {
    std::vector<Diagnostic> problems;
    bool saved = saveGltfScene(scene, file.string(), problems);
    EXPECT_TRUE(saved) << describe(problems);
    EXPECT_FALSE(hasErrors(problems)) << describe(problems);
    return saved;
}

std::vector<std::string> linesOf(const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
}

// What differs between two texts, line by line: past their common head and tail, lines
// [first, beforeEnd) of the old one became [first, afterEnd) of the new one.
struct Change {
    size_t first = 0, beforeEnd = 0, afterEnd = 0;
};

Change changedLines(const std::vector<std::string>& before, const std::vector<std::string>& after) {
    size_t head = 0;
    while (head < before.size() && head < after.size() && before[head] == after[head]) ++head;
    size_t tail = 0;
    while (tail < before.size() - head && tail < after.size() - head &&
           before[before.size() - 1 - tail] == after[after.size() - 1 - tail])
        ++tail;
    return {head, before.size() - tail, after.size() - tail};
}

// The first line at or after `from` that holds `needle`.
size_t lineOf(const std::vector<std::string>& lines, const std::string& needle, size_t from = 0) {
    for (size_t i = from; i < lines.size(); ++i)
        if (lines[i].find(needle) != std::string::npos) return i;
    ADD_FAILURE() << "no line holds " << needle;
    return lines.size();
}

// The lines [open, close] of the JSON object whose member is on line `at` (the canonical
// layout: a member is indented one space deeper than its object's braces).
std::pair<size_t, size_t> enclosingObject(const std::vector<std::string>& lines, size_t at) {
    auto indent = [&](size_t i) { return lines[i].find_first_not_of(' '); };
    size_t open = at;
    while (open > 0 && !(indent(open) < indent(at) && lines[open].back() == '{')) --open;
    size_t close = at;
    while (close + 1 < lines.size() &&
           !(indent(close) == indent(open) && lines[close][indent(close)] == '}'))
        ++close;
    return {open, close};
}

// `scene` without node `gone` and what hangs under it, as the editor's delete leaves it.
std::unique_ptr<Scene> without(const Scene& scene, NodeId gone) {
    auto out = std::make_unique<Scene>();
    out->path = scene.path;
    out->ambient = scene.ambient;
    std::vector<NodeId> to(scene.nodes.size(), kNoNode);
    for (NodeId id = 0; id < scene.nodes.size(); ++id) {  // parents come before children
        const Node& n = scene.nodes[id];
        bool orphan = n.parent != kNoNode && to[n.parent] == kNoNode;
        if (id != gone && !orphan)
            to[id] = out->add(n, n.parent == kNoNode ? kNoNode : to[n.parent]);
    }
    return out;
}

// A copy of node `id` made by the editor's duplicate (the same mesh, a new glTF node), renamed
// and moved.
NodeId duplicate(Scene& scene, NodeId id, const std::string& name, glm::vec3 by) {
    NodeId copy = duplicateNode(scene, id);
    scene.node(copy).name = name;
    scene.node(copy).local.translation += by;
    return copy;
}

std::string materialFile(const Node& n, size_t renderer = 0) {
    const auto& material = n.renderers.at(renderer).material;
    return material ? fs::path(material->path).filename().string() : "";
}

// The edit of (d): entrance.gltf with two duplicates (one drawn with another material), a new
// light under the first, and "Pedestal" deleted; saved over itself.
fs::path saveEditedEntrance(AssetCache& assets) {
    fs::path file = scratchContent() / "scenes" / "entrance.gltf";
    auto loaded = load(file, assets);
    if (!loaded) return file;
    auto scene = without(*loaded, loaded->find("Pedestal"));
    NodeId copy = duplicate(*scene, scene->find("Silver Sphere"), "Silver Sphere Copy", {2, 0, 0});
    NodeId pillar = duplicate(*scene, scene->find("Pillar Left"), "Pillar Copy", {0, 0, 1.5f});
    scene->node(pillar).renderers[0].material =
        assets.material((scratchContent() / "materials" / "silver.mat").string());
    Node lamp;
    lamp.name = "Copy Lamp";
    lamp.local.translation = {0, 1, 0};
    lamp.light = Light{};
    lamp.light->intensity = 5.0f;
    lamp.light->castShadows = false;
    scene->add(lamp, copy);
    save(*scene, file);
    return file;
}

// The edit of (e): lights.gltf with a sphere made in code; saved over itself.
fs::path saveCodeMadeSphere(AssetCache& assets, const std::shared_ptr<Mesh>& sphere) {
    fs::path file = scratchContent() / "scenes" / "lights.gltf";
    auto scene = load(file, assets);
    if (!scene) return file;
    Node ball;
    ball.name = "Ball";
    ball.local.translation = {0.5f, 2.0f, -0.25f};
    ball.renderers.push_back(
        {sphere, assets.material((scratchContent() / "materials" / "silver.mat").string())});
    scene->add(ball);
    save(*scene, file);
    return file;
}

}  // namespace

// [SECTION] (a) Unchanged: the same bytes
TEST(SceneSaveCanonical, EveryContentSceneSavesUnchangedToItsOwnBytes) {
    auto files = loom::test::gltfFiles(scratchContent() / "scenes");
    ASSERT_GE(files.size(), 15u);
    size_t identical = 0;
    for (const fs::path& file : files) {
        std::string before = readText(file);
        AssetCache assets;
        auto scene = load(file, assets);
        ASSERT_TRUE(scene);
        ASSERT_TRUE(save(*scene, file));
        std::string after = readText(file);
        EXPECT_EQ(after, before) << file;
        identical += after == before;
        EXPECT_FALSE(fs::exists(fs::path(file).replace_extension(".editor.bin"))) << file;
    }
    std::printf("unchanged saves identical for %zu of %zu content scenes\n", identical,
                files.size());
}

// [SECTION] (b), (c) Small diffs
TEST(SceneSaveCanonical, MovingANodeChangesOnlyLinesOfThatNode) {
    fs::path file = scratchContent() / "scenes" / "entrance.gltf";
    std::vector<std::string> before = linesOf(readText(file));
    AssetCache assets;
    auto scene = load(file, assets);
    ASSERT_TRUE(scene);
    NodeId sphere = scene->find("Silver Sphere");
    scene->node(sphere).local.translation.x += 0.25f;
    ASSERT_TRUE(save(*scene, file));
    std::vector<std::string> after = linesOf(readText(file));

    Change change = changedLines(before, after);
    auto [open, close] = enclosingObject(before, lineOf(before, "\"name\": \"Silver Sphere\""));
    size_t changed = change.afterEnd - change.first;
    std::printf("moving a node changed %zu line(s), %zu -> %zu\n", changed,
                change.beforeEnd - change.first, changed);
    EXPECT_EQ(before.size(), after.size());
    EXPECT_GE(changed, 1u);
    EXPECT_LE(changed, 2u);
    EXPECT_GT(change.first, open);
    EXPECT_LT(change.beforeEnd, close + 1);
    EXPECT_EQ(after[change.first], "   \"translation\": [-2.65, 1.4, 0.4],");

    AssetCache again;
    auto reloaded = load(file, again);
    ASSERT_TRUE(reloaded);
    EXPECT_EQ(reloaded->node(reloaded->find("Silver Sphere")).local.translation,
              scene->node(sphere).local.translation);
}

// A node put under another (the hierarchy's drag) saves as a child there, where it was in
// the world, and loads so again.
TEST(SceneSaveNodes, AReparentedNodeSavesUnderItsNewParent) {
    fs::path file = scratchContent() / "scenes" / "entrance.gltf";
    AssetCache assets;
    auto scene = load(file, assets);
    ASSERT_TRUE(scene);
    NodeId sphere = scene->find("Silver Sphere"), pedestal = scene->find("Pedestal");
    glm::mat4 world = scene->worldMatrix(sphere);
    ASSERT_TRUE(reparentNode(*scene, sphere, pedestal));
    ASSERT_TRUE(save(*scene, file));
    AssetCache again;
    auto reloaded = load(file, again);
    ASSERT_TRUE(reloaded);
    NodeId s2 = reloaded->find("Silver Sphere"), p2 = reloaded->find("Pedestal");
    EXPECT_EQ(reloaded->node(s2).parent, p2);
    EXPECT_EQ(reloaded->nodes.size(), scene->nodes.size());
    glm::mat4 after = reloaded->worldMatrix(s2);
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) EXPECT_NEAR(after[c][r], world[c][r], 1e-4f);
    // Saved again unchanged, the file keeps its bytes.
    std::string text = readText(file);
    ASSERT_TRUE(save(*reloaded, file));
    EXPECT_EQ(readText(file), text);
}

TEST(SceneSaveCanonical, ChangingALightsIntensityChangesOnlyThatLight) {
    fs::path file = scratchContent() / "scenes" / "entrance.gltf";
    std::vector<std::string> before = linesOf(readText(file));
    AssetCache assets;
    auto scene = load(file, assets);
    ASSERT_TRUE(scene);
    scene->node(scene->find("Spot")).light->intensity = 7.25f;
    ASSERT_TRUE(save(*scene, file));
    std::vector<std::string> after = linesOf(readText(file));

    Change change = changedLines(before, after);
    size_t lights = lineOf(before, "\"lights\": [");
    auto [open, close] = enclosingObject(before, lineOf(before, "\"name\": \"Spot\"", lights));
    EXPECT_EQ(change.afterEnd - change.first, 1u);
    EXPECT_EQ(change.beforeEnd - change.first, 1u);
    EXPECT_GT(change.first, open);
    EXPECT_LT(change.beforeEnd, close + 1);
    EXPECT_NE(after[change.first].find("\"intensity\": 7.25"), std::string::npos)
        << after[change.first];
}

// A number of a changed array that the scene did not change stays as the file wrote it.
TEST(SceneSaveCanonical, AChangedComponentLeavesTheOthersAsWritten) {
    fs::path file = scratchContent() / "scenes" / "entrance.gltf";
    std::vector<std::string> before = linesOf(readText(file));
    AssetCache assets;
    auto scene = load(file, assets);
    ASSERT_TRUE(scene);
    scene->node(scene->find("Main")).local.rotation.x = -0.02f;  // w as it was read
    ASSERT_TRUE(save(*scene, file));
    std::vector<std::string> after = linesOf(readText(file));
    Change change = changedLines(before, after);
    ASSERT_EQ(change.afterEnd - change.first, 1u);
    EXPECT_EQ(after[change.first], "   \"rotation\": [-0.02, 0.0, 0.0, 0.9999152684523684],");
}

// A loaded camera's edit is saved in the camera's own lines, and reads back.
TEST(SceneSaveNodes, ALoadedCamerasEditIsSavedAndReadsBack) {
    fs::path file = scratchContent() / "scenes" / "entrance.gltf";
    std::vector<std::string> before = linesOf(readText(file));
    AssetCache assets;
    auto scene = load(file, assets);
    ASSERT_TRUE(scene);
    NodeId main = scene->find("Main");
    ASSERT_TRUE(scene->node(main).camera);
    scene->node(main).camera->yfov = 1.0f;
    ASSERT_TRUE(save(*scene, file));
    std::string saved = readText(file);
    std::vector<std::string> after = linesOf(saved);
    Change change = changedLines(before, after);
    ASSERT_EQ(change.afterEnd - change.first, 1u);
    EXPECT_EQ(change.beforeEnd - change.first, 1u);
    EXPECT_NE(after[change.first].find("\"yfov\": 1.0"), std::string::npos) << after[change.first];

    AssetCache again;
    auto reloaded = load(file, again);
    ASSERT_TRUE(reloaded);
    EXPECT_EQ(reloaded->node(reloaded->find("Main")).camera->yfov, 1.0f);
    ASSERT_TRUE(save(*reloaded, file));
    EXPECT_EQ(readText(file), saved) << "saved again unchanged: the same bytes";
}

// Behaviours of loaded nodes: a changed parameter, one added, and a list removed, all saved.
TEST(SceneSaveNodes, ALoadedNodesBehaviourEditsAreSavedAndReadBack) {
    fs::path file = scratchContent() / "scenes" / "entrance.gltf";
    AssetCache assets;
    auto scene = load(file, assets);
    ASSERT_TRUE(scene);
    NodeId toggle = scene->find("Shadow Switch"), floor = scene->find("Floor");
    ASSERT_EQ(scene->node(toggle).behaviours.size(), 1u);
    scene->node(toggle).behaviours[0].parameters["period"] = 2.5;
    scene->node(floor).behaviours.push_back(
        {"Rotate", nlohmann::json{{"axis", {0, 1, 0}}, {"degreesPerSecond", 30}}});
    ASSERT_TRUE(save(*scene, file));
    std::string saved = readText(file);

    AssetCache again;
    auto reloaded = load(file, again);
    ASSERT_TRUE(reloaded);
    const Node& switched = reloaded->node(reloaded->find("Shadow Switch"));
    ASSERT_EQ(switched.behaviours.size(), 1u);
    EXPECT_EQ(switched.behaviours[0].type, "ToggleKeyword");
    EXPECT_EQ(switched.behaviours[0].parameters["period"], 2.5);
    EXPECT_EQ(switched.behaviours[0].parameters["keyword"], "SHADOW");
    const Node& turned = reloaded->node(reloaded->find("Floor"));
    ASSERT_EQ(turned.behaviours.size(), 1u);
    EXPECT_EQ(turned.behaviours[0].type, "Rotate");
    EXPECT_EQ(turned.behaviours[0].parameters["degreesPerSecond"], 30);
    ASSERT_TRUE(save(*reloaded, file));
    EXPECT_EQ(readText(file), saved) << "saved again unchanged: the same bytes";

    reloaded->node(reloaded->find("Shadow Switch")).behaviours.clear();
    ASSERT_TRUE(save(*reloaded, file));
    AssetCache third;
    auto cleared = load(file, third);
    ASSERT_TRUE(cleared);
    EXPECT_TRUE(cleared->node(cleared->find("Shadow Switch")).behaviours.empty());
    EXPECT_EQ(readText(file).find("ToggleKeyword"), std::string::npos);
}

// A deleted node's mesh leaves the file when no other node draws it; the others move up.
TEST(SceneSaveNodes, ADeletedNodesMeshLeavesTheFileWhenNothingElseDrawsIt) {
    fs::path file = scratchContent() / "scenes" / "entrance.gltf";
    AssetCache assets;
    auto loaded = load(file, assets);
    ASSERT_TRUE(loaded);
    size_t meshes = Json::parse(readText(file))["meshes"].size();
    // The pedestal goes; the left pillar's duplicate draws the left pillar's mesh, which stays.
    NodeId copy = duplicate(*loaded, loaded->find("Pillar Left"), "Pillar Copy", {0, 0, 1});
    (void)copy;
    auto scene = without(*loaded, loaded->find("Pedestal"));
    scene = without(*scene, scene->find("Pillar Left"));
    ASSERT_TRUE(save(*scene, file));

    Json saved = Json::parse(readText(file));
    ASSERT_EQ(saved["meshes"].size(), meshes - 1);
    for (const Json& mesh : saved["meshes"]) EXPECT_NE(mesh["name"], "Pedestal");
    for (const Json& node : saved["nodes"]) {
        if (node.contains("mesh")) {
            EXPECT_LT(node["mesh"].get<size_t>(), meshes - 1);
        }
    }
    std::vector<Diagnostic> problems = checkFile(file.string());
    EXPECT_FALSE(hasErrors(problems)) << describe(problems);
    EXPECT_TRUE(problems.empty()) << describe(problems);

    AssetCache again;
    auto reloaded = load(file, again);
    ASSERT_TRUE(reloaded);
    EXPECT_EQ(reloaded->find("Pedestal"), kNoNode);
    NodeId silver = reloaded->find("Silver Sphere"), pillar = reloaded->find("Pillar Copy");
    ASSERT_NE(silver, kNoNode);
    ASSERT_NE(pillar, kNoNode);
    EXPECT_EQ(materialFile(reloaded->node(silver)), "silver.mat") << "the meshes after it moved up";
    EXPECT_EQ(reloaded->node(pillar).renderers.size(),
              scene->node(scene->find("Pillar Copy")).renderers.size());
}

// [SECTION] (d), (e) Nodes added and deleted, geometry made in code
TEST(SceneSaveNodes, AddedAndDeletedNodesSaveAndLoadAgain) {
    AssetCache assets;
    fs::path file = saveEditedEntrance(assets);
    EXPECT_FALSE(loom::hasErrors(checkFile(file.string()))) << describe(checkFile(file.string()));

    AssetCache again;
    auto scene = load(file, again);
    ASSERT_TRUE(scene);
    EXPECT_EQ(scene->nodes.size(), 14u - 1u + 3u);
    EXPECT_EQ(scene->find("Pedestal"), kNoNode);
    NodeId original = scene->find("Silver Sphere"), copy = scene->find("Silver Sphere Copy");
    ASSERT_NE(copy, kNoNode);
    EXPECT_EQ(scene->node(copy).local.translation,
              scene->node(original).local.translation + glm::vec3(2, 0, 0));
    EXPECT_EQ(materialFile(scene->node(copy)), "silver.mat");
    EXPECT_EQ(scene->node(copy).renderers[0].mesh->vertices.size(),
              scene->node(original).renderers[0].mesh->vertices.size());

    NodeId pillar = scene->find("Pillar Copy"), left = scene->find("Pillar Left");
    ASSERT_NE(pillar, kNoNode);
    EXPECT_EQ(scene->node(pillar).local.translation,
              scene->node(left).local.translation + glm::vec3(0, 0, 1.5f));
    EXPECT_EQ(materialFile(scene->node(pillar)), "silver.mat");
    EXPECT_EQ(materialFile(scene->node(left)), "");  // its glTF "Concrete", as before
    EXPECT_EQ(scene->node(left).renderers[0].material->name, "Concrete");

    NodeId lamp = scene->find("Copy Lamp");
    ASSERT_NE(lamp, kNoNode);
    EXPECT_EQ(scene->node(lamp).parent, copy);
    ASSERT_TRUE(scene->node(lamp).light);
    EXPECT_EQ(scene->node(lamp).light->intensity, 5.0f);
    EXPECT_FALSE(scene->node(lamp).light->castShadows);
    EXPECT_EQ(scene->node(lamp).local.translation, glm::vec3(0, 1, 0));
    // Every node that stayed kept its place in the hierarchy and its look.
    for (const char* name : {"Floor", "Steel Wall", "Glass Door Left", "Point", "Sun", "Main"})
        EXPECT_NE(scene->find(name), kNoNode) << name;
    EXPECT_FALSE(scene->node(scene->find("Glass Door Left")).renderers[0].castShadows);
    EXPECT_EQ(materialFile(scene->node(scene->find("Floor"))), "stone-floor.mat");
}

TEST(SceneSaveNodes, GeometryMadeInCodeSavesToTheEditorBuffer) {
    AssetCache assets;
    auto sphere = makeSphere(0.75f, 8, 12);
    fs::path file = saveCodeMadeSphere(assets, sphere);
    fs::path bin = fs::path(file).replace_extension(".editor.bin");
    EXPECT_TRUE(fs::exists(bin));
    EXPECT_FALSE(loom::hasErrors(checkFile(file.string()))) << describe(checkFile(file.string()));

    AssetCache again;
    auto scene = load(file, again);
    ASSERT_TRUE(scene);
    NodeId ball = scene->find("Ball");
    ASSERT_NE(ball, kNoNode);
    const Mesh& mesh = *scene->node(ball).renderers.at(0).mesh;
    EXPECT_EQ(mesh.vertices.size(), sphere->vertices.size());
    EXPECT_EQ(mesh.indices, sphere->indices);
    EXPECT_EQ(mesh.bounds.min, sphere->bounds.min);
    EXPECT_EQ(mesh.bounds.max, sphere->bounds.max);
    EXPECT_EQ(materialFile(scene->node(ball)), "silver.mat");
    EXPECT_EQ(scene->node(ball).local.translation, glm::vec3(0.5f, 2.0f, -0.25f));

    // Saved again with one more: the first sphere's bytes stay where its accessors say.
    auto small = makeSphere(0.25f, 4, 6);
    Node second;
    second.name = "Small Ball";
    second.renderers.push_back({small, nullptr});
    scene->add(second);
    ASSERT_TRUE(save(*scene, file));
    AssetCache third;
    auto reloaded = load(file, third);
    ASSERT_TRUE(reloaded);
    ASSERT_NE(reloaded->find("Small Ball"), kNoNode);
    EXPECT_EQ(reloaded->node(reloaded->find("Ball")).renderers[0].mesh->bounds.max,
              sphere->bounds.max);
    EXPECT_EQ(reloaded->node(reloaded->find("Small Ball")).renderers[0].mesh->bounds.max,
              small->bounds.max);
}

// Deleting a node renumbers every node index: children, scenes, skins, animation channels
// (a channel of the deleted node goes); a node a skin needs is not deleted.
TEST(SceneSaveNodes, DeletingANodeRenumbersSkinsAndAnimations) {
    fs::path file = scratchContent() / "scenes" / "lights.gltf";
    std::ifstream in(file);
    Json doc = Json::parse(in);
    in.close();
    ASSERT_EQ(doc["nodes"][1]["name"], "Sphere");
    doc["animations"] = {{{"channels",
                           {{{"sampler", 0}, {"target", {{"node", 1}, {"path", "translation"}}}},
                            {{"sampler", 0}, {"target", {{"node", 2}, {"path", "rotation"}}}}}},
                          {"samplers", {{{"input", 0}, {"output", 1}}}}}};
    doc["skins"] = {{{"joints", {2, 6}}, {"skeleton", 6}}};
    std::ofstream(file) << doc.dump(1);
    AssetCache assets;
    std::vector<Diagnostic> problems;
    auto scene = loadGltfScene(file.string(), assets, problems);  // animation problems: warnings
    ASSERT_TRUE(scene);
    std::string before = readText(file);

    auto gone = without(*scene, scene->find("Main"));  // a joint: not saved
    problems.clear();
    EXPECT_FALSE(saveGltfScene(*gone, file.string(), problems));
    EXPECT_EQ(loom::test::codeSet(problems), std::set<std::string>{"gltf.unsupported"});
    EXPECT_EQ(readText(file), before);

    ASSERT_TRUE(save(*without(*scene, scene->find("Sphere")), file));
    std::ifstream saved(file);
    Json out = Json::parse(saved);
    EXPECT_EQ(out["nodes"].size(), 6u);
    EXPECT_EQ(out["nodes"][1]["name"], "Cube");
    EXPECT_EQ(out["scenes"][0]["nodes"], Json({0, 1, 2, 3, 4, 5}));
    ASSERT_EQ(out["animations"][0]["channels"].size(), 1u);
    EXPECT_EQ(out["animations"][0]["channels"][0]["target"]["node"], 1);
    EXPECT_EQ(out["skins"][0]["joints"], Json({1, 5}));
    EXPECT_EQ(out["skins"][0]["skeleton"], 5);
}

TEST(SceneSaveNodes, WhatJsonCannotHoldIsRefusedAndTheFileKept) {
    fs::path file = scratchContent() / "scenes" / "shadows.gltf";
    std::string before = readText(file);
    AssetCache assets;
    auto scene = load(file, assets);
    ASSERT_TRUE(scene);
    scene->node(scene->find("Sphere")).local.translation.x = std::nanf("");
    std::vector<Diagnostic> problems;
    EXPECT_FALSE(saveGltfScene(*scene, file.string(), problems));
    ASSERT_EQ(problems.size(), 1u);
    EXPECT_NE(problems[0].message.find("/translation/0"), std::string::npos) << problems[0].message;
    EXPECT_EQ(readText(file), before);
    EXPECT_FALSE(fs::exists(file.string() + ".saving"));
}

// [SECTION] (f) The Khronos validator as the oracle
// With LOOM_GLTF_VALIDATOR set to the npm package's folder (`npm install gltf-validator` in
// a scratch folder: .../node_modules/gltf-validator) and node on the PATH. Skipped otherwise.
TEST(SceneSaveNodes, KhronosValidatorPassesTheSavedFiles) {
    const char* package = std::getenv("LOOM_GLTF_VALIDATOR");
    if (!package || !fs::exists(fs::path(package) / "package.json") ||
        std::system("node --version > /dev/null 2>&1") != 0)
        GTEST_SKIP() << "set LOOM_GLTF_VALIDATOR to the gltf-validator npm package, with node";
    AssetCache assets;
    fs::path edited = saveEditedEntrance(assets);
    fs::path sphere = saveCodeMadeSphere(assets, makeSphere(0.75f, 8, 12));
    std::string command = "node " +
                          (fs::path(LOOM_TEST_DIR) / "engine" / "khronos_validate.js").string() +
                          " " + edited.string() + " " + sphere.string();
    std::map<std::string, std::string> verdicts;  // file -> "<errors> <warnings> <issues>"
    FILE* out = popen(command.c_str(), "r");
    ASSERT_TRUE(out);
    char line[8192];
    while (std::fgets(line, sizeof line, out)) {
        std::istringstream words(line);
        std::string file, rest;
        words >> file;
        std::getline(words, rest);
        verdicts[file] = rest;
    }
    pclose(out);
    for (const fs::path& file : {edited, sphere}) {
        ASSERT_TRUE(verdicts.count(file.string())) << file;
        std::istringstream verdict(verdicts[file.string()]);
        int errors = -1;
        verdict >> errors;
        EXPECT_EQ(errors, 0) << file << ":" << verdicts[file.string()];
    }
}

// [SECTION] The layout of numbers and strings
TEST(SceneSaveLayout, AChangedFloatIsItsShortestTextInPythonsLayout) {
    using gltfjson::floatText;
    EXPECT_EQ(floatText(0.1f), "0.1");
    EXPECT_EQ(floatText(2.0f), "2.0");
    EXPECT_EQ(floatText(-0.0f), "-0.0");
    EXPECT_EQ(floatText(0.0001f), "0.0001");
    EXPECT_EQ(floatText(1e-05f), "1e-05");
    EXPECT_EQ(floatText(16777216.0f), "16777216.0");
    EXPECT_EQ(floatText(1.5e20f), "1.5e+20");
    EXPECT_EQ(floatText(-2.65f), "-2.65");
    std::mt19937 random(7);
    std::uniform_int_distribution<uint32_t> bits;
    for (int i = 0; i < 20000; ++i) {
        uint32_t b = bits(random);
        float f;
        std::memcpy(&f, &b, 4);
        if (!std::isfinite(f)) continue;
        ASSERT_EQ(std::strtof(floatText(f).c_str(), nullptr), f) << floatText(f);
    }
}

TEST(SceneSaveLayout, NumbersKeepTheirTextAndStringsAreUtf8) {
    std::string why;
    std::string text =
        "{\n \"a\": [1.50, 2E3, 7],\n \"b\": \"caf\\u00e9 \\\"x\\\"\\n\",\n"
        " \"c\": [],\n \"d\": {},\n \"e\": [\n  true,\n  1\n ]\n}\n";
    auto doc = gltfjson::parse(text, why);
    ASSERT_TRUE(doc) << why;
    auto out = gltfjson::write(*doc, why);
    ASSERT_TRUE(out) << why;
    EXPECT_EQ(*out,
              "{\n \"a\": [1.50, 2E3, 7],\n \"b\": \"caf\xc3\xa9 \\\"x\\\"\\n\",\n"
              " \"c\": [],\n \"d\": {},\n \"e\": [\n  true,\n  1\n ]\n}\n");
    EXPECT_EQ(gltfjson::numberValue((*doc)["a"][0]), 1.5);
    EXPECT_FALSE(gltfjson::parse("{\"a\": [[[1]]]}", why, 2));
}
