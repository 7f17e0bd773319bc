// A fast start (`loom edit`'s default) shows the scene at once with placeholders, then each
// object as its programs arrive; the first frame with nothing pending is the frame the editor
// draws when it builds every program before its first frame.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <fstream>

#include <engine/editor.h>
#include <engine/image.h>
#include <plugin/graph_plugin.h>

#include "../engine/render_support.h"

namespace loom {
namespace {

using namespace loom::test;
namespace fs = std::filesystem;

struct Seen {
    int firstPending = -1;  // the first frame's pending passes
    int framesToFinal = 0;  // frames drawn until nothing was pending
};

// In a child process (the editor must be its process's only GLFW): opens `scene`, waits for
// the first frame with nothing pending (at most 600 frames), writes the scene view's image of
// the frame after it to `image` and what it saw to `seen`.
void runChild(const fs::path& scene, bool fast, const fs::path& image, const fs::path& seen) {
    pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        plugin::registerGraphEditor();
        EditorOptions o;
        o.scene = scene.string();
        o.width = 640;
        o.height = 360;
        o.startFast = fast;
        Seen s;
        o.script = [&](EditorContext& e, EditorInput&, int frame) {
            if (frame == 1) s.firstPending = e.sceneStats.pending;
            if (frame == 0 || e.sceneStats.pending > 0) return frame < 600;
            if (s.framesToFinal == 0) {
                s.framesToFinal = frame;
                return true;  // one more frame: the same image, drawn with nothing pending
            }
            writePng(image.string(), e.sceneView->readPixels());
            return false;
        };
        int status = runEditor(o);
        std::ofstream(seen) << s.firstPending << ' ' << s.framesToFinal << '\n';
        _exit(status);
    }
    int status = 0;
    waitpid(child, &status, 0);
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "the editor failed";
}

Seen readSeen(const fs::path& file) {
    Seen s;
    std::ifstream(file) >> s.firstPending >> s.framesToFinal;
    return s;
}

TEST(EditorStartup, AFastStartEndsInTheFrameBuiltAllAtOnce) {
    if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no X display (tools/test.sh starts Xvfb)";
    fs::path dir = scratchDir("editor-startup");
    fs::path scene = sourcePath("content/scenes/shadows.gltf");
    runChild(scene, true, dir / "fast.png", dir / "fast.txt");
    runChild(scene, false, dir / "whole.png", dir / "whole.txt");
    Seen fast = readSeen(dir / "fast.txt"), whole = readSeen(dir / "whole.txt");
    // The fast start's first frame had passes waiting for their programs (placeholders); the
    // other had none.
    EXPECT_GT(fast.firstPending, 0);
    EXPECT_EQ(whole.firstPending, 0);
    EXPECT_GE(fast.framesToFinal, 1);
    std::vector<Diagnostic> problems;
    auto a = loadImage((dir / "fast.png").string(), problems);
    auto b = loadImage((dir / "whole.png").string(), problems);
    ASSERT_TRUE(a && b);
    EXPECT_EQ(differingPixels(*a, *b), 0) << "see " << dir;
}

// A scene with nothing to build (a light, no object) has its final frame too: nothing waits
// for a program that never comes.
TEST(EditorStartup, ASceneWithoutObjectsReachesItsFinalFrame) {
    if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no X display (tools/test.sh starts Xvfb)";
    fs::path dir = scratchDir("editor-startup-empty");
    fs::path scene = dir / "sun.gltf";
    std::ofstream(scene) << R"({"asset": {"version": "2.0"}, "scene": 0,
        "scenes": [{"nodes": [0]}], "extensionsUsed": ["KHR_lights_punctual"],
        "extensions": {"KHR_lights_punctual": {"lights": [{"type": "directional"}]}},
        "nodes": [{"name": "Sun", "extensions": {"KHR_lights_punctual": {"light": 0}}}]})";
    runChild(scene, true, dir / "fast.png", dir / "fast.txt");
    Seen fast = readSeen(dir / "fast.txt");
    EXPECT_GE(fast.framesToFinal, 1) << "still pending after 600 frames";
    EXPECT_TRUE(fs::exists(dir / "fast.png"));
}

}  // namespace
}  // namespace loom
