// Previews in the running editor, driven through its input layer under Xvfb: silver.mat's
// Glossy group shows a preview, the header's mesh menu puts every preview on a cube, a node's
// menu chooses the output its preview shows; and Preview on object: P on the steel wall's
// Normal Map node draws the node's output on the wall in the scene view, P again and Escape
// give back the frame byte for byte, the node menu's unlit entry, and an edit made meanwhile
// shows on the wall at once. Nothing of it is saved.
#include <gtest/gtest.h>

#include <set>

#include "editor_script.h"

namespace loom {
namespace {

using namespace loom::test;

plugin::GraphEditorPlugin& graphPlugin() {
    return *plugin::GraphEditorPlugin::instance();
}

// The graph node of the open session titled `title` (its name, or its type).
sg::NodeId nodeTitled(const std::string& title) {
    for (const sg::Node& node : graphPlugin().session()->document().graph.nodes)
        if (node.title() == title) return node.id;
    ADD_FAILURE() << "no node '" << title << "'";
    return sg::kNoNode;
}

std::set<uint32_t> colours(const Image& image) {
    std::set<uint32_t> found;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            glm::u8vec4 p = pixel(image, x, y);
            found.insert(uint32_t(p.r) << 16 | uint32_t(p.g) << 8 | p.b);
        }
    return found;
}

// Pixels of the field's outermost rows and columns that are not the background (its corner).
int borderPixels(const Image& image) {
    glm::u8vec4 background = pixel(image, 0, 0);
    int n = 0;
    for (int i = 0; i < image.width; ++i)
        for (glm::ivec2 at : {glm::ivec2(i, 0), glm::ivec2(i, image.height - 1), glm::ivec2(0, i),
                              glm::ivec2(image.width - 1, i)})
            n += pixel(image, at.x, at.y) != background;
    return n;
}

float meanDifference(const Image& a, const Image& b) {
    double sum = 0.0;
    for (size_t i = 0; i < a.rgba.size() && i < b.rgba.size(); ++i)
        sum += std::abs(int(a.rgba[i]) - int(b.rgba[i]));
    return a.rgba.empty() ? 0.0f : float(sum / double(a.rgba.size()));
}

// Until the plugin's previews (and its Preview on object) show the graph as it is, and a few
// frames more so the scene view has drawn it.
void waitForPreviews(Script& s) {
    s.then([](EditorContext&, EditorInput&) {
        auto* plugin = plugin::GraphEditorPlugin::instance();
        return plugin && plugin->session() && plugin->upToDate() && plugin->previewsUpToDate();
    });
    s.wait(3);
}

// Home over the canvas: the whole graph in view, as a user sees it before working on it.
void frameTheGraph(Script& s) {
    s.move([] {
        plugin::ScreenRect canvas = graphPlugin().editor().canvasRect();
        return toGlm(canvas.center());
    });
    s.keys({GLFW_KEY_HOME}, false);
    s.wait(2);
}

// The wheel turned with the mouse at `at` until the graph is drawn at `zoom` or larger, as a
// user zooms in on what they work on (the point under the mouse stays where it is).
void zoomAt(Script& s, std::function<glm::vec2()> at, float zoom) {
    s.then([at, zoom](EditorContext&, EditorInput& in) {
        in.mouse = at();
        bool done = graphPlugin().editor().zoom() >= zoom;
        in.wheel = done ? 0.0f : 1.0f;
        return done;
    });
    s.wait(2);
}

// ... on a node's title bar, to full size: a title bar is then a title bar, not the slots
// below it.
void zoomOnto(Script& s, const sg::NodeId& node) {
    zoomAt(
        s,
        [&node] {
            auto title = graphPlugin().editor().titleBarScreenPosition(node);
            return title ? toGlm(*title) : glm::vec2(-1.0f);
        },
        0.95f);
}

std::function<glm::vec2()> titleOf(const sg::NodeId& node) {
    return [&node] {
        auto at = graphPlugin().editor().titleBarScreenPosition(node);
        return at ? toGlm(*at) : glm::vec2(-1.0f);
    };
}

std::function<glm::vec2()> menuItem(const std::string& label) {
    return [label] {
        auto at = graphPlugin().editor().menuItemScreenPosition(label);
        return at ? toGlm(*at) : glm::vec2(-1.0f);
    };
}

// Waits until the context menu shows `label`, then clicks it.
void clickMenuItem(Script& s, const std::string& label) {
    s.then([label](EditorContext&, EditorInput&) {
        return graphPlugin().editor().menuItemScreenPosition(label).has_value();
    });
    s.click(menuItem(label));
}

TEST(EditorPreview, SilversGlossyGroupHasAPreviewOnTheMeshAndTheOutputChosen) {
    if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no X display (tools/test.sh starts Xvfb)";
    plugin::registerGraphEditor();
    fs::path content = contentCopy("editor-previews");
    Script s;
    sg::NodeId glossy = sg::kNoNode, normalMap = sg::kNoNode;
    Image sphere, cube, normal, alpha;
    s.wait(3);
    waitForPreviews(s);
    s.then([&](EditorContext&, EditorInput&) {
        glossy = nodeTitled("Glossy");
        normalMap = nodeTitled("Normal Map");
        std::optional<Image> image = graphPlugin().previewPixels(glossy);
        if (image) sphere = *image;
        return true;
    });
    // The header's menu: every preview of the graph on a cube.
    s.press("Preview mesh", 0);
    s.press("Preview mesh: Cube", 0);
    waitForPreviews(s);
    s.then([&](EditorContext&, EditorInput&) {
        std::optional<Image> image = graphPlugin().previewPixels(glossy);
        if (image) cube = *image;
        return true;
    });
    // The Normal Map node maximized (its title bar's button), its preview on the cube: its
    // first output, the normal; then its menu's Preview output > Alpha.
    frameTheGraph(s);
    s.click([&] {
        auto at = graphPlugin().editor().modeButtonScreenPosition(normalMap);
        return at ? toGlm(*at) : glm::vec2(-1.0f);
    });
    waitForPreviews(s);
    s.then([&](EditorContext&, EditorInput&) {
        std::optional<Image> image = graphPlugin().previewPixels(normalMap);
        if (image) normal = *image;
        return true;
    });
    zoomOnto(s, normalMap);
    s.click(titleOf(normalMap), 1);
    clickMenuItem(s, "Preview output");  // opens the submenu
    clickMenuItem(s, "Preview output: Alpha");
    waitForPreviews(s);
    s.then([&](EditorContext&, EditorInput&) {
        std::optional<Image> image = graphPlugin().previewPixels(normalMap);
        if (image) alpha = *image;
        return true;
    });

    ASSERT_EQ(runScript(content, s, 1280, 720, "Silver Sphere"), 0);
    ASSERT_TRUE(s.steps.empty());
    ASSERT_EQ(sphere.width, 128);
    EXPECT_GT(colours(sphere).size(), 500u) << "Glossy's preview is not the lit brushed metal";
    EXPECT_EQ(borderPixels(sphere), 0);
    ASSERT_EQ(cube.width, 128);
    EXPECT_GT(meanDifference(sphere, cube), 5.0f) << "the preview did not go on a cube";
    EXPECT_EQ(borderPixels(cube), 0);
    EXPECT_GT(colours(cube).size(), 300u);
    ASSERT_EQ(normal.width, 128);
    ASSERT_EQ(alpha.width, 128);
    EXPECT_GT(meanDifference(normal, alpha), 5.0f) << "Preview output > Alpha changed nothing";
    // The normal map's alpha is a height: grey levels, where its normal is mostly blue.
    glm::u8vec4 middle = pixel(alpha, 64, 64);
    EXPECT_LE(std::abs(int(middle.r) - int(middle.b)), 2);
}

// The wall's pixels in the scene view (every 4th, where a ray through the pixel meets it).
std::vector<glm::ivec2> wallPixels(EditorContext& e, NodeId wall) {
    std::vector<glm::ivec2> found;
    glm::mat4 inverse = glm::inverse(e.view.projection * e.view.view);
    int w = int(e.viewSize.x), h = int(e.viewSize.y);
    for (int y = 2; y < h - 2; y += 4)
        for (int x = 2; x < w - 2; x += 4) {
            glm::vec2 ndc(2.0f * (x + 0.5f) / w - 1.0f, 1.0f - 2.0f * (y + 0.5f) / h);
            glm::vec4 a = inverse * glm::vec4(ndc, -1.0f, 1.0f),
                      b = inverse * glm::vec4(ndc, 1.0f, 1.0f);
            glm::vec3 from = glm::vec3(a) / a.w, to = glm::vec3(b) / b.w;
            if (pickNode(e.scene, from, glm::normalize(to - from)) == wall) found.push_back({x, y});
        }
    return found;
}

// The mean difference per channel of two scene-view images over `pixels`.
float differenceAt(const Image& a, const Image& b, const std::vector<glm::ivec2>& pixels) {
    double sum = 0.0;
    for (glm::ivec2 at : pixels) {
        glm::u8vec4 p = pixel(a, at.x, at.y), q = pixel(b, at.x, at.y);
        sum += std::abs(p.r - q.r) + std::abs(p.g - q.g) + std::abs(p.b - q.b);
    }
    return pixels.empty() ? 0.0f : float(sum / (3.0 * double(pixels.size())));
}

TEST(EditorPreview, PreviewOnObjectDrawsTheNormalMapOnTheSteelWallAndEscapeGivesTheFrameBack) {
    if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no X display (tools/test.sh starts Xvfb)";
    plugin::registerGraphEditor();
    fs::path content = contentCopy("editor-preview-on-object");
    const std::string materialBefore = readText(content / "materials" / "brushed-steel.mat");
    Script s;
    sg::NodeId normalMap = sg::kNoNode;
    std::vector<glm::ivec2> wall;
    Image before, lit, backWithP, unlit, edited, backWithEscape;
    bool unsavedWhileShown = true, drawnOnTheWall = false, editMade = false;
    std::string redone;
    double strengthRedone = 1.0;
    int shownNode = -2;
    auto frame = [](Image& into) {
        return [&into](EditorContext& e, EditorInput&) {
            into = e.sceneView->readPixels();
            return true;
        };
    };
    auto onObject = [](bool on) {
        return [on](EditorContext&, EditorInput&) {
            return (graphPlugin().previewedOnObject() != sg::kNoNode) == on;
        };
    };
    s.wait(3);
    waitForPreviews(s);
    s.wait(3);
    s.then([&](EditorContext& e, EditorInput&) {
        normalMap = nodeTitled("Normal Map");
        wall = wallPixels(e, e.scene.find("Steel Wall"));
        return true;
    });
    // An edit to redo later, while the wall shows the node (the normal map's Strength
    // dragged up in its field), and undone.
    frameTheGraph(s);
    zoomOnto(s, normalMap);
    auto strength = [&](float dx) {
        return [&normalMap, dx] {
            auto rect = graphPlugin().editor().valueScreenRect(normalMap, "Strength");
            return rect ? toGlm(rect->center()) + glm::vec2(dx, 0.0f) : glm::vec2(-1.0f);
        };
    };
    s.drag(strength(0.0f), strength(200.0f));
    waitForPreviews(s);
    s.then([&](EditorContext&, EditorInput&) {
        editMade = graphPlugin().session()->canUndo();
        return true;
    });
    s.keys({'Z'}, true);
    waitForPreviews(s);
    s.then(frame(before));
    // P over the Normal Map node: the wall draws its normal, lit by the scene's lights.
    s.move(titleOf(normalMap));
    s.keys({GLFW_KEY_P}, false);
    s.then(onObject(true));
    waitForPreviews(s);
    s.then([&](EditorContext& e, EditorInput& in) {
        shownNode = graphPlugin().previewedOnObject();
        drawnOnTheWall = graphPlugin().previewObject() == e.scene.find("Steel Wall");
        unsavedWhileShown = e.sceneUnsaved;
        return frame(lit)(e, in);
    });
    // P again: back, the frame as it was.
    s.keys({GLFW_KEY_P}, false);
    s.then(onObject(false));
    s.wait(3);
    s.then(frame(backWithP));
    // The node's menu: Preview on object, unlit.
    s.click(titleOf(normalMap), 1);
    clickMenuItem(s, "Preview on object, unlit");
    s.then(onObject(true));
    waitForPreviews(s);
    s.then(frame(unlit));
    // The edit redone meanwhile shows on the wall at once; then undone again.
    s.move(titleOf(normalMap));
    s.keys({'Z'}, true, true);
    waitForPreviews(s);
    s.then([&](EditorContext& e, EditorInput& in) {
        redone = graphPlugin().session()->canUndo() ? graphPlugin().session()->undoText() : "";
        strengthRedone =
            std::get<double>(sg::findNode(graphPlugin().session()->document().graph, normalMap)
                                 ->findSlot("Strength")
                                 ->value);
        return frame(edited)(e, in);
    });
    s.keys({'Z'}, true);
    waitForPreviews(s);
    // Escape, with the mouse over the scene view: back, the frame as it was.
    s.then([](EditorContext& e, EditorInput& in) {
        in.mouse = e.viewOrigin + e.viewSize * 0.5f;
        return true;
    });
    s.wait(1);
    s.keys({GLFW_KEY_ESCAPE}, false);
    s.then(onObject(false));
    s.wait(3);
    s.then(frame(backWithEscape));

    ASSERT_EQ(runScript(content, s, 1280, 720, "Steel Wall"), 0);
    ASSERT_TRUE(s.steps.empty());
    if (const char* folder = std::getenv("LOOM_TEST_IMAGES"))  // to look at what was checked
        for (const auto& [name, image] : {std::pair<const char*, const Image*>{"before", &before},
                                          {"lit", &lit},
                                          {"unlit", &unlit},
                                          {"edited", &edited},
                                          {"escape", &backWithEscape}})
            writePng(std::string(folder) + "/on-object-" + name + ".png", *image);
    ASSERT_GT(wall.size(), 50u) << "the steel wall is not in view";
    EXPECT_TRUE(editMade) << "the edit to redo was not made";
    EXPECT_GT(strengthRedone, 1.5) << "redone: " << redone;
    EXPECT_EQ(shownNode, normalMap);
    EXPECT_TRUE(drawnOnTheWall);
    float litChange = differenceAt(before, lit, wall);
    std::cerr << "wall: " << wall.size() << " pixels; lit normal differs by " << litChange
              << ", unlit by " << differenceAt(before, unlit, wall) << ", the edit by "
              << differenceAt(unlit, edited, wall) << "\n";
    EXPECT_GT(litChange, 8.0f) << "Preview on object did not change the wall";
    EXPECT_GT(differenceAt(lit, unlit, wall), 4.0f) << "unlit looks as lit";
    EXPECT_GT(differenceAt(unlit, edited, wall), 2.0f) << "the edit did not show on the wall";
    EXPECT_TRUE(before.rgba == backWithP.rgba) << "P did not give back the frame byte for byte";
    EXPECT_TRUE(before.rgba == backWithEscape.rgba)
        << "Escape did not give back the frame byte for byte";
    // Nothing saved: the scene has no change, the material's file is as it was.
    EXPECT_FALSE(unsavedWhileShown);
    EXPECT_EQ(readText(content / "materials" / "brushed-steel.mat"), materialBefore);
}

}  // namespace
}  // namespace loom
