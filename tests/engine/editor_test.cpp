// The editor shell: picking, and the real window under Xvfb with a plugin attached.
#include <engine/editor.h>
#include <gtest/gtest.h>

#include <GLFW/glfw3.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>

#include "render_support.h"

#include <plugin/graph_materials.h>

// The content has graph materials: load them as `loom` does.
static const bool kGraphMaterials = (loom::plugin::registerGraphMaterials(), true);

namespace loom {
namespace {

using namespace loom::test;

TEST(Picking, TheNearestObjectUnderTheRayIsPicked) {
    AssetCache assets;
    std::vector<Diagnostic> problems;
    auto scene = loadGltfScene(sourcePath("content/scenes/shadows.gltf"), assets, problems);
    ASSERT_TRUE(scene);
    NodeId sphere = scene->find("Sphere"), floor = scene->find("Floor");
    glm::vec3 center = glm::vec3(scene->worldMatrix(sphere)[3]);
    // Straight down through the sphere: the sphere is above the floor, so it wins.
    EXPECT_EQ(pickNode(*scene, center + glm::vec3(0, 5, 0), {0, -1, 0}), sphere);
    // Down beside it: the floor.
    EXPECT_EQ(pickNode(*scene, center + glm::vec3(3, 5, 0), {0, -1, 0}), floor);
    // Up into the sky: nothing.
    EXPECT_EQ(pickNode(*scene, center + glm::vec3(0, 5, 0), {0, 1, 0}), kNoNode);
}

TEST(Inspector, RotationAnglesKeepGoingPastNinetyDegrees) {
    EulerAngles angles;
    glm::quat rotation(1.0f, 0.0f, 0.0f, 0.0f);
    EXPECT_NEAR(glm::length(angles.degrees(3, rotation)), 0.0f, 1e-4f);
    // Turning a node about the vertical axis by dragging Y from 89 to 100: the field shows
    // 100 (not the equivalent (180, 80, 180), from which a drag could not go on), and the
    // node is turned 100 degrees.
    for (int step = 0; step <= 22; ++step) {  // 89, 89.5, ... 100
        glm::vec3 shown = angles.degrees(3, rotation);
        shown.y = 89.0f + 0.5f * float(step);
        rotation = angles.set(shown);
    }
    glm::vec3 shown = angles.degrees(3, rotation);
    EXPECT_NEAR(shown.x, 0.0f, 1e-3f);
    EXPECT_NEAR(shown.y, 100.0f, 1e-3f);
    EXPECT_NEAR(shown.z, 0.0f, 1e-3f);
    glm::vec3 forward = rotation * glm::vec3(0.0f, 0.0f, 1.0f);
    EXPECT_NEAR(forward.x, std::sin(glm::radians(100.0f)), 1e-4f);
    EXPECT_NEAR(forward.z, std::cos(glm::radians(100.0f)), 1e-4f);
    // A rotation changed elsewhere (Stop, an undo) or another node shows its own angles.
    glm::quat other = glm::angleAxis(glm::radians(30.0f), glm::vec3(1.0f, 0.0f, 0.0f));
    EXPECT_NEAR(angles.degrees(3, other).x, 30.0f, 1e-3f);
    EXPECT_NEAR(angles.degrees(4, rotation).y, glm::degrees(glm::eulerAngles(rotation)).y, 1e-3f);
}

struct CountingPlugin : EditorPlugin {
    static inline int frames = 0, panels = 0;
    const char* name() const override { return "Counting"; }
    bool hasPanel() const override { return true; }
    void drawPanel(EditorContext& e) override {
        ++panels;
        EXPECT_GT(e.scene.nodes.size(), 0u);
    }
    void onFrame(EditorContext&, float) override { ++frames; }
};

TEST(EditorWindow, OpensTheSceneWithPanelsAndPlugins) {
    if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no X display (tools/test.sh starts Xvfb)";
    registerEditorPlugin([] { return std::make_unique<CountingPlugin>(); });
    auto shot = scratchDir("editor") / "editor.png";
    EditorOptions o;
    o.scene = sourcePath("content/scenes/shadows.gltf");
    o.width = 1280;
    o.height = 720;
    o.frames = 3;
    o.screenshot = shot.string();
    ASSERT_EQ(runEditor(o), 0);
    EXPECT_EQ(CountingPlugin::frames, 3);
    EXPECT_EQ(CountingPlugin::panels, 3);
    std::vector<Diagnostic> problems;
    auto image = loadImage(shot.string(), problems);
    ASSERT_TRUE(image);
    // The scene view (left half of the centre, since the plugin takes the right half, above
    // the asset browser) shows the lit floor; the hierarchy on the left is UI-dark.
    glm::u8vec4 scene = pixel(*image, 240 + 180, 420);
    EXPECT_GT(int(scene.r) + scene.g + scene.b, 180);  // the lit stone floor
    glm::u8vec4 hierarchy = pixel(*image, 120, 400);
    EXPECT_LT(int(hierarchy.r) + hierarchy.g + hierarchy.b, 120);
}

// On a screen smaller than the default 1600x900 (CI's Xvfb is 1280x800) the window shrinks to
// the screen's work area, so the inspector on the right is not off the screen.
// The primary monitor's work area, asked in a child process, so that the editor is the process's
// first and only GLFW (glfw/glfw#2134). The failures once put down to that were the X server's
// reset when its last client left (tools/test.sh now starts Xvfb with -noreset).
static bool screenWorkArea(int& width, int& height) {
    int fds[2];
    if (pipe(fds) != 0) return false;
    pid_t child = fork();
    if (child == 0) {
        close(fds[0]);
        int area[4] = {0, 0, 0, 0};
        if (glfwInit()) {
            glfwGetMonitorWorkarea(glfwGetPrimaryMonitor(), &area[0], &area[1], &area[2], &area[3]);
            glfwTerminate();
        }
        ssize_t written = write(fds[1], area, sizeof(area));
        _exit(written == ssize_t(sizeof(area)) ? 0 : 1);
    }
    close(fds[1]);
    int area[4] = {0, 0, 0, 0};
    bool read_all = child > 0 && read(fds[0], area, sizeof(area)) == ssize_t(sizeof(area));
    close(fds[0]);
    int status = 0;
    if (child > 0) waitpid(child, &status, 0);
    width = area[2];
    height = area[3];
    return read_all && WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

TEST(EditorWindow, TheDefaultSizeFitsTheScreen) {
    if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no X display (tools/test.sh starts Xvfb)";
    int areaW = 0, areaH = 0;
    ASSERT_TRUE(screenWorkArea(areaW, areaH));
    ASSERT_GT(areaW, 0);
    auto shot = scratchDir("editor") / "default-size.png";
    EditorOptions o;
    o.scene = sourcePath("content/scenes/shadows.gltf");
    o.frames = 2;
    o.screenshot = shot.string();
    ASSERT_EQ(o.width, 1600);
    ASSERT_EQ(o.height, 900);
    ASSERT_EQ(runEditor(o), 0);
    std::vector<Diagnostic> problems;
    auto image = loadImage(shot.string(), problems);
    ASSERT_TRUE(image);
    EXPECT_EQ(image->width, std::min(1600, areaW));
    EXPECT_EQ(image->height, std::min(900, areaH));
}

}  // namespace
}  // namespace loom
