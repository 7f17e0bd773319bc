// Editing the scene in the real editor window under Xvfb, driven through the editor's input
// layer as a user would: the transform gizmo, Create, Play / Stop, duplicate and delete, and
// scene undo / redo. One editor per test (each test runs as its own process).
#include <engine/editor.h>
#include <engine/scene_edit.h>
#include <gtest/gtest.h>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iostream>
#include <sstream>

#include "../test_support.h"
#include "render_support.h"

#include <plugin/graph_materials.h>

// The content has graph materials: load them as `loom` does.
static const bool kGraphMaterials = (loom::plugin::registerGraphMaterials(), true);

namespace loom {
namespace {

using namespace loom::test;

// A script as a list of steps; each runs once a frame until it returns true, then the next
// one starts. The editor closes after the last, or after `limit` frames (a step that never
// finishes fails the test by what it did not get to).
struct Steps {
    std::vector<std::function<bool(EditorContext&, EditorInput&)>> steps;
    size_t at = 0;
    int waited = 0;

    void then(std::function<bool(EditorContext&, EditorInput&)> step) {
        steps.push_back(std::move(step));
    }
    // Some frames with nothing pressed (programs build, the view settles).
    void wait(int frames) {
        then([this, frames](EditorContext&, EditorInput& in) {
            in.buttons[0] = false;
            in.keys.clear();
            in.ctrl = in.shift = false;
            return ++waited >= frames ? (waited = 0, true) : false;
        });
    }
    // A key pressed for one frame and released the next, with Ctrl / Shift held.
    void key(int key, bool ctrl = false, bool shift = false) {
        then([key, ctrl, shift](EditorContext& e, EditorInput& in) {
            in.mouse = e.viewOrigin + e.viewSize * 0.5f;  // over the scene view
            in.keys = {key};
            in.ctrl = ctrl;
            in.shift = shift;
            return true;
        });
        wait(2);
    }
    // A click on one of the editor's buttons or menu items, by its label.
    void click(const std::string& label) {
        then([label](EditorContext& e, EditorInput& in) {
            auto it = e.widgets.find(label);
            if (it == e.widgets.end()) return false;  // not drawn yet
            in.mouse = it->second;
            return true;
        });
        then([](EditorContext&, EditorInput& in) { return in.buttons[0] = true; });
        then([](EditorContext&, EditorInput& in) { return !(in.buttons[0] = false); });
        wait(2);
    }
    EditorScript script(int limit = 600) {
        return [this, limit](EditorContext& e, EditorInput& in, int frame) {
            if (at >= steps.size() || frame >= limit) return false;
            if (steps[at](e, in)) ++at;
            return true;
        };
    }
    bool finished() const { return at == steps.size(); }
};

EditorOptions editorOn(const std::string& scene, const std::string& select) {
    EditorOptions o;
    o.scene = sourcePath(scene);
    o.width = 1280;
    o.height = 720;
    o.fitScreen = false;
    o.select = select;
    return o;
}

TEST(EditorScene, TheGizmoMovesThePointLightAndCtrlZPutsItBackExactly) {
    if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no X display (tools/test.sh starts Xvfb)";
    EditorOptions o = editorOn("content/scenes/entrance.gltf", "Point");
    Steps s;
    glm::vec3 before{0.0f}, moved{0.0f}, undone{0.0f};
    Image imageBefore, imageMoved, imageUndone;
    NodeId light = kNoNode;
    s.wait(6);
    s.then([&](EditorContext& e, EditorInput& in) {
        if (!e.gizmo.visible || !e.sceneView) return false;
        light = e.scene.find("Point");
        before = e.scene.node(light).local.translation;
        imageBefore = e.sceneView->readPixels();
        in.mouse = e.gizmo.center + (e.gizmo.axis[0] - e.gizmo.center) * 0.8f;  // the x arrow
        return true;
    });
    s.then([](EditorContext&, EditorInput& in) { return in.buttons[0] = true; });
    for (int i = 0; i < 8; ++i)  // dragged 120 px to the right over 8 frames
        s.then([](EditorContext&, EditorInput& in) {
            in.mouse.x += 15.0f;
            return true;
        });
    s.then([](EditorContext&, EditorInput& in) { return !(in.buttons[0] = false); });
    s.wait(4);
    s.then([&](EditorContext& e, EditorInput&) {
        moved = e.scene.node(light).local.translation;
        imageMoved = e.sceneView->readPixels();
        return true;
    });
    s.key('Z', true);
    s.wait(4);
    s.then([&](EditorContext& e, EditorInput&) {
        undone = e.scene.node(light).local.translation;
        imageUndone = e.sceneView->readPixels();
        return true;
    });
    o.script = s.script();
    ASSERT_EQ(runEditor(o), 0);
    ASSERT_TRUE(s.finished()) << "stopped at step " << s.at;
    // The drag moved the light along x only, by a good way.
    EXPECT_GT(moved.x - before.x, 0.5f);
    EXPECT_EQ(moved.y, before.y);
    EXPECT_EQ(moved.z, before.z);
    // The floor and the wall are lit differently.
    EXPECT_GT(differingPixels(imageBefore, imageMoved), 1000);
    // One Ctrl+Z: the whole drag was one step.
    EXPECT_EQ(undone, before);
    EXPECT_EQ(differingPixels(imageBefore, imageUndone), 0);
}

// Drags handle `axis` of the selection's gizmo by `by` pixels over 8 frames, Ctrl held when
// `snap`.
void dragHandle(Steps& s, int axis, glm::vec2 by, bool snap) {
    s.then([axis, snap](EditorContext& e, EditorInput& in) {
        if (!e.gizmo.visible) return false;
        in.mouse = axis < 3 ? e.gizmo.axis[axis] : e.gizmo.center;
        in.ctrl = snap;
        return true;
    });
    s.then([](EditorContext&, EditorInput& in) { return in.buttons[0] = true; });
    for (int i = 0; i < 8; ++i)
        s.then([by](EditorContext&, EditorInput& in) {
            in.mouse += by / 8.0f;
            return true;
        });
    s.then([](EditorContext&, EditorInput& in) { return !(in.buttons[0] = false); });
    s.wait(2);
}

TEST(EditorScene, RotateAndScaleGizmosSnapWithCtrlAndEachDragIsOneUndoStep) {
    if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no X display (tools/test.sh starts Xvfb)";
    EditorOptions o = editorOn("content/scenes/entrance.gltf", "Pedestal");
    if (const char* images = std::getenv("LOOM_TEST_IMAGES"))  // the scale gizmo, last frame
        o.screenshot = std::string(images) + "/editor-scale-gizmo.png";
    Steps s;
    Transform before, rotated, scaled, undone;
    NodeId pedestal = kNoNode;
    s.wait(4);
    s.then([&](EditorContext& e, EditorInput&) {
        pedestal = e.scene.find("Pedestal");
        before = e.scene.node(pedestal).local;
        return true;
    });
    s.key('E');                             // rotate
    dragHandle(s, 1, {90.0f, 0.0f}, true);  // the ring about y, sideways, snapping
    s.then([&](EditorContext& e, EditorInput&) {
        rotated = e.scene.node(pedestal).local;
        return true;
    });
    s.key('R');                               // scale
    dragHandle(s, 0, {-60.0f, 0.0f}, false);  // the x axis, towards the centre: smaller
    s.then([&](EditorContext& e, EditorInput&) {
        scaled = e.scene.node(pedestal).local;
        return true;
    });
    s.key('Z', true);
    s.key('Z', true);
    s.then([&](EditorContext& e, EditorInput&) {
        undone = e.scene.node(pedestal).local;
        return true;
    });
    o.script = s.script();
    ASSERT_EQ(runEditor(o), 0);
    ASSERT_TRUE(s.finished()) << "stopped at step " << s.at;
    // Turned about the vertical axis only, by a whole number of 15-degree steps (not 0).
    glm::quat turn = rotated.rotation * glm::inverse(before.rotation);
    glm::vec3 up = turn * glm::vec3(0, 1, 0);
    EXPECT_NEAR(up.y, 1.0f, 1e-4f);
    float degrees = glm::degrees(2.0f * std::acos(std::min(1.0f, std::abs(turn.w))));
    EXPECT_GT(degrees, 7.5f);
    EXPECT_NEAR(std::fmod(degrees + 7.5f, 15.0f), 7.5f, 0.01f) << degrees << " degrees";
    EXPECT_EQ(rotated.translation, before.translation);
    EXPECT_EQ(rotated.scale, before.scale);
    // Scaled down along x only.
    EXPECT_LT(scaled.scale.x, before.scale.x * 0.9f);
    EXPECT_EQ(scaled.scale.y, before.scale.y);
    EXPECT_EQ(scaled.scale.z, before.scale.z);
    EXPECT_EQ(scaled.rotation, rotated.rotation);
    // Two steps undone: exactly as opened.
    EXPECT_EQ(undone, before);
}

// A child of a turned parent, rotated with the gizmo in world space (the default), turns about
// the world's axis, not its parent's: its world rotation changes by a turn about world y.
TEST(EditorScene, AChildOfATurnedParentRotatesAboutTheWorldsAxis) {
    if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no X display (tools/test.sh starts Xvfb)";
    EditorOptions o = editorOn("content/scenes/entrance.gltf", "Silver Sphere");
    Steps s;
    NodeId sphere = kNoNode;
    glm::quat before{1, 0, 0, 0}, after{1, 0, 0, 0};
    glm::vec3 placeBefore{0.0f}, placeAfter{0.0f};
    s.wait(4);
    s.then([&](EditorContext& e, EditorInput&) {
        // The pedestal tipped 30 degrees about x, the sphere put under it (where it is).
        NodeId pedestal = e.scene.find("Pedestal");
        sphere = e.scene.find("Silver Sphere");
        e.scene.node(pedestal).local.rotation =
            glm::angleAxis(glm::radians(30.0f), glm::vec3(1, 0, 0));
        EXPECT_TRUE(reparentNode(e.scene, sphere, pedestal));
        before = glm::quat_cast(glm::mat3(e.scene.worldMatrix(sphere)));
        placeBefore = glm::vec3(e.scene.worldMatrix(sphere)[3]);
        return true;
    });
    s.wait(2);
    s.key('E');                               // rotate, in world space
    dragHandle(s, 1, {160.0f, 40.0f}, true);  // the ring about world y, snapping
    s.then([&](EditorContext& e, EditorInput&) {
        after = glm::quat_cast(glm::mat3(e.scene.worldMatrix(sphere)));
        placeAfter = glm::vec3(e.scene.worldMatrix(sphere)[3]);
        return true;
    });
    o.script = s.script();
    ASSERT_EQ(runEditor(o), 0);
    ASSERT_TRUE(s.finished()) << "stopped at step " << s.at;
    glm::quat turn = glm::normalize(after * glm::inverse(before));
    glm::vec3 up = turn * glm::vec3(0, 1, 0);
    EXPECT_NEAR(up.y, 1.0f, 1e-3f) << "turned about the world's y axis";
    float degrees = glm::degrees(2.0f * std::acos(std::min(1.0f, std::abs(turn.w))));
    EXPECT_GT(degrees, 7.5f);
    EXPECT_NEAR(std::fmod(degrees + 7.5f, 15.0f), 7.5f, 0.05f) << degrees << " degrees";
    EXPECT_NEAR(glm::distance(placeAfter, placeBefore), 0.0f, 1e-4f) << "about its own centre";
}

TEST(EditorScene, SilverPickedForThePedestalDrawsSavesAndUndoes) {
    if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no X display (tools/test.sh starts Xvfb)";
    // A copy of the project: Ctrl+S writes the scene.
    std::filesystem::path dir = scratchDir("editor-assign");
    std::filesystem::copy(sourcePath("content"), dir / "content",
                          std::filesystem::copy_options::recursive);
    std::filesystem::path scenePath = dir / "content" / "scenes" / "entrance.gltf";
    EditorOptions o = editorOn("content/scenes/entrance.gltf", "Pedestal");
    o.scene = scenePath.string();
    Steps s;
    NodeId pedestal = kNoNode;
    std::shared_ptr<Material> before, assigned, undone;
    Image imageBefore, imageAssigned, imageUndone;
    bool unsavedAfterAssign = false, unsavedAfterSave = true, unsavedAfterUndo = false;
    s.wait(6);
    s.then([&](EditorContext& e, EditorInput&) {
        pedestal = e.scene.find("Pedestal");
        before = e.scene.node(pedestal).renderers.at(0).material;
        imageBefore = e.sceneView->readPixels();
        return true;
    });
    s.click("Change material 0");
    s.then([](EditorContext&, EditorInput& in) { return in.text = "silver", true; });
    s.wait(2);
    s.click("materials/silver.mat");
    s.wait(10);  // the silver graph compiles, its programs build
    s.then([&](EditorContext& e, EditorInput&) {
        assigned = e.scene.node(pedestal).renderers.at(0).material;
        imageAssigned = e.sceneView->readPixels();
        unsavedAfterAssign = e.sceneUnsaved;
        return true;
    });
    s.key('S', true);
    s.then([&](EditorContext& e, EditorInput&) { return unsavedAfterSave = e.sceneUnsaved, true; });
    s.key('Z', true);
    s.wait(4);
    s.then([&](EditorContext& e, EditorInput&) {
        undone = e.scene.node(pedestal).renderers.at(0).material;
        imageUndone = e.sceneView->readPixels();
        unsavedAfterUndo = e.sceneUnsaved;
        return true;
    });
    o.script = s.script();
    ASSERT_EQ(runEditor(o), 0);
    ASSERT_TRUE(s.finished()) << "stopped at step " << s.at;
    ASSERT_TRUE(before && assigned && undone);
    EXPECT_EQ(std::filesystem::path(assigned->path).filename(), "silver.mat");
    EXPECT_GT(differingPixels(imageBefore, imageAssigned), 500) << "the pedestal looks silver";
    EXPECT_TRUE(unsavedAfterAssign);
    EXPECT_FALSE(unsavedAfterSave);
    // Ctrl+Z: the old material object, and the very same pixels.
    EXPECT_EQ(undone, before);
    EXPECT_EQ(differingPixels(imageBefore, imageUndone), 0);
    EXPECT_TRUE(unsavedAfterUndo);

    // The saved file names silver.mat for the pedestal, and opens again identically: saved
    // once more unchanged, it is the same bytes.
    std::string saved = readText(scenePath);
    AssetCache assets;
    std::vector<Diagnostic> problems;
    auto reopened = loadGltfScene(scenePath.string(), assets, problems);
    ASSERT_TRUE(reopened);
    EXPECT_FALSE(hasErrors(problems)) << describe(problems);
    const Node& node = reopened->node(reopened->find("Pedestal"));
    EXPECT_EQ(std::filesystem::path(node.renderers.at(0).material->path).filename(), "silver.mat");
    // The pillars share the pedestal's glTF material ("Concrete"): they keep it.
    const Node& pillar = reopened->node(reopened->find("Pillar Left"));
    EXPECT_EQ(pillar.renderers.at(0).material->name, "Concrete");
    ASSERT_TRUE(saveGltfScene(*reopened, scenePath.string(), problems)) << describe(problems);
    EXPECT_EQ(readText(scenePath), saved);
    // And only a few lines differ from the file before the edit.
    std::string original = readText(sourcePath("content/scenes/entrance.gltf"));
    auto lines = [](const std::string& text) {
        std::vector<std::string> out;
        std::stringstream in(text);
        for (std::string line; std::getline(in, line);) out.push_back(line);
        return out;
    };
    std::vector<std::string> a = lines(original), b = lines(saved);
    int changed = std::abs(int(a.size()) - int(b.size()));
    for (size_t i = 0; i < std::min(a.size(), b.size()); ++i) changed += a[i] != b[i];
    EXPECT_LE(changed, 12) << "lines changed by assigning one material";
    std::cout << "assigning silver.mat changed " << changed << " lines of entrance.gltf\n";
}

TEST(EditorScene, SplitsDragAndShiftSpaceMaximizesTheSceneViewAndBack) {
    if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no X display (tools/test.sh starts Xvfb)";
    EditorOptions o = editorOn("content/scenes/entrance.gltf", "");
    Steps s;
    glm::vec2 origin0{0.0f}, size0{0.0f}, origin1{0.0f}, size1{0.0f}, size2{0.0f}, size3{0.0f};
    s.wait(3);
    s.then([&](EditorContext& e, EditorInput& in) {
        origin0 = e.viewOrigin;
        size0 = e.viewSize;
        in.mouse = {e.viewOrigin.x, e.viewOrigin.y + 100.0f};  // on the hierarchy's edge
        return true;
    });
    s.then([](EditorContext&, EditorInput& in) { return in.buttons[0] = true; });
    for (int i = 0; i < 5; ++i)
        s.then([](EditorContext&, EditorInput& in) {
            in.mouse.x += 20.0f;
            return true;
        });
    s.then([](EditorContext&, EditorInput& in) { return !(in.buttons[0] = false); });
    s.wait(2);
    s.then([&](EditorContext& e, EditorInput&) {
        origin1 = e.viewOrigin;
        size1 = e.viewSize;
        return true;
    });
    s.key(GLFW_KEY_SPACE, false, true);  // Shift+Space over the scene view
    s.then([&](EditorContext& e, EditorInput&) { return size2 = e.viewSize, true; });
    s.key(GLFW_KEY_SPACE, false, true);
    s.then([&](EditorContext& e, EditorInput&) { return size3 = e.viewSize, true; });
    o.script = s.script();
    ASSERT_EQ(runEditor(o), 0);
    ASSERT_TRUE(s.finished()) << "stopped at step " << s.at;
    EXPECT_NEAR(origin1.x - origin0.x, 100.0f, 2.0f) << "the hierarchy grew by the drag";
    EXPECT_NEAR(size1.x, size0.x - 100.0f, 2.0f);
    EXPECT_NEAR(size2.x, float(o.width), 1.0f) << "maximized, the view is as wide as the window";
    EXPECT_GT(size2.y, size1.y + 100.0f);
    EXPECT_EQ(size3, size1) << "and back as it was";
}

TEST(EditorScene, ACreatedSpotLightOutlivesPlayAndStopAndThePlayChangesDoNot) {
    if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no X display (tools/test.sh starts Xvfb)";
    EditorOptions o = editorOn("content/scenes/entrance.gltf", "");
    Steps s;
    size_t opened = 0;
    bool created = false, playing = false, stillThere = false, undoneAfterStop = false;
    SceneState beforePlay;
    glm::vec3 pointBefore{0.0f}, playedAt{0.0f};
    s.wait(4);
    s.then([&](EditorContext& e, EditorInput&) { return opened = e.scene.nodes.size(), true; });
    s.click("Create");
    s.click("Spot Light");
    s.then([&](EditorContext& e, EditorInput&) {
        NodeId spot = e.scene.find("Spot Light");
        created = spot != kNoNode && e.scene.node(spot).light &&
                  e.scene.node(spot).light->type == LightType::Spot && e.selection == spot;
        beforePlay = SceneState::of(e.scene);
        pointBefore = e.scene.node(e.scene.find("Point")).local.translation;
        return true;
    });
    s.click("Play");
    s.then([&](EditorContext& e, EditorInput&) {
        playing = e.playing;
        // While playing, the user moves the new light and an old one: Stop undoes both.
        e.scene.node(e.scene.find("Spot Light")).local.translation += glm::vec3(0, 1, 0);
        e.scene.node(e.scene.find("Point")).local.translation += glm::vec3(1, 0, 0);
        return true;
    });
    s.wait(3);
    // Three frames of Play later the moved light is still moved: Play keeps its changes
    // until Stop.
    s.then([&](EditorContext& e, EditorInput&) {
        playedAt = e.scene.node(e.scene.find("Point")).local.translation;
        return true;
    });
    s.click("Stop");
    s.then([&](EditorContext& e, EditorInput&) {
        stillThere = !e.playing && beforePlay.matches(e.scene);
        return true;
    });
    // Play / Stop left the history as it was: the next undo takes the created light away.
    s.key('Z', true);
    s.then([&](EditorContext& e, EditorInput&) {
        undoneAfterStop = e.scene.find("Spot Light") == kNoNode && e.scene.nodes.size() == opened;
        return true;
    });
    o.script = s.script();
    ASSERT_EQ(runEditor(o), 0);
    ASSERT_TRUE(s.finished()) << "stopped at step " << s.at;
    EXPECT_TRUE(created) << "Create > Spot Light made and selected a spot light";
    EXPECT_TRUE(playing);
    EXPECT_NE(playedAt, pointBefore);
    EXPECT_TRUE(stillThere) << "after Stop, the scene is exactly as before Play";
    EXPECT_TRUE(undoneAfterStop);
}

TEST(EditorScene, DuplicateThenDeleteTheCopyUndoBothRedoBoth) {
    if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no X display (tools/test.sh starts Xvfb)";
    EditorOptions o = editorOn("content/scenes/entrance.gltf", "Pedestal");
    Steps s;
    std::vector<std::string> seen;  // after each key: is there a copy, and how many nodes
    auto look = [&](EditorContext& e, EditorInput&) {
        seen.push_back(std::to_string(e.scene.nodes.size()) +
                       (e.scene.find("Pedestal (1)") != kNoNode ? " copy" : " no copy"));
        return true;
    };
    s.wait(4);
    s.then(look);
    s.key('D', true);  // Ctrl+D
    s.then(look);
    s.key(GLFW_KEY_DELETE);  // the copy is selected: it goes
    s.then(look);
    s.key('Z', true);
    s.then(look);
    s.key('Z', true);
    s.then(look);
    s.key('Z', true, true);  // Ctrl+Shift+Z
    s.then(look);
    s.key('Y', true);  // Ctrl+Y redoes too
    s.then(look);
    o.script = s.script();
    ASSERT_EQ(runEditor(o), 0);
    ASSERT_TRUE(s.finished()) << "stopped at step " << s.at;
    int n = 0;
    ASSERT_FALSE(seen.empty());
    n = std::stoi(seen[0]);
    std::string with = std::to_string(n + 1) + " copy", without = std::to_string(n) + " no copy";
    EXPECT_EQ(seen,
              (std::vector<std::string>{without, with, without, with, without, with, without}));
}

// [SECTION] The truth view (docs/shadows.md)
// Pixels of `image` inside the rectangle at `origin` of `size` (window pixels) near `rgb`.
long pixelsNear(const Image& image, glm::vec2 origin, glm::vec2 size, const uint8_t (&rgb)[3]) {
    long n = 0;
    for (int y = int(origin.y); y < int(origin.y + size.y) && y < image.height; ++y)
        for (int x = int(origin.x); x < int(origin.x + size.x) && x < image.width; ++x) {
            const uint8_t* p = &image.rgba[(size_t(y) * image.width + x) * 4];
            n += std::abs(p[0] - rgb[0]) <= 12 && std::abs(p[1] - rgb[1]) <= 24 &&
                 std::abs(p[2] - rgb[2]) <= 24;
        }
    return n;
}

long outsideBandOf(const ShadowComparison& c, ShadowVerdict v) {
    return long(std::count(c.verdicts.begin(), c.verdicts.end(), v));
}

// The light's bias set to 0 as the inspector's field would (the next frame records it).
void zeroBias(Steps& s, const std::string& light) {
    s.then([light](EditorContext& e, EditorInput&) {
        e.scene.node(e.scene.find(light)).light->shadowBias = 0.0f;
        return true;
    });
    s.wait(2);
}

// Waits until the truth view has computed what the scene view shows now.
void truthShown(Steps& s) {
    s.then([](EditorContext& e, EditorInput&) { return e.truth && e.truth->computed() > 0; });
    s.wait(2);
}

TEST(EditorScene, TheTruthViewShowsAcneInMagentaWhenTheBiasIsZero) {
    if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no X display (tools/test.sh starts Xvfb)";
    EditorOptions o = editorOn("content/scenes/shadow-resting-spot.gltf", "Spot");
    std::string screenshot = (std::filesystem::temp_directory_path() /
                              ("loom-editor-truth-view-" + std::to_string(::getpid()) + ".png"))
                                 .string();
    if (const char* images = std::getenv("LOOM_TEST_IMAGES"))
        screenshot = std::string(images) + "/editor-truth-view.png";
    o.screenshot = screenshot;
    Steps s;
    Image before;
    glm::vec2 origin{0.0f}, size{0.0f};
    ShadowComparison shown;
    std::string light;
    s.wait(4);
    zeroBias(s, "Spot");
    s.then(
        [&](EditorContext& e, EditorInput&) { return before = e.sceneView->readPixels(), true; });
    s.click("Truth view");
    truthShown(s);
    s.then([](EditorContext& e, EditorInput& in) {  // off the toolbar: no tooltip over the view
        in.mouse = e.viewOrigin + glm::vec2(e.viewSize.x * 0.5f, 8.0f);
        return true;
    });
    s.wait(2);
    s.then([&](EditorContext& e, EditorInput&) {
        origin = e.viewOrigin;
        size = e.viewSize;
        light = e.truth->lights().at(0).name;
        shown = e.truth->lights().at(0).comparison;
        return true;
    });
    o.script = s.script();
    ASSERT_EQ(runEditor(o), 0);
    ASSERT_TRUE(s.finished()) << "stopped at step " << s.at;
    EXPECT_EQ(light, "Spot") << "the selected light";
    EXPECT_GT(shown.outsideBandPixels, 10) << "acne";
    EXPECT_GT(shown.falseShadow, 2 * shown.falseLit);
    // On screen, the false shadow outside the band is magenta (the counts' box covers a corner).
    std::vector<Diagnostic> problems;
    std::optional<Image> window = loadImage(screenshot, problems);
    ASSERT_TRUE(window) << describe(problems);
    long marked = pixelsNear(*window, origin, size, kTruthFalseShadow);
    long markedBefore = pixelsNear(before, glm::vec2(0.0f), size, kTruthFalseShadow);
    EXPECT_GT(marked, outsideBandOf(shown, ShadowVerdict::FalseShadowOut) / 2) << marked;
    EXPECT_LT(markedBefore, marked / 20) << "the scene itself is not magenta";
}

TEST(EditorScene, FixBiasFromZeroLeavesNoWrongPixelOutsideTheBandInOneUndoStep) {
    if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no X display (tools/test.sh starts Xvfb)";
    EditorOptions o = editorOn("content/scenes/shadow-resting-spot.gltf", "");
    Steps s;
    float fixed = -1.0f, undone = -1.0f, redone = -1.0f;
    ShadowComparison atZero, afterFix, afterUndo;
    NodeId spot = kNoNode;
    s.wait(4);
    s.then([&](EditorContext& e, EditorInput&) {
        spot = shadowCastingLights(e.scene).at(0);
        return true;
    });
    s.then([&](EditorContext& e, EditorInput&) {
        e.scene.node(spot).light->shadowBias = 0.0f;
        return true;
    });
    s.wait(2);
    s.click("Truth view");  // nothing selected: every shadow-casting light (the one)
    truthShown(s);
    s.then([&](EditorContext& e, EditorInput&) {
        return atZero = e.truth->lights().at(0).comparison, true;
    });
    s.click("Fix bias");
    s.then([&](EditorContext& e, EditorInput&) {
        fixed = e.scene.node(spot).light->shadowBias;
        afterFix = e.truth->lights().at(0).comparison;
        return true;
    });
    s.key('Z', true);
    s.wait(2);
    s.then([&](EditorContext& e, EditorInput&) {
        undone = e.scene.node(spot).light->shadowBias;
        afterUndo = e.truth->lights().at(0).comparison;
        return true;
    });
    s.key('Z', true, true);
    s.then([&](EditorContext& e, EditorInput&) {
        return redone = e.scene.node(spot).light->shadowBias, true;
    });
    o.script = s.script();
    ASSERT_EQ(runEditor(o), 0);
    ASSERT_TRUE(s.finished()) << "stopped at step " << s.at;
    EXPECT_GT(atZero.outsideBandPixels, 0);
    EXPECT_GT(fixed, 0.0f);
    EXPECT_EQ(afterFix.outsideBandPixels, 0);
    EXPECT_LE(afterFix.mismatchPercent, 0.1);
    EXPECT_EQ(undone, 0.0f) << "one Ctrl+Z puts the bias back";
    EXPECT_EQ(afterUndo.wrongPixels, atZero.wrongPixels) << "and the view shows its acne again";
    EXPECT_EQ(redone, fixed);
}

TEST(EditorScene, TheTruthViewFollowsALightDragTheCameraAndPlay) {
    if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no X display (tools/test.sh starts Xvfb)";
    EditorOptions o = editorOn("content/scenes/entrance.gltf", "Point");
    Steps s;
    int first = 0, afterDrag = 0, afterOrbit = 0;
    std::vector<std::string> names;
    long leaks = 0, leaksBefore = 0;
    bool played = false;
    s.wait(4);
    s.click("Truth view");
    truthShown(s);
    s.then([&](EditorContext& e, EditorInput&) {
        first = e.truth->computed();
        for (const LightTruth& l : e.truth->lights()) names.push_back(l.name);
        leaksBefore = e.truth->lights().at(0).comparison.falseLit;
        return e.gizmo.visible;
    });
    dragHandle(s, 0, {120.0f, 0.0f}, false);
    s.then([&](EditorContext& e, EditorInput&) { return afterDrag = e.truth->computed(), true; });
    s.then([](EditorContext& e, EditorInput& in) {  // orbit: a right-drag over the view
        in.mouse = e.viewOrigin + e.viewSize * glm::vec2(0.3f, 0.6f);
        return in.buttons[1] = true;
    });
    for (int i = 0; i < 4; ++i)
        s.then([](EditorContext&, EditorInput& in) { return in.mouse.x += 20.0f, true; });
    s.then([](EditorContext&, EditorInput& in) { return !(in.buttons[1] = false); });
    s.wait(2);
    s.then([&](EditorContext& e, EditorInput&) { return afterOrbit = e.truth->computed(), true; });
    s.click("Play");
    // The entrance's Shadow Switch turns SHADOW off a second into Play: the truth view shows
    // the point light's shadows as light that should not be there.
    s.then([&](EditorContext& e, EditorInput&) {
        played = e.playing;
        leaks = std::max(leaks, e.truth->lights().at(0).comparison.falseLit);
        return leaks > leaksBefore + 2000;
    });
    s.click("Stop");
    o.script = s.script(900);
    ASSERT_EQ(runEditor(o), 0);
    ASSERT_TRUE(s.finished()) << "stopped at step " << s.at << " (leaks " << leaks << ")";
    EXPECT_EQ(names, std::vector<std::string>{"Point"}) << "the selected light only";
    EXPECT_GE(afterDrag, first + 8) << "once a frame while the light is dragged";
    EXPECT_GT(afterOrbit, afterDrag) << "the camera moved";
    EXPECT_TRUE(played);
    EXPECT_GT(leaks, leaksBefore + 2000);
}

}  // namespace
}  // namespace loom
