// The editor driven as a user drives it, in its real window under Xvfb, through the editor's
// own input layer (EditorOptions::script): open the entrance scene, click the steel wall, add
// a Multiply between a color and the BRDF in the graph panel and wire it, and see the wall
// change in the scene view; undo and see it change back; Play lets the scene's game code
// switch SHADOW, which changes the floor; Stop puts everything back.
#include <gtest/gtest.h>
#include <imgui.h>

#include <GLFW/glfw3.h>

#include <deque>
#include <functional>
#include <map>
#include <set>

#include <engine/editor.h>
#include <engine/project.h>
#include <plugin/graph_editor.h>
#include <plugin/graph_plugin.h>
#include <plugin/graph_session.h>

#include "../engine/render_support.h"
#include "editor_script.h"

namespace loom {
namespace {

using namespace loom::test;
namespace fs = std::filesystem;

// The mean absolute difference per channel of the lower third of two scene-view images.
float floorDifference(const Image& a, const Image& b) {
    double sum = 0.0;
    size_t n = 0;
    for (int y = a.height * 2 / 3; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) {
            glm::u8vec4 p = pixel(a, x, y), q = pixel(b, x, y);
            sum += std::abs(p.r - q.r) + std::abs(p.g - q.g) + std::abs(p.b - q.b);
            n += 3;
        }
    return n ? float(sum / n) : 0.0f;
}

TEST(EditorGraph, EditTheSteelWallsGraphUndoAndPlayTest) {
    if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no X display (tools/test.sh starts Xvfb)";
    plugin::registerGraphEditor();
    fs::path content = contentCopy();
    Script s;
    glm::vec2 wallAt{0.0f};
    glm::vec3 before{0.0f}, edited{0.0f}, undone{0.0f};
    sg::NodeId multiply = sg::kNoNode, source = sg::kNoNode, brdf = sg::kNoNode;
    Image stopped, toggled, restored;
    std::string keywordBefore = "unset", keywordAfter;
    bool switched = false;
    std::string savedWhileEdited;

    s.wait(3);
    // Where to click the steel wall: a place in the scene view where the wall is in front
    // (the doorway and the pillars are not) and the light does not saturate it.
    s.then([&](EditorContext& e, EditorInput&) {
        NodeId wall = e.scene.find("Steel Wall");
        EXPECT_NE(wall, kNoNode);
        Image image = e.sceneView->readPixels();
        glm::mat4 inverse = glm::inverse(e.view.projection * e.view.view);
        float best = -1.0f;
        for (int y = 8; y < image.height - 8; y += 12)
            for (int x = 8; x < image.width - 8; x += 12) {
                glm::vec2 ndc(2.0f * (x + 0.5f) / image.width - 1.0f,
                              1.0f - 2.0f * (y + 0.5f) / image.height);
                glm::vec4 a = inverse * glm::vec4(ndc, -1.0f, 1.0f),
                          b = inverse * glm::vec4(ndc, 1.0f, 1.0f);
                glm::vec3 from = glm::vec3(a) / a.w, to = glm::vec3(b) / b.w;
                if (pickNode(e.scene, from, glm::normalize(to - from)) != wall) continue;
                glm::u8vec4 p = pixel(image, x, y);
                float brightness = std::max({p.r, p.g, p.b});
                if (brightness < 200.0f && brightness > best) {  // lit, not saturated
                    best = brightness;
                    wallAt = e.viewOrigin + glm::vec2(x + 0.5f, y + 0.5f);
                }
            }
        EXPECT_GT(best, 20.0f) << "no lit part of the wall in view";
        return true;
    });
    s.click([&] { return wallAt; });
    s.waitForShader();
    s.then([&](EditorContext& e, EditorInput&) {
        EXPECT_EQ(e.selection, e.scene.find("Steel Wall"));
        before = meanColor(e, wallAt, 3);
        // The color that feeds the BRDF: what drives the Ward node's Diffuse.
        auto* session = plugin::GraphEditorPlugin::instance()->session();
        for (const auto& node : session->document().graph.nodes) {
            if (node.type != "Ward") continue;
            brdf = node.id;
            if (const sg::Slot* diffuse = node.findSlot("Diffuse"); diffuse && diffuse->connection)
                source = diffuse->connection->source.node;
        }
        EXPECT_NE(source, sg::kNoNode);
        return true;
    });
    // The graph opens at a readable zoom, centred on its Output node: Home with the mouse
    // over the canvas shows all of it, as a user would before wiring across it.
    s.move([] {
        plugin::ScreenRect canvas = plugin::GraphEditorPlugin::instance()->editor().canvasRect();
        return glm::vec2((canvas.min.x + canvas.max.x) * 0.5f,
                         (canvas.min.y + canvas.max.y) * 0.5f);
    });
    s.keys({GLFW_KEY_HOME}, false);
    s.wait(2);
    // Add a Multiply: right-click the canvas, type, Enter.
    s.click(
        [] {
            auto& editor = plugin::GraphEditorPlugin::instance()->editor();
            plugin::ScreenRect canvas = editor.canvasRect();
            return glm::vec2(canvas.min.x + 30.0f, canvas.max.y - 30.0f);
        },
        1);
    s.wait(2);
    s.then([](EditorContext&, EditorInput& in) {
        in.text = "Multiply";
        return true;
    });
    s.wait(2);
    s.keys({GLFW_KEY_ENTER}, false);
    s.wait(2);
    s.then([&](EditorContext&, EditorInput&) {
        for (const auto& node :
             plugin::GraphEditorPlugin::instance()->session()->document().graph.nodes)
            if (node.type == "Multiply") multiply = std::max(multiply, node.id);
        EXPECT_GT(multiply, source) << "no new Multiply node";
        return true;
    });
    auto slot = [&](const sg::NodeId& node, const char* name, bool output) {
        return [&node, name, output] {
            auto at = plugin::GraphEditorPlugin::instance()->editor().slotScreenPosition(node, name,
                                                                                         output);
            return at ? toGlm(*at) : glm::vec2(-1.0f);
        };
    };
    s.drag(slot(source, "Out", true), slot(multiply, "A", false));
    s.drag(slot(source, "Out", true), slot(multiply, "B", false));
    s.drag(slot(multiply, "Out", true), slot(brdf, "Diffuse", false));
    s.waitForShader();
    s.then([&](EditorContext& e, EditorInput&) {
        edited = meanColor(e, wallAt, 3);
        savedWhileEdited = readText(content / "materials" / "brushed-steel.mat");
        return true;
    });
    // Undo the three wires and the node: Ctrl+Z, pressed and released, until there is
    // nothing left to undo (a press can land in a frame where a widget still holds the
    // keyboard, as it can for a user).
    auto presses = std::make_shared<int>(0);
    s.then([presses](EditorContext&, EditorInput& in) {
        auto* session = plugin::GraphEditorPlugin::instance()->session();
        if (!in.keys.empty()) {
            in.keys.clear();
            in.ctrl = false;
            return false;
        }
        if (!session->canUndo()) return true;
        EXPECT_LT(++*presses, 12) << "Ctrl+Z does not undo";
        in.keys = {'Z'};
        in.ctrl = true;
        return *presses >= 12;
    });
    s.waitForShader();
    s.then([&](EditorContext& e, EditorInput&) {
        undone = meanColor(e, wallAt, 3);
        stopped = e.sceneView->readPixels();
        auto it = globalKeywords().find("SHADOW");
        keywordBefore = it == globalKeywords().end() ? "unset" : (it->second ? "on" : "off");
        return true;
    });
    // Play: the scene's "Shadow Switch" toggles SHADOW every second.
    s.click([] { return glm::vec2(24.0f, 16.0f); });
    s.then([&](EditorContext& e, EditorInput&) {
        EXPECT_TRUE(e.playing);
        auto it = globalKeywords().find("SHADOW");
        if (it == globalKeywords().end() || it->second) return false;  // until it switches off
        switched = true;
        return true;
    });
    s.wait(2);
    s.then([&](EditorContext& e, EditorInput&) {
        toggled = e.sceneView->readPixels();
        return true;
    });
    s.click([] { return glm::vec2(24.0f, 16.0f); });  // Stop
    s.wait(2);
    s.then([&](EditorContext& e, EditorInput&) {
        EXPECT_FALSE(e.playing);
        restored = e.sceneView->readPixels();
        auto it = globalKeywords().find("SHADOW");
        keywordAfter = it == globalKeywords().end() ? "unset" : (it->second ? "on" : "off");
        return true;
    });

    ASSERT_EQ(runScript(content, s, 1280, 720), 0);
    ASSERT_TRUE(s.steps.empty());

    auto differs = [](glm::vec3 a, glm::vec3 b) { return glm::length(a - b); };
    std::cerr << "wall at (" << wallAt.x << ", " << wallAt.y << "): before " << before.x << " "
              << before.y << " " << before.z << ", edited " << edited.x << " " << edited.y << " "
              << edited.z << ", undone " << undone.x << " " << undone.y << " " << undone.z
              << "; floor with SHADOW off differs by " << floorDifference(stopped, toggled)
              << ", after Stop by " << floorDifference(stopped, restored) << "; " << s.frames
              << " frames\n";
    EXPECT_GT(differs(before, edited), 6.0f)
        << "the wall did not change: " << before.x << " " << edited.x;
    EXPECT_LT(differs(before, undone), 1.5f) << "undo did not bring the wall back";
    EXPECT_TRUE(switched);
    EXPECT_GT(floorDifference(stopped, toggled), 0.5f) << "SHADOW off did not change the floor";
    EXPECT_LT(floorDifference(stopped, restored), 0.05f) << "Stop did not restore the scene";
    EXPECT_EQ(keywordAfter, keywordBefore);
    // Every edit was saved, and so was every undo: the file is as it was.
    EXPECT_EQ(readText(content / "materials" / "brushed-steel.mat"),
              readText(sourcePath("content/materials/brushed-steel.mat")));
    EXPECT_GT(savedWhileEdited.size(), 0u);
    EXPECT_NE(savedWhileEdited, readText(sourcePath("content/materials/brushed-steel.mat")));
}

// A graph file broken on disk after the scene loaded (a bad hand edit, a merge conflict): the
// object keeps its last good shader, and selecting it must not open an editable graph, whose
// first edit would save what did load over the file and lose the rest. Fixed, it opens.
TEST(EditorGraph, ABrokenGraphFileIsNotOpenedForEditingUntilItIsFixed) {
    if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no X display (tools/test.sh starts Xvfb)";
    plugin::registerGraphEditor();
    fs::path content = contentCopy("editor-broken-graph");
    fs::path file = content / "materials" / "brushed-steel.mat";
    const std::string good = readText(file);
    std::string broken = good;
    broken.erase(broken.find(',', broken.find("\"nodes\"")), 1);  // one comma missing
    bool unopened = false, noSessionWhileBroken = false, keptTheFile = false;
    size_t nodesAfterFix = 0;
    Script s;
    s.wait(3);
    s.then([&](EditorContext& e, EditorInput&) {
        writeFile(file, broken);
        auto* plugin = plugin::GraphEditorPlugin::instance();
        plugin->onSelect(e, e.scene.find("Steel Wall"));  // as a click on it does
        unopened = plugin->unopenedFile() == file;
        noSessionWhileBroken = plugin->session() == nullptr;
        return true;
    });
    s.wait(10);
    s.then([&](EditorContext&, EditorInput&) {
        keptTheFile = readText(file) == broken;
        writeFile(file, good);
        return true;
    });
    s.then([&](EditorContext&, EditorInput&) {  // the panel opens the fixed file by itself
        auto* session = plugin::GraphEditorPlugin::instance()->session();
        if (!session) return false;
        nodesAfterFix = session->document().graph.nodes.size();
        return true;
    });
    ASSERT_EQ(runScript(content, s, 960, 540), 0);
    ASSERT_TRUE(s.steps.empty());
    EXPECT_TRUE(unopened);
    EXPECT_TRUE(noSessionWhileBroken) << "the broken file was opened for editing";
    EXPECT_TRUE(keptTheFile);
    EXPECT_GT(nodesAfterFix, 5u);
    EXPECT_EQ(readText(file), good);
}

// A graph opens framed, but never so small that node titles are under 10 px high (the
// editor's default font is 13 px, drawn at the zoom): at the default window size, the steel
// wall's graph did not fit at a readable zoom and opened at about 4 px titles.
TEST(EditorGraph, AGraphOpensAtAZoomWhereNodeTitlesAreReadable) {
    if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no X display (tools/test.sh starts Xvfb)";
    plugin::registerGraphEditor();
    fs::path content = contentCopy("editor-graph-zoom");
    float zoom = 0.0f, font = 0.0f;
    Script s;
    s.then([&](EditorContext&, EditorInput&) {
        auto* plugin = plugin::GraphEditorPlugin::instance();
        if (!plugin || !plugin->session()) return false;
        return true;
    });
    s.wait(2);  // drawn once: the view is framed
    s.then([&](EditorContext&, EditorInput&) {
        zoom = plugin::GraphEditorPlugin::instance()->editor().zoom();
        font = ImGui::GetFont()->FontSize;
        return true;
    });
    ASSERT_EQ(runScript(content, s, 1280, 720, "Steel Wall"), 0);
    ASSERT_TRUE(s.steps.empty());
    EXPECT_GE(zoom * font, 10.0f - 1e-3f) << "zoom " << zoom << ", font " << font << " px";
    EXPECT_LE(zoom, 1.0f);
}

// A graph file written by someone else while its graph is open (a text editor, `git
// checkout`): the panel reads it again, rather than saving its own graph over it later.
TEST(EditorGraph, AGraphChangedOnDiskIsReadAgain) {
    if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no X display (tools/test.sh starts Xvfb)";
    plugin::registerGraphEditor();
    fs::path content = contentCopy("editor-changed-graph");
    fs::path file = content / "materials" / "brushed-steel.mat";
    auto types = [](const plugin::GraphSession& session) {
        std::multiset<std::string> out;
        for (const auto& node : session.document().graph.nodes) out.insert(node.type);
        return out;
    };
    const std::string other = readText(content / "materials" / "glossy-graph.mat");
    std::multiset<std::string> before, after;
    Script s;
    s.then([](EditorContext&, EditorInput&) {
        auto* plugin = plugin::GraphEditorPlugin::instance();
        return plugin->session() && plugin->upToDate();
    });
    s.then([&](EditorContext&, EditorInput&) {
        before = types(*plugin::GraphEditorPlugin::instance()->session());
        writeFile(file, other);
        return true;
    });
    s.then([&](EditorContext&, EditorInput&) {
        auto* session = plugin::GraphEditorPlugin::instance()->session();
        if (!session || types(*session) == before) return false;
        after = types(*session);
        return true;
    });
    s.waitForShader();
    ASSERT_EQ(runScript(content, s, 960, 540, "Steel Wall"), 0);
    ASSERT_TRUE(s.steps.empty());
    EXPECT_EQ(before.count("Ward"), 1u);
    EXPECT_EQ(after.count("Ward"), 0u);
    EXPECT_EQ(after.count("Blinn-Phong"), 1u);
    EXPECT_EQ(readText(file), other);  // and nothing was written over it
}

// A downloaded level whose references reach outside the project, with materials that do not
// load (a number that overflows, a graph texture outside the project): the editor opens it,
// selecting every object and saving the scene crashes nothing, no file that did not load is
// written, and the refused references are still in the saved scene.
TEST(EditorGraph, AHostileSceneOpensAndNothingThatDidNotLoadIsWritten) {
    if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no X display (tools/test.sh starts Xvfb)";
    plugin::registerGraphEditor();
    fs::path project = scratchDir("editor-hostile");
    fs::copy(sourcePath("tests/corpus/hostile"), project,
             fs::copy_options::recursive | fs::copy_options::copy_symlinks);
    writeFile(project / "loom.project", "# a downloaded level\n");
    const std::vector<std::string> untouched = {
        "mat_number_overflow_nodes.mat", "graph_texture_escape.mat", "mat_texture_escape.mat"};
    std::map<std::string, std::string> before;
    for (const std::string& name : untouched) before[name] = readText(project / name);
    std::vector<std::string> selected;
    Script s;
    s.wait(2);
    for (const char* name :
         {"Escaping", "Overflow", "GraphEscape", "TextureEscape", "ImageEscape"}) {
        s.then([&selected, name](EditorContext& e, EditorInput&) {
            e.selection = e.scene.find(name);
            plugin::GraphEditorPlugin::instance()->onSelect(e, e.selection);  // as a click does
            if (e.selection != kNoNode) selected.push_back(name);
            return true;
        });
        s.wait(3);
    }
    s.keys({'S'}, true);  // Ctrl+S saves the scene
    s.wait(3);
    // The asset browser on the level's folder: every material and image gets a thumbnail or
    // fails to, and nothing it lists leads out of the project.
    EditorContext::Browser browsed;
    s.then([&](EditorContext& e, EditorInput&) {
        browsed = e.browser;
        return browsed.thumbnailsWanted > 0 && !browsed.thumbnailsBusy;
    });
    s.limit = 3000;
    EditorOptions o;
    o.browse = "";
    o.scene = (project / "editor_scene.gltf").string();
    o.width = 960;
    o.height = 540;
    o.script = [&s](EditorContext& e, EditorInput& in, int) { return s.run(e, in); };
    ASSERT_EQ(runEditor(o), 0);
    ASSERT_TRUE(s.steps.empty());
    EXPECT_EQ(selected.size(), 5u);
    for (const std::string& name : untouched)
        EXPECT_EQ(readText(project / name), before[name]) << name;
    EXPECT_FALSE(fs::exists(project / "mat_number_overflow_nodes.mat.saving"));
    std::string saved = readText(project / "editor_scene.gltf");
    EXPECT_NE(saved.find("\"../../../../../../../../../../etc/passwd\""), std::string::npos);
    EXPECT_NE(saved.find("\"graph_texture_escape.mat\""), std::string::npos);
    EXPECT_NE(saved.find("\"mat_number_overflow_nodes.mat\""), std::string::npos);
    EXPECT_GT(browsed.items.size(), 40u);
    fs::path root = fs::canonical(project);
    for (const std::string& item : browsed.items)
        EXPECT_TRUE(insideRoot(project / item, root)) << item << " leads out of the project";
    std::cout << browsed.thumbnailsShown << " of " << browsed.thumbnailsWanted
              << " thumbnails of the hostile folder drawn, the rest refused\n";
}

// [SECTION] The asset browser
// Where the scene view shows the world point `at` (window pixels).
glm::vec2 project(EditorContext& e, glm::vec3 at) {
    glm::vec4 clip = e.view.projection * e.view.view * glm::vec4(at, 1.0f);
    glm::vec2 ndc = glm::vec2(clip) / clip.w;
    return e.viewOrigin + glm::vec2(ndc.x * 0.5f + 0.5f, 0.5f - ndc.y * 0.5f) * e.viewSize;
}

// Where the scene view shows a point of `node`'s meshes: at a fraction `up` of their height,
// in the middle otherwise (window pixels).
glm::vec2 onScreen(EditorContext& e, NodeId node, float up) {
    const MeshRenderer& r = e.scene.node(node).renderers.at(0);
    Bounds b = r.mesh->bounds.transformed(e.scene.worldMatrix(node));
    glm::vec3 at = b.center();
    at.y = b.min.y + (b.max.y - b.min.y) * up;
    return project(e, at);
}

// A point of the scene view (window pixels) where `node` is what a click picks, looked for
// from the bottom row up, 12 pixels in from the view's edges.
glm::vec2 firstShowing(EditorContext& e, NodeId node) {
    glm::mat4 inverse = glm::inverse(e.view.projection * e.view.view);
    for (float y = e.viewSize.y - 12.0f; y > 12.0f; y -= 8.0f)
        for (float x = 12.0f; x < e.viewSize.x - 12.0f; x += 8.0f) {
            glm::vec2 ndc(x / e.viewSize.x * 2.0f - 1.0f, 1.0f - y / e.viewSize.y * 2.0f);
            glm::vec4 a = inverse * glm::vec4(ndc, -1.0f, 1.0f),
                      b = inverse * glm::vec4(ndc, 1.0f, 1.0f);
            glm::vec3 from = glm::vec3(a) / a.w, to = glm::vec3(b) / b.w;
            if (pickPrimitive(e.scene, from, glm::normalize(to - from)).node == node)
                return e.viewOrigin + glm::vec2(x, y);
        }
    ADD_FAILURE() << e.scene.node(node).name << " is not in view";
    return e.viewOrigin;
}

TEST(EditorBrowser, SilverDraggedFromTheBrowserOntoThePedestalDrawsSavesAndUndoes) {
    if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no X display (tools/test.sh starts Xvfb)";
    plugin::registerGraphEditor();
    fs::path content = contentCopy("editor-browser-drag");
    fs::path scene = content / "scenes" / "entrance.gltf";
    NodeId pedestal = kNoNode;
    std::shared_ptr<Material> before, assigned, undone;
    Image imageBefore, imageAssigned, imageUndone;
    bool unsavedAfterDrop = false, unsavedAfterSave = true;
    glm::vec2 from{0.0f}, to{0.0f};
    Script s;
    s.limit = 900;
    s.wait(4);
    s.move([] { return glm::vec2(420, 250); });  // over the scene view: F frames the pedestal
    s.keys({'F'}, false);
    s.wait(4);
    s.then([](EditorContext& e, EditorInput& in) {  // a user types to find it
        auto it = e.widgets.find("asset search");
        if (it == e.widgets.end()) return false;
        in.mouse = it->second;
        return in.buttons[0] = true;
    });
    s.wait(1);
    s.then([](EditorContext&, EditorInput& in) { return !(in.buttons[0] = false); });
    s.wait(1);
    s.then([](EditorContext&, EditorInput& in) { return in.text = "silver", true; });
    s.wait(3);
    s.then([&](EditorContext& e, EditorInput&) {
        auto it = e.widgets.find("asset:materials/silver.mat");
        if (it == e.widgets.end()) return false;
        from = it->second;
        pedestal = e.scene.find("Pedestal");
        to = onScreen(e, pedestal, 0.3f);
        EXPECT_GT(to.x, e.viewOrigin.x);
        EXPECT_LT(to.x, e.viewOrigin.x + e.viewSize.x) << "the pedestal is in view";
        before = e.scene.node(pedestal).renderers.at(0).material;
        imageBefore = e.sceneView->readPixels();
        return true;
    });
    s.drag([&] { return from; }, [&] { return to; });
    s.waitForShader();  // the pedestal is selected: silver's graph opens, its programs build
    s.wait(4);
    s.then([&](EditorContext& e, EditorInput&) {
        assigned = e.scene.node(pedestal).renderers.at(0).material;
        imageAssigned = e.sceneView->readPixels();
        unsavedAfterDrop = e.sceneUnsaved;
        return true;
    });
    s.keys({'S'}, true);
    s.then([&](EditorContext& e, EditorInput&) { return unsavedAfterSave = e.sceneUnsaved, true; });
    s.keys({'Z'}, true);  // the mouse is over the scene view, where the drop ended
    s.wait(6);
    s.then([&](EditorContext& e, EditorInput&) {
        undone = e.scene.node(pedestal).renderers.at(0).material;
        imageUndone = e.sceneView->readPixels();
        return true;
    });
    ASSERT_EQ(runScript(content, s, 1280, 720, "Pedestal", "materials"), 0);
    ASSERT_TRUE(s.steps.empty());
    ASSERT_TRUE(before && assigned && undone);
    EXPECT_EQ(fs::path(assigned->path).filename(), "silver.mat") << "dropped onto the pedestal";
    EXPECT_GT(differingPixels(imageBefore, imageAssigned), 500) << "the pedestal looks silver";
    EXPECT_TRUE(unsavedAfterDrop);
    EXPECT_FALSE(unsavedAfterSave);
    EXPECT_EQ(undone, before) << "Ctrl+Z gives the old material back";
    EXPECT_EQ(differingPixels(imageBefore, imageUndone), 0);
    // The saved scene names silver.mat for the pedestal and opens again identically.
    std::string saved = readText(scene);
    AssetCache assets;
    std::vector<Diagnostic> problems;
    auto reopened = loadGltfScene(scene.string(), assets, problems);
    ASSERT_TRUE(reopened);
    const Node& node = reopened->node(reopened->find("Pedestal"));
    EXPECT_EQ(fs::path(node.renderers.at(0).material->path).filename(), "silver.mat");
    ASSERT_TRUE(saveGltfScene(*reopened, scene.string(), problems));
    EXPECT_EQ(readText(scene), saved);
}

TEST(EditorBrowser, AMaterialEditedInTheGraphGetsANewThumbnail) {
    if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no X display (tools/test.sh starts Xvfb)";
    plugin::registerGraphEditor();
    fs::path content = contentCopy("editor-browser-thumbnail");
    const std::string item = "materials/brushed-steel.mat";
    int revision = 0;
    Image old, fresh;
    std::chrono::steady_clock::time_point edited{}, shown{};
    Script s;
    s.limit = 1500;
    s.then([&](EditorContext& e, EditorInput&) {  // the steel wall's graph and its thumbnail
        auto* plugin = plugin::GraphEditorPlugin::instance();
        revision = e.browser.thumbnailRevision[item];
        return plugin->session() && plugin->upToDate() && revision > 0 &&
               !e.browser.thumbnailsBusy;  // the folder's other thumbnails are made
    });
    s.then([&](EditorContext& e, EditorInput&) {
        old = readTexture(e.browser.thumbnailTexture[item]);
        auto* session = plugin::GraphEditorPlugin::instance()->session();
        for (const auto& node : session->document().graph.nodes)
            if (node.type == "Color") {  // "Main Color", the first: red
                session->apply(sg::op::SetValue{{node.id, "Color"}, std::vector<double>{1, 0, 0}});
                break;
            }
        edited = std::chrono::steady_clock::now();
        return true;
    });
    s.then([&](EditorContext& e, EditorInput&) {
        if (e.browser.thumbnailRevision[item] == revision) return false;
        shown = std::chrono::steady_clock::now();
        fresh = readTexture(e.browser.thumbnailTexture[item]);
        return true;
    });
    ASSERT_EQ(runScript(content, s, 1280, 720, "Steel Wall", "materials"), 0);
    ASSERT_TRUE(s.steps.empty());
    double ms = std::chrono::duration<double, std::milli>(shown - edited).count();
    // The 1 s bar is `loom bench browser`'s (edit_to_thumbnail_ms): a timed assertion fails on
    // a busy machine. This bound only says it did not hang.
    std::cout << "the edited material's thumbnail was drawn again after " << ms << " ms\n";
    EXPECT_LE(ms, 10000.0);
    EXPECT_GT(differingPixels(old, fresh), 500) << "the new thumbnail shows the red color";
}

TEST(EditorBrowser, RenameUpdatesTheSceneDeleteIsRefusedWhileReferencedDuplicateCopies) {
    if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no X display (tools/test.sh starts Xvfb)";
    plugin::registerGraphEditor();
    fs::path content = contentCopy("editor-browser-files");
    fs::path materials = content / "materials";
    std::string refusal, pedestalMaterial;  // the door's
    bool unsavedAfterRename = false;
    Script s;
    // Delete stone-floor.mat: the floor uses it, so it stays, and the message says who.
    s.press("asset:materials/stone-floor.mat", 1);
    s.press("Delete asset", 0);
    s.press("Delete asset now", 0);
    s.then([&](EditorContext& e, EditorInput&) {
        for (const Diagnostic& d : e.log)
            if (d.message.find("not deleted") != std::string::npos) refusal = d.message;
        return true;
    });
    // Duplicate silver.mat; rename glass-door.mat, which only the open scene uses.
    s.press("asset:materials/silver.mat", 1);
    s.press("Duplicate asset", 0);
    s.wait(3);
    s.renameAsset("materials/glass-door.mat", "frosted");
    s.then([&](EditorContext& e, EditorInput&) {
        pedestalMaterial =
            e.scene.node(e.scene.find("Glass Door Left")).renderers.at(0).material->path;
        unsavedAfterRename = e.sceneUnsaved;
        return true;
    });
    ASSERT_EQ(runScript(content, s, 1280, 720, "", "materials"), 0);
    ASSERT_TRUE(s.steps.empty());
    EXPECT_TRUE(fs::exists(materials / "silver-2.mat")) << "Duplicate made a copy";
    EXPECT_EQ(readText(materials / "silver-2.mat"), readText(materials / "silver.mat"));
    EXPECT_TRUE(fs::exists(materials / "stone-floor.mat")) << "not deleted: it is used";
    EXPECT_NE(refusal.find("Floor"), std::string::npos) << refusal;
    EXPECT_NE(refusal.find("scenes/shadows.gltf"), std::string::npos) << refusal;
    EXPECT_FALSE(fs::exists(materials / "glass-door.mat")) << "renamed";
    EXPECT_TRUE(fs::exists(materials / "frosted.mat"));
    EXPECT_EQ(fs::path(pedestalMaterial).filename(), "frosted.mat") << "the doors follow it";
    EXPECT_TRUE(unsavedAfterRename) << "the scene file still names the old file";
}

// A renamed texture is named by every file that named it, as in Unity and Godot: the three
// materials that use the sky read the renamed file when loaded from disk again.
TEST(EditorBrowser, RenamingATextureRewritesTheMaterialsThatNameIt) {
    if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no X display (tools/test.sh starts Xvfb)";
    plugin::registerGraphEditor();
    fs::path content = contentCopy("editor-browser-rename-texture");
    std::string message;
    Script s;
    s.renameAsset("textures/sky-cross.png", "sky");
    s.then([&](EditorContext& e, EditorInput&) {
        for (const Diagnostic& d : e.log)
            if (d.message.find("renamed") != std::string::npos) message = d.message;
        return true;
    });
    ASSERT_EQ(runScript(content, s, 1280, 720, "", "textures"), 0);
    ASSERT_TRUE(s.steps.empty());
    EXPECT_FALSE(fs::exists(content / "textures/sky-cross.png"));
    ASSERT_TRUE(fs::exists(content / "textures/sky.png"));
    for (const char* name : {"glass-door.mat", "silver.mat", "stone-floor.mat"}) {
        fs::path file = content / "materials" / name;
        std::string text = readText(file);
        EXPECT_EQ(text.find("sky-cross.png"), std::string::npos) << name;
        EXPECT_NE(text.find("\"../textures/sky.png\""), std::string::npos) << name;
        EXPECT_NE(message.find(std::string("materials/") + name), std::string::npos) << message;
        AssetCache fresh;  // read from disk again
        std::shared_ptr<Material> material = fresh.material(file.string());
        EXPECT_FALSE(hasErrors(fresh.problems())) << name << ": " << describe(fresh.problems());
        bool sky = false;
        for (const auto& [property, value] : material->values)
            if (auto* texture = std::get_if<std::shared_ptr<Texture>>(&value))
                sky |= *texture && fs::path((*texture)->path).filename() == "sky.png";
        EXPECT_TRUE(sky) << name << " draws the renamed sky";
    }
}

// A level designer's material instance (docs/editor.md, "Material instances"): Create
// Material Instance on silver.mat, the new file dragged onto the floor, its Main Color dragged
// in the inspector: the floor changes, the silver sphere does not, and silver.mat is never
// written; Ctrl+Z gives the floor its colour back.
TEST(EditorBrowser, AnInstanceOfSilverOnTheFloorTakesItsOwnColorAndUndoes) {
    if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no X display (tools/test.sh starts Xvfb)";
    plugin::registerGraphEditor();
    fs::path content = contentCopy("editor-browser-instance");
    fs::path silver = content / "materials" / "silver.mat";
    fs::path instance = content / "materials" / "silver-instance.mat";
    const std::string silverText = readText(silver);
    NodeId floor = kNoNode, sphere = kNoNode;
    glm::vec2 from{0.0f}, onFloor{0.0f}, onSphere{0.0f}, colorAt{0.0f};
    std::string assigned, created, edited, undone, refusal, keyworded;
    Image dropped, changed, afterUndo, afterRename, unshadowed;
    glm::vec3 sphereBefore(0.0f), sphereChanged(0.0f), floorBefore(0.0f), floorChanged(0.0f);
    Script s;
    s.limit = 1200;
    s.wait(4);
    s.move([] { return glm::vec2(420, 250); });  // over the scene view: F frames the sphere
    s.keys({'F'}, false);
    s.wait(2);
    s.then([](EditorContext&, EditorInput& in) { return in.wheel = -6.0f, true; });  // back off
    s.wait(4);
    s.press("asset:materials/silver.mat", 1);
    s.press("Create Material Instance", 0);
    s.keys({GLFW_KEY_ENTER}, false);  // the name offered, as it is
    s.wait(3);
    s.then([&](EditorContext& e, EditorInput&) {
        auto it = e.widgets.find("asset:materials/silver-instance.mat");
        if (it == e.widgets.end()) return false;
        created = readText(instance);
        from = it->second;
        floor = e.scene.find("Floor");
        sphere = e.scene.find("Silver Sphere");
        onFloor = firstShowing(e, floor);
        onSphere = onScreen(e, sphere, 0.5f);
        return true;
    });
    s.drag([&] { return from; }, [&] { return onFloor; });
    s.then([](EditorContext& e, EditorInput&) { return e.sceneStats.pending == 0; });
    s.wait(6);
    s.then([&](EditorContext& e, EditorInput&) {
        assigned = e.scene.node(floor).renderers.at(0).material->path;
        dropped = e.sceneView->readPixels();
        floorBefore = meanColor(e, onFloor, 6);
        sphereBefore = meanColor(e, onSphere, 6);
        auto it = e.widgets.find("instance:Main Color");  // the floor is selected
        if (it == e.widgets.end()) return false;
        colorAt = it->second;
        return true;
    });
    // Main Color's fields dragged to the left: less of each channel.
    s.drag([&] { return colorAt; }, [&] { return colorAt - glm::vec2(150.0f, 0.0f); });
    s.wait(6);
    s.then([&](EditorContext& e, EditorInput&) {
        edited = readText(instance);
        changed = e.sceneView->readPixels();
        floorChanged = meanColor(e, onFloor, 6);
        sphereChanged = meanColor(e, onSphere, 6);
        return true;
    });
    s.move([&] { return onFloor; });  // over the scene view, where Ctrl+Z is the scene's
    s.keys({'Z'}, true);
    s.wait(6);
    s.then([&](EditorContext& e, EditorInput&) {
        undone = readText(instance);
        afterUndo = e.sceneView->readPixels();
        return true;
    });
    // SHADOW switched off for the instance alone: the floor loses its shadows.
    s.press("keyword:SHADOW", 0);
    s.press("keyword:SHADOW:off", 0);
    s.wait(4);
    s.then([&](EditorContext& e, EditorInput&) {
        keyworded = readText(instance);
        unshadowed = e.sceneView->readPixels();
        return true;
    });
    s.move([&] { return onFloor; });
    s.keys({'Z'}, true);
    s.wait(4);
    // silver.mat cannot go while its instance names it; renamed, the instance follows it.
    s.press("asset:materials/silver.mat", 1);
    s.press("Delete asset", 0);
    s.press("Delete asset now", 0);
    s.renameAsset("materials/silver.mat", "chrome");
    s.wait(30);  // the asset cache reads the rewritten instance (every 250 ms)
    s.then([&](EditorContext& e, EditorInput&) {
        for (const Diagnostic& d : e.log)
            if (d.message.find("not deleted") != std::string::npos) refusal = d.message;
        afterRename = e.sceneView->readPixels();
        return true;
    });
    ASSERT_EQ(runScript(content, s, 1280, 720, "Silver Sphere", "materials"), 0);
    ASSERT_TRUE(s.steps.empty());
    EXPECT_EQ(created, "{\n  \"parent\": \"silver.mat\",\n  \"properties\": {}\n}\n");
    EXPECT_EQ(fs::path(assigned).filename(), "silver-instance.mat") << "dropped onto the floor";
    EXPECT_NE(edited.find("\"Main Color\": ["), std::string::npos) << edited;
    // Main Color multiplies the base texture under silver's reflection: blue, dragged to 0,
    // falls by about 8 of 255 where the floor is sampled.
    EXPECT_GT(floorBefore.z - floorChanged.z, 4.0f) << edited;
    EXPECT_EQ(sphereBefore, sphereChanged) << "silver.mat's own sphere does not";
    EXPECT_GT(differingPixels(dropped, changed), 2000);
    EXPECT_EQ(undone, created) << "Ctrl+Z writes the instance back";
    EXPECT_EQ(differingPixels(dropped, afterUndo), 0);
    EXPECT_NE(keyworded.find("\"keywords\": {\n    \"SHADOW\": false\n  }"), std::string::npos)
        << keyworded;
    EXPECT_GT(differingPixels(dropped, unshadowed), 500) << "the floor's shadows are gone";
    EXPECT_EQ(readText(content / "materials" / "chrome.mat"), silverText)
        << "editing an instance never writes its parent";
    EXPECT_NE(refusal.find("materials/silver-instance.mat"), std::string::npos) << refusal;
    EXPECT_NE(readText(instance).find("\"parent\": \"chrome.mat\""), std::string::npos);
    EXPECT_EQ(differingPixels(dropped, afterRename), 0) << "the floor still draws the same";
}

// Files dragged onto a folder move there, and what named them follows, as in Unity and Godot;
// each move and rename is one undo step (docs/editor.md, "The asset browser").
TEST(EditorBrowser, AFileDraggedOntoAFolderMovesThereAndEveryMoveUndoes) {
    if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no X display (tools/test.sh starts Xvfb)";
    plugin::registerGraphEditor();
    fs::path content = contentCopy("editor-browser-move");
    const char* users[] = {"glass-door.mat", "silver.mat", "stone-floor.mat"};
    std::map<std::string, std::string> before, moved, undone, redone;
    auto texts = [&](std::map<std::string, std::string>& into) {
        for (const char* name : users) into[name] = readText(content / "materials" / name);
    };
    texts(before);
    bool skyMoved = false, skyBack = false, skyAgain = false, unsavedAfterFloor = false;
    std::string floorMaterial, renamedBack;
    auto over = [] { return glm::vec2(420, 250); };  // the scene view: Ctrl+Z is the scene's
    Script s;
    s.limit = 900;
    s.wait(3);
    s.drag([&] { return s.widget("asset:textures/sky-cross.png"); },
           [&] { return s.widget("folder:materials"); });
    s.wait(3);
    s.then([&](EditorContext&, EditorInput&) {
        skyMoved = fs::exists(content / "materials/sky-cross.png") &&
                   !fs::exists(content / "textures/sky-cross.png");
        texts(moved);
        return true;
    });
    s.move(over);
    s.keys({'Z'}, true);
    s.wait(3);
    s.then([&](EditorContext&, EditorInput&) {
        skyBack = fs::exists(content / "textures/sky-cross.png");
        texts(undone);
        return true;
    });
    s.keys({'Z'}, true, true);  // Ctrl+Shift+Z: again
    s.wait(3);
    s.then([&](EditorContext&, EditorInput&) {
        skyAgain = fs::exists(content / "materials/sky-cross.png");
        texts(redone);
        return true;
    });
    // A material leaves its folder: its own textures are named from where it is now.
    s.search("stone-floor");  // found by name: the folder has more than the panel shows
    s.drag([&] { return s.widget("asset:materials/stone-floor.mat"); },
           [&] { return s.widget("folder:textures"); });
    s.wait(3);
    s.then([&](EditorContext& e, EditorInput&) {
        floorMaterial = e.scene.node(e.scene.find("Floor")).renderers.at(0).material->path;
        unsavedAfterFloor = e.sceneUnsaved;
        return true;
    });
    // A rename undone: the file has its old name, and the doors draw with it.
    s.search("glass-door");
    s.renameAsset("materials/glass-door.mat", "frosted");
    s.move(over);
    s.keys({'Z'}, true);
    s.wait(3);
    s.then([&](EditorContext& e, EditorInput&) {
        renamedBack = e.scene.node(e.scene.find("Glass Door Left")).renderers.at(0).material->path;
        return true;
    });
    ASSERT_EQ(runScript(content, s, 1280, 720, "", "textures"), 0);
    ASSERT_TRUE(s.steps.empty());
    EXPECT_TRUE(skyMoved);
    for (const char* name : users) {
        EXPECT_NE(moved[name].find("\"sky-cross.png\""), std::string::npos) << name;
        EXPECT_EQ(undone[name], before[name]) << name << ": Ctrl+Z writes it back";
        EXPECT_EQ(redone[name], moved[name]) << name;
    }
    EXPECT_TRUE(skyBack);
    EXPECT_TRUE(skyAgain);
    // stone-floor.mat in textures/: its textures beside it, the sky in materials/.
    fs::path floor = content / "textures" / "stone-floor.mat";
    ASSERT_TRUE(fs::exists(floor));
    std::string floorText = readText(floor);
    EXPECT_NE(floorText.find("\"stone-color.png\""), std::string::npos) << floorText;
    EXPECT_NE(floorText.find("\"../materials/sky-cross.png\""), std::string::npos);
    EXPECT_EQ(floorText.find("../textures/"), std::string::npos);
    EXPECT_NE(readText(content / "scenes/shadows.gltf").find("\"../textures/stone-floor.mat\""),
              std::string::npos);
    EXPECT_EQ(fs::path(floorMaterial), floor.lexically_normal()) << "the floor follows it";
    EXPECT_TRUE(unsavedAfterFloor);
    AssetCache fresh;  // read from disk again: every texture found
    std::shared_ptr<Material> material = fresh.material(floor.string());
    EXPECT_TRUE(fresh.problems().empty()) << describe(fresh.problems());
    EXPECT_TRUE(material->effect && material->effect->effect);
    EXPECT_EQ(fs::path(renamedBack).filename(), "glass-door.mat");
    EXPECT_TRUE(fs::exists(content / "materials/glass-door.mat"));
    EXPECT_FALSE(fs::exists(content / "materials/frosted.mat"));
}

// A folder dragged onto another moves there with its files, and a folder renamed keeps them,
// as in Unity and Godot: what names a file in it (from outside) follows, and its own files name
// what they named from where they are now; each is one undo step.
TEST(EditorBrowser, AFolderMovedOrRenamedTakesItsFilesAndWhatNamesThemAlong) {
    if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no X display (tools/test.sh starts Xvfb)";
    plugin::registerGraphEditor();
    fs::path content = contentCopy("editor-browser-folders");
    auto materialTexts = [&] {
        std::map<std::string, std::string> texts;
        for (const auto& entry : fs::directory_iterator(content / "materials"))
            if (entry.path().extension() == ".mat")
                texts[entry.path().filename().string()] = readText(entry.path());
        return texts;
    };
    const std::map<std::string, std::string> before = materialTexts();
    const std::string shadowsBefore = readText(content / "scenes" / "shadows.gltf");
    std::map<std::string, std::string> moved, undone;
    bool movedThere = false, backAgain = false, renamedThere = false;
    std::string floorMaterial, floorAfterUndo, shadowsRenamed;
    Image framed, afterMove, afterRename;
    auto over = [] { return glm::vec2(420, 250); };  // the scene view: Ctrl+Z is the scene's
    Script s;
    s.limit = 900;
    s.wait(3);
    s.then([&](EditorContext& e, EditorInput&) {
        framed = e.sceneView->readPixels();
        return true;
    });
    s.drag([&] { return s.widget("asset:textures"); },
           [&] { return s.widget("folder:materials"); });
    s.wait(30);  // the asset cache reads the rewritten materials (every 250 ms)
    s.then([&](EditorContext& e, EditorInput&) {
        movedThere = fs::is_directory(content / "materials/textures") &&
                     fs::exists(content / "materials/textures/stone-color.png") &&
                     !fs::exists(content / "textures");
        moved = materialTexts();
        afterMove = e.sceneView->readPixels();
        return true;
    });
    s.move(over);
    s.keys({'Z'}, true);
    s.wait(30);
    s.then([&](EditorContext&, EditorInput&) {
        backAgain = fs::exists(content / "textures/stone-color.png") &&
                    !fs::exists(content / "materials/textures");
        undone = materialTexts();
        return true;
    });
    // The materials folder renamed: the open scene's objects keep their materials, now there;
    // the other scenes name them there.
    s.renameAsset("materials", "surfaces");
    s.wait(30);
    s.then([&](EditorContext& e, EditorInput&) {
        renamedThere = fs::is_directory(content / "surfaces") && !fs::exists(content / "materials");
        floorMaterial = e.scene.node(e.scene.find("Floor")).renderers.at(0).material->path;
        shadowsRenamed = readText(content / "scenes" / "shadows.gltf");
        afterRename = e.sceneView->readPixels();
        return true;
    });
    s.move(over);
    s.keys({'Z'}, true);
    s.wait(10);
    s.then([&](EditorContext& e, EditorInput&) {
        floorAfterUndo = e.scene.node(e.scene.find("Floor")).renderers.at(0).material->path;
        return true;
    });
    ASSERT_EQ(runScript(content, s, 1280, 720, "", ""), 0);
    ASSERT_TRUE(s.steps.empty());
    EXPECT_TRUE(movedThere);
    EXPECT_NE(moved["stone-floor.mat"].find("\"textures/stone-color.png\""), std::string::npos)
        << moved["stone-floor.mat"];
    EXPECT_EQ(moved["stone-floor.mat"].find("../textures/"), std::string::npos);
    EXPECT_EQ(differingPixels(framed, afterMove), 0) << "every texture is found where it went";
    EXPECT_TRUE(backAgain);
    EXPECT_EQ(undone, before) << "Ctrl+Z writes every material back";
    EXPECT_TRUE(renamedThere);
    EXPECT_EQ(fs::path(floorMaterial).lexically_normal(),
              (content / "surfaces" / "stone-floor.mat").lexically_normal());
    EXPECT_NE(shadowsRenamed.find("\"../surfaces/stone-floor.mat\""), std::string::npos)
        << "the closed scene names the floor's material there";
    EXPECT_EQ(differingPixels(framed, afterRename), 0);
    // Renamed back by Ctrl+Z: the folder, the closed scene's bytes, the floor's material.
    EXPECT_TRUE(fs::exists(content / "materials" / "stone-floor.mat"));
    EXPECT_EQ(readText(content / "scenes" / "shadows.gltf"), shadowsBefore);
    EXPECT_EQ(fs::path(floorAfterUndo).lexically_normal(),
              (content / "materials" / "stone-floor.mat").lexically_normal());
    AssetCache fresh;  // read from disk again: every texture found
    std::shared_ptr<Material> material =
        fresh.material((content / "materials/stone-floor.mat").string());
    EXPECT_TRUE(fresh.problems().empty()) << describe(fresh.problems());
}

// Another scene opens from the browser, as in Unity: with unsaved changes the editor asks
// first (Cancel keeps the scene, Don't Save opens the other and leaves the file as it was);
// the hierarchy, selection and history are then the new scene's.
TEST(EditorBrowser, AnotherSceneOpensFromTheBrowserAskingFirstWhenUnsaved) {
    if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no X display (tools/test.sh starts Xvfb)";
    plugin::registerGraphEditor();
    fs::path content = contentCopy("editor-browser-scenes");
    std::string entranceBefore = readText(content / "scenes" / "entrance.gltf");
    bool askedOnCancel = false, keptOnCancel = false, unsavedAfter = true;
    std::string openedPath;
    NodeId floorAfter = kNoNode, wallAfter = kNoNode;
    Image drawnAfter;
    Script s;
    s.wait(3);
    s.then([](EditorContext& e, EditorInput&) {  // an edit: the scene is unsaved
        e.scene.node(e.scene.find("Pedestal")).local.translation.x += 0.5f;
        return true;
    });
    s.wait(2);
    s.press("asset search", 0);  // a user types to find it
    s.then([](EditorContext&, EditorInput& in) { return in.text = "shadows.gltf", true; });
    s.wait(1);
    s.then([](EditorContext&, EditorInput& in) { return in.text.clear(), true; });
    s.wait(2);
    s.press("asset:scenes/shadows.gltf", 1);
    s.press("Open scene", 0);
    s.then([&](EditorContext& e, EditorInput&) {
        askedOnCancel = e.widgets.count("Cancel") > 0;
        return true;
    });
    s.press("Cancel", 0);
    s.wait(2);
    s.then([&](EditorContext& e, EditorInput&) {
        keptOnCancel = e.scene.find("Steel Wall") != kNoNode && e.sceneUnsaved;
        return true;
    });
    s.press("asset:scenes/shadows.gltf", 1);
    s.press("Open scene", 0);
    s.press("Don't Save", 0);
    s.wait(3);
    s.then([&](EditorContext& e, EditorInput&) {
        openedPath = e.scene.path;
        floorAfter = e.scene.find("Floor");
        wallAfter = e.scene.find("Steel Wall");
        unsavedAfter = e.sceneUnsaved;
        return true;
    });
    s.then([&](EditorContext& e, EditorInput&) {
        drawnAfter = e.sceneView->readPixels();
        return true;
    });
    ASSERT_EQ(runScript(content, s, 1280, 720, "", "scenes"), 0);
    ASSERT_TRUE(s.steps.empty());
    EXPECT_TRUE(askedOnCancel) << "the unsaved prompt came up";
    EXPECT_TRUE(keptOnCancel) << "Cancel kept the entrance, unsaved";
    EXPECT_EQ(fs::path(openedPath).filename(), "shadows.gltf");
    EXPECT_NE(floorAfter, kNoNode);
    EXPECT_EQ(wallAfter, kNoNode) << "the entrance's nodes are gone";
    EXPECT_FALSE(unsavedAfter);
    EXPECT_EQ(readText(content / "scenes" / "entrance.gltf"), entranceBefore) << "Don't Save";
    // The new scene is drawn: its lit floor fills much of the view, in the shadows scene's
    // colours, not the entrance's last frame.
    int lit = 0;
    for (int y = 0; y < drawnAfter.height; ++y)
        for (int x = 0; x < drawnAfter.width; ++x) {
            glm::u8vec4 p = pixel(drawnAfter, x, y);
            lit += p.r + p.g + p.b > 120;
        }
    EXPECT_GT(lit, drawnAfter.width * drawnAfter.height / 10);
}

// Drag a hierarchy row onto another: the node goes under it where it is in the world, as
// in Unity and Godot; Ctrl+Z puts it back exactly; dropped below the rows, it is a root again.
TEST(EditorScene, AHierarchyRowDraggedOntoAnotherGoesUnderItAndUndoes) {
    if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no X display (tools/test.sh starts Xvfb)";
    plugin::registerGraphEditor();
    fs::path content = contentCopy("editor-reparent");
    NodeId parentAfterDrop = 0, parentAfterUndo = 0, parentAfterRootDrop = 0, pedestal = 0;
    glm::vec3 worldBefore{0.0f}, worldAfterDrop{0.0f};
    Transform localBefore, localAfterUndo;
    Script s;
    auto row = [](const std::string& name) {
        return [name](EditorContext& e) -> glm::vec2 {
            auto it = e.widgets.find("node:" + name);
            return it == e.widgets.end() ? glm::vec2(-1.0f) : it->second;
        };
    };
    EditorContext* context = nullptr;
    s.wait(3);
    s.then([&](EditorContext& e, EditorInput&) {
        context = &e;
        NodeId sphere = e.scene.find("Silver Sphere");
        worldBefore = glm::vec3(e.scene.worldMatrix(sphere)[3]);
        localBefore = e.scene.node(sphere).local;
        return e.widgets.count("node:Silver Sphere") && e.widgets.count("node:Pedestal");
    });
    s.drag([&] { return row("Silver Sphere")(*context); },
           [&] { return row("Pedestal")(*context); });
    s.wait(3);
    s.then([&](EditorContext& e, EditorInput&) {
        NodeId sphere = e.scene.find("Silver Sphere");
        parentAfterDrop = e.scene.node(sphere).parent;
        pedestal = e.scene.find("Pedestal");
        worldAfterDrop = glm::vec3(e.scene.worldMatrix(sphere)[3]);
        return true;
    });
    s.move([&] { return glm::vec2(120.0f, 300.0f); });  // the mouse over the hierarchy
    s.keys({GLFW_KEY_Z}, true);
    s.wait(2);
    s.then([&](EditorContext& e, EditorInput&) {
        NodeId sphere = e.scene.find("Silver Sphere");
        parentAfterUndo = e.scene.node(sphere).parent;
        localAfterUndo = e.scene.node(sphere).local;
        return true;
    });
    // Under the pedestal again, then dropped into the space below the rows: a root.
    s.drag([&] { return row("Silver Sphere")(*context); },
           [&] { return row("Pedestal")(*context); });
    s.wait(3);
    s.drag([&] { return row("Silver Sphere")(*context); },
           [&] { return row("Main")(*context) + glm::vec2(0.0f, 120.0f); });
    s.wait(3);
    s.then([&](EditorContext& e, EditorInput&) {
        parentAfterRootDrop = e.scene.node(e.scene.find("Silver Sphere")).parent;
        return true;
    });
    ASSERT_EQ(runScript(content, s, 1280, 720), 0);
    ASSERT_TRUE(s.steps.empty());
    EXPECT_EQ(parentAfterDrop, pedestal);
    EXPECT_NEAR(glm::distance(worldAfterDrop, worldBefore), 0.0f, 1e-4f) << "it stays put";
    EXPECT_EQ(parentAfterUndo, kNoNode);
    EXPECT_TRUE(localAfterUndo == localBefore) << "Ctrl+Z gives the exact transform back";
    EXPECT_EQ(parentAfterRootDrop, kNoNode);
}

}  // namespace
}  // namespace loom
