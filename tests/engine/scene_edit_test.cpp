// Creating, duplicating and deleting nodes, and the scene's undo history
// (engine/scene/src/scene_edit.cpp), on the content's entrance scene.
#include <gtest/gtest.h>

#include "../test_support.h"
#include "engine/assets.h"
#include "engine/scene_edit.h"
#include "render_support.h"

namespace loom {
namespace {

struct Entrance {
    AssetCache assets;
    std::vector<Diagnostic> problems;
    std::unique_ptr<Scene> scene =
        loadGltfScene(test::sourcePath("content/scenes/entrance.gltf"), assets, problems);
};

// Every parent's child lists its parent, and every node is reached once from the roots.
void expectSoundHierarchy(const Scene& scene) {
    std::vector<int> seen(scene.nodes.size(), 0);
    std::function<void(NodeId, NodeId)> walk = [&](NodeId id, NodeId parent) {
        ASSERT_LT(id, scene.nodes.size());
        EXPECT_EQ(scene.node(id).parent, parent) << scene.node(id).name;
        ++seen[id];
        for (NodeId child : scene.node(id).children) walk(child, id);
    };
    for (NodeId root : scene.roots) walk(root, kNoNode);
    for (size_t i = 0; i < seen.size(); ++i)
        EXPECT_EQ(seen[i], 1) << scene.nodes[i].name << " is reached " << seen[i] << " times";
}

TEST(SceneEdit, ADuplicateIsANewNodeBesideTheOriginalWithItsMeshAndMaterial) {
    Entrance e;
    ASSERT_TRUE(e.scene) << test::describe(e.problems);
    NodeId pedestal = e.scene->find("Pedestal");
    ASSERT_NE(pedestal, kNoNode);
    size_t before = e.scene->nodes.size();
    NodeId copy = duplicateNode(*e.scene, pedestal);
    ASSERT_NE(copy, kNoNode);
    EXPECT_EQ(e.scene->nodes.size(), before + 1);
    const Node& a = e.scene->node(pedestal);
    const Node& b = e.scene->node(copy);
    EXPECT_EQ(b.name, "Pedestal (1)");
    EXPECT_EQ(b.sourceIndex, -1);
    EXPECT_EQ(b.local, a.local);
    ASSERT_EQ(b.renderers.size(), a.renderers.size());
    EXPECT_EQ(b.renderers[0].mesh, a.renderers[0].mesh);
    EXPECT_EQ(b.renderers[0].material, a.renderers[0].material);
    // Right after the original among its siblings.
    const std::vector<NodeId>& siblings =
        a.parent == kNoNode ? e.scene->roots : e.scene->node(a.parent).children;
    auto at = std::find(siblings.begin(), siblings.end(), pedestal);
    ASSERT_NE(at + 1, siblings.end());
    EXPECT_EQ(*(at + 1), copy);
    EXPECT_EQ(duplicateNode(*e.scene, pedestal), NodeId(before + 1));
    EXPECT_EQ(e.scene->node(NodeId(before + 1)).name, "Pedestal (2)");
    expectSoundHierarchy(*e.scene);
}

TEST(SceneEdit, DeletingANodeRemovesItsSubtreeAndKeepsTheRestLinked) {
    Entrance e;
    ASSERT_TRUE(e.scene);
    NodeId sphere = e.scene->find("Silver Sphere");
    ASSERT_NE(sphere, kNoNode);
    // A child under the sphere, and the sphere's copy (with that child) beside it.
    NodeId child = createNode(*e.scene, e.assets, CreateKind::Cube, glm::vec3(0));
    e.scene->roots.pop_back();
    e.scene->node(child).parent = sphere;
    e.scene->node(sphere).children.push_back(child);
    NodeId copy = duplicateNode(*e.scene, sphere);
    size_t before = e.scene->nodes.size();
    deleteNode(*e.scene, sphere);
    EXPECT_EQ(e.scene->nodes.size(), before - 2);
    EXPECT_EQ(e.scene->find("Silver Sphere"), kNoNode);
    EXPECT_EQ(std::count_if(e.scene->nodes.begin(), e.scene->nodes.end(),
                            [](const Node& n) { return n.name == "Cube"; }),
              1);  // the copy's child; the original's went with the sphere
    NodeId kept = e.scene->find("Silver Sphere (1)");
    ASSERT_NE(kept, kNoNode);
    EXPECT_LT(kept, copy);  // the ids after the deleted ones moved down
    ASSERT_EQ(e.scene->node(kept).children.size(), 1u);
    EXPECT_EQ(e.scene->node(e.scene->node(kept).children[0]).name, "Cube");
    expectSoundHierarchy(*e.scene);
}

TEST(SceneEdit, CreatedNodesHaveUniqueNamesAndWhatTheirKindNeeds) {
    Entrance e;
    ASSERT_TRUE(e.scene);
    NodeId spot = createNode(*e.scene, e.assets, CreateKind::SpotLight, {1, 2, 3});
    NodeId spot2 = createNode(*e.scene, e.assets, CreateKind::SpotLight, {0, 0, 0});
    EXPECT_EQ(e.scene->node(spot).name, "Spot Light");
    EXPECT_EQ(e.scene->node(spot2).name, "Spot Light 2");
    ASSERT_TRUE(e.scene->node(spot).light);
    EXPECT_EQ(e.scene->node(spot).light->type, LightType::Spot);
    EXPECT_EQ(e.scene->node(spot).local.translation, glm::vec3(1, 2, 3));
    // A spot light shines down its -Z: created, it points at the floor.
    glm::vec3 shines = e.scene->node(spot).local.rotation * glm::vec3(0, 0, -1);
    EXPECT_NEAR(shines.y, -1.0f, 1e-5f);
    for (CreateKind kind : {CreateKind::Cube, CreateKind::Sphere, CreateKind::Plane}) {
        const Node& n = e.scene->node(createNode(*e.scene, e.assets, kind, {0, 0, 0}));
        ASSERT_EQ(n.renderers.size(), 1u) << n.name;
        ASSERT_TRUE(n.renderers[0].mesh && n.renderers[0].material) << n.name;
        EXPECT_FALSE(n.renderers[0].mesh->indices.empty()) << n.name;
        EXPECT_TRUE(n.renderers[0].material->effect) << n.name;
        // Every triangle faces outwards: its winding agrees with its vertices' normals.
        const Mesh& m = *n.renderers[0].mesh;
        for (size_t t = 0; t < m.indices.size(); t += 3) {
            const Vertex &a = m.vertices[m.indices[t]], &b = m.vertices[m.indices[t + 1]],
                         &c = m.vertices[m.indices[t + 2]];
            glm::vec3 face = glm::cross(b.position - a.position, c.position - a.position);
            if (glm::length(face) < 1e-9f) continue;  // the sphere's poles
            EXPECT_GT(glm::dot(face, a.normal), 0.0f) << n.name << " triangle " << t / 3;
        }
    }
    EXPECT_FALSE(e.scene->node(createNode(*e.scene, e.assets, CreateKind::Empty, {})).light);
}

void expectNear(const glm::mat4& a, const glm::mat4& b, const std::string& what) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            EXPECT_NEAR(a[c][r], b[c][r], 1e-4f) << what << " [" << c << "][" << r << "]";
}

TEST(SceneEdit, ReparentingKeepsTheNodeWhereItIsAndRefusesALoop) {
    Entrance e;
    ASSERT_TRUE(e.scene);
    Scene& s = *e.scene;
    NodeId sphere = s.find("Silver Sphere"), pedestal = s.find("Pedestal");
    ASSERT_NE(sphere, kNoNode);
    ASSERT_NE(pedestal, kNoNode);
    s.node(pedestal).local.rotation = glm::angleAxis(0.7f, glm::vec3(0, 1, 0));  // a turned,
    s.node(pedestal).local.scale = glm::vec3(2.0f);                              // larger parent
    glm::mat4 world = s.worldMatrix(sphere);
    size_t roots = s.roots.size();
    ASSERT_TRUE(reparentNode(s, sphere, pedestal));
    EXPECT_EQ(s.node(sphere).parent, pedestal);
    EXPECT_EQ(s.node(pedestal).children.back(), sphere);
    EXPECT_EQ(s.roots.size(), roots - 1);
    expectNear(s.worldMatrix(sphere), world, "under the pedestal");
    expectSoundHierarchy(s);
    // Not under itself, nor under its own child.
    EXPECT_FALSE(reparentNode(s, pedestal, pedestal));
    EXPECT_FALSE(reparentNode(s, pedestal, sphere));
    EXPECT_EQ(s.node(pedestal).parent, kNoNode);
    ASSERT_TRUE(reparentNode(s, sphere, kNoNode));
    EXPECT_EQ(s.node(sphere).parent, kNoNode);
    EXPECT_EQ(s.roots.size(), roots);
    expectNear(s.worldMatrix(sphere), world, "a root again");
    expectSoundHierarchy(s);
}

TEST(SceneHistory, EachRecordedChangeIsOneStepUndoneAndRedoneExactly) {
    Entrance e;
    ASSERT_TRUE(e.scene);
    SceneHistory history(*e.scene);
    SceneState opened = SceneState::of(*e.scene);
    EXPECT_FALSE(history.record(*e.scene));  // nothing changed
    EXPECT_FALSE(history.unsaved());

    NodeId light = e.scene->find("Point");
    ASSERT_NE(light, kNoNode);
    glm::vec3 was = e.scene->node(light).local.translation;
    // A drag over many frames, recorded once at its end: one step.
    for (int frame = 0; frame < 10; ++frame) e.scene->node(light).local.translation.x += 0.1f;
    EXPECT_TRUE(history.record(*e.scene, "Move"));
    SceneState moved = SceneState::of(*e.scene);
    NodeId copy = duplicateNode(*e.scene, e.scene->find("Pedestal"));
    EXPECT_TRUE(history.record(*e.scene, "Duplicate"));
    deleteNode(*e.scene, copy);
    EXPECT_TRUE(history.record(*e.scene, "Delete"));
    EXPECT_TRUE(history.unsaved());
    EXPECT_EQ(history.undoName(), "Delete");

    ASSERT_TRUE(history.undo(*e.scene));  // the copy is back
    EXPECT_NE(e.scene->find("Pedestal (1)"), kNoNode);
    ASSERT_TRUE(history.undo(*e.scene));  // and gone
    EXPECT_TRUE(moved.matches(*e.scene));
    ASSERT_TRUE(history.undo(*e.scene));
    EXPECT_EQ(e.scene->node(light).local.translation, was);  // exactly, not nearly
    EXPECT_TRUE(opened.matches(*e.scene));
    EXPECT_FALSE(history.unsaved());  // back where it was saved
    EXPECT_FALSE(history.undo(*e.scene));

    EXPECT_TRUE(history.redo(*e.scene));
    EXPECT_TRUE(history.redo(*e.scene));
    EXPECT_TRUE(history.redo(*e.scene));
    EXPECT_FALSE(history.redo(*e.scene));
    EXPECT_EQ(e.scene->find("Pedestal (1)"), kNoNode);
    EXPECT_NE(e.scene->node(light).local.translation, was);
}

TEST(SceneHistory, AnEditAfterAnUndoDropsTheRedoAndAnUnrecordedEditIsUndoneFirst) {
    Entrance e;
    ASSERT_TRUE(e.scene);
    SceneHistory history(*e.scene);
    NodeId sun = e.scene->find("Sun");
    ASSERT_NE(sun, kNoNode);
    float intensity = e.scene->node(sun).light->intensity;
    e.scene->node(sun).light->intensity = intensity * 2.0f;
    history.record(*e.scene, "Intensity");
    history.undo(*e.scene);
    e.scene->node(sun).light->castShadows = !e.scene->node(sun).light->castShadows;
    EXPECT_FALSE(history.redo(*e.scene));  // the new edit took the redo's place
    EXPECT_EQ(e.scene->node(sun).light->intensity, intensity);
    EXPECT_TRUE(history.undo(*e.scene));  // the shadows edit, recorded by undo() itself
    SceneState now = SceneState::of(*e.scene);
    EXPECT_EQ(now.nodes[sun].light->intensity, intensity);
    history.markSaved();
    EXPECT_FALSE(history.unsaved());
    EXPECT_TRUE(history.redo(*e.scene));
    EXPECT_TRUE(history.unsaved());
}

TEST(SceneHistory, AStepOutsideTheNodesIsUndoneInTurnAndLeavesTheSceneSaved) {
    // The inspector editing a material instance: the file is the step, the scene stays saved.
    Entrance e;
    ASSERT_TRUE(e.scene);
    SceneHistory history(*e.scene);
    NodeId sun = e.scene->find("Sun");
    ASSERT_NE(sun, kNoNode);
    float intensity = e.scene->node(sun).light->intensity;
    e.scene->node(sun).light->intensity = intensity * 2.0f;  // not recorded yet
    std::string file = "red";
    history.recordOutside(
        *e.scene, "Main Color", [&] { file = "red"; }, [&] { file = "blue"; });
    file = "blue";
    EXPECT_EQ(history.undoName(), "Main Color");
    EXPECT_TRUE(history.unsaved());  // the intensity, made a step of its own first
    history.markSaved();
    EXPECT_FALSE(history.unsaved());
    EXPECT_TRUE(history.undo(*e.scene));
    EXPECT_EQ(file, "red");
    EXPECT_EQ(e.scene->node(sun).light->intensity, intensity * 2.0f);  // the nodes untouched
    EXPECT_FALSE(history.unsaved());
    EXPECT_TRUE(history.undo(*e.scene));  // then the intensity
    EXPECT_EQ(e.scene->node(sun).light->intensity, intensity);
    EXPECT_TRUE(history.unsaved());
    EXPECT_TRUE(history.redo(*e.scene));
    EXPECT_TRUE(history.redo(*e.scene));
    EXPECT_EQ(file, "blue");
    EXPECT_FALSE(history.unsaved());
    EXPECT_EQ(e.scene->node(sun).light->intensity, intensity * 2.0f);
}

TEST(SceneHistory, ResyncForgetsPlayChangesWithoutAStep) {
    Entrance e;
    ASSERT_TRUE(e.scene);
    SceneHistory history(*e.scene);
    e.scene->node(0).local.translation.y += 1.0f;
    history.resync(*e.scene);
    EXPECT_FALSE(history.record(*e.scene));
    EXPECT_FALSE(history.canUndo());
}

}  // namespace
}  // namespace loom
