// Killing the editor at any moment leaves the graph material it is saving either as it was or
// as it became, never broken: the editor is started on a scene, edits the floor's graph every
// frame (so it saves all the time), and is killed with SIGKILL at a random moment, many times.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <random>
#include <thread>

#include <engine/editor.h>
#include <plugin/graph_plugin.h>
#include <plugin/graph_session.h>

#include "../engine/render_support.h"

namespace loom {
namespace {

using namespace loom::test;
namespace fs = std::filesystem;

// The child: the editor on `scene` with its floor selected, editing the floor's graph every
// frame; every edit is saved (at most every 100 ms, as the editor does). Its first edit names
// the first node after `round`, so that its first save differs from every earlier round's file.
[[noreturn]] void editForever(const fs::path& scene, int round) {
    plugin::registerGraphEditor();
    EditorOptions o;
    o.scene = scene.string();
    o.width = 640;
    o.height = 360;
    o.select = "Floor";
    o.script = [round, named = false](EditorContext&, EditorInput&, int frame) mutable {
        auto* plugin = plugin::GraphEditorPlugin::instance();
        if (!plugin || !plugin->session()) return true;
        const auto& nodes = plugin->session()->document().graph.nodes;
        if (nodes.size() < 2) return true;
        if (!named) {
            plugin->session()->apply(sg::op::Rename{nodes[0].id, "round " + std::to_string(round)});
            named = true;
            return true;
        }
        const sg::Node& node = nodes[1 + size_t(frame) % (nodes.size() - 1)];
        plugin->session()->apply(
            sg::op::Move{node.id, {double(frame % 97) * 3.0, double(frame % 89) * 5.0}});
        // A long name every other frame: the file grows to ~20 kB and shrinks again, so a kill
        // has a write to land in.
        if (frame % 2 == 0) {
            plugin->session()->apply(
                sg::op::Rename{node.id, frame % 4 == 0 ? std::string(20000, 'x') : ""});
        }
        return true;
    };
    _exit(runEditor(o));
}

// Waits until `file` no longer reads `before` (the editor has saved), at most `limit`, and not
// after the editor `child` has exited.
bool waitForChange(const fs::path& file, const std::string& before, pid_t child,
                   std::chrono::seconds limit) {
    auto until = std::chrono::steady_clock::now() + limit;
    while (std::chrono::steady_clock::now() < until) {
        if (readText(file) != before) return true;
        siginfo_t info{};
        if (waitid(P_PID, id_t(child), &info, WEXITED | WNOHANG | WNOWAIT) == 0 && info.si_pid)
            return false;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
}

TEST(EditorKill, AMaterialSavedWhileTheEditorIsKilledAlwaysLoads) {
    if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no X display (tools/test.sh starts Xvfb)";
    fs::path dir = scratchDir("editor-kill");
    fs::copy(sourcePath("content"), dir / "content", fs::copy_options::recursive);
    fs::path scene = dir / "content" / "scenes" / "shadows.gltf";
    fs::path material = dir / "content" / "materials" / "stone-floor.mat";
    std::string original = readText(material);
    sg::NodeLibrary library = sg::NodeLibrary::builtIn();
    library.loadDirectory(dir / "content" / "nodes");

    std::mt19937 random(12345);
    std::uniform_int_distribution<int> delayMs(0, 2500);
    const int kRounds = 12;
    for (int round = 0; round < kRounds; ++round) {
        pid_t child = fork();
        ASSERT_GE(child, 0);
        if (child == 0) editForever(scene, round);
        // The kill lands at a random moment after the editor's first save: how long it takes
        // to get there depends on the machine's load, not on the test.
        bool saving = waitForChange(material, original, child, std::chrono::seconds(120));
        EXPECT_TRUE(saving) << "round " << round
                            << ": the editor did not save (in 120 s, while it ran)";
        std::this_thread::sleep_for(std::chrono::milliseconds(delayMs(random)));
        ASSERT_EQ(kill(child, SIGKILL), 0);
        int status = 0;
        waitpid(child, &status, 0);
        EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL)
            << "round " << round << ": the editor "
            << (WIFSIGNALED(status) ? "died of signal " + std::to_string(WTERMSIG(status))
                                    : "exited with status " + std::to_string(WEXITSTATUS(status)))
            << " before it was killed";

        std::string text = readText(material);
        sg::Diagnostics problems;
        sg::LoadOptions load;
        load.file = material;
        load.projectRoot = dir / "content";
        sg::MaterialAsset asset = sg::parseMaterial(text, library, load, problems);
        EXPECT_FALSE(sg::hasErrors(problems)) << "round " << round << ":\n" << text.substr(0, 400);
        EXPECT_FALSE(asset.document.graph.nodes.empty()) << "round " << round;
        original = text;
    }
}

}  // namespace
}  // namespace loom
