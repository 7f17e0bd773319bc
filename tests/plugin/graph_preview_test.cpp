// Node previews as the graph editor and `loom preview` make them (plugin/graph_preview.h),
// offscreen: every node with an output has one, groups included; silver.mat's Glossy group
// shows the brushed metal it makes; magnify.mat's Add node, which enlarges the sphere, is
// framed so that the whole enlarged sphere fits (thesis fig. 8.6); the preview meshes; and
// the `loom` command writing the same image.
#include <gtest/gtest.h>

#include <cstdlib>
#include <set>

#include <plugin/graph_materials.h>
#include <plugin/graph_preview.h>
#include <shadergraph/operations.h>

#include "../engine/render_support.h"

namespace loom {
namespace {

using namespace loom::test;
namespace fs = std::filesystem;

struct Graph {
    const sg::NodeLibrary* library = nullptr;
    sg::MaterialAsset asset;
};

Graph loadGraph(const fs::path& file) {
    Graph g;
    sg::Diagnostics problems;
    g.library = &plugin::libraryFor(file.parent_path(), &problems);
    g.asset = plugin::loadGraphFile(file, *g.library, problems);
    EXPECT_FALSE(sg::hasErrors(problems)) << describe(problems);
    return g;
}

void collect(const std::vector<sg::Node>& nodes, std::vector<const sg::Node*>& into) {
    for (const sg::Node& node : nodes) {
        into.push_back(&node);
        collect(node.children, into);
    }
}

sg::NodeId nodeTitled(const sg::Graph& graph, const std::string& title) {
    std::vector<const sg::Node*> nodes;
    collect(graph.nodes, nodes);
    for (const sg::Node* node : nodes)
        if (node->title() == title) return node->id;
    ADD_FAILURE() << "no node '" << title << "'";
    return sg::kNoNode;
}

// A preview drawn as the editor draws one, `size` pixels square.
Image drawPreview(const Graph& g, const fs::path& file, plugin::PreviewRequest request,
                  plugin::PreviewMesh mesh = plugin::PreviewMesh::Sphere, int size = 128) {
    gpu();
    std::string key = file.string() + "#preview";
    plugin::PreviewBuild built =
        plugin::buildPreview(g.asset.document.graph, *g.library, request, key);
    EXPECT_TRUE(built.ok()) << describe(built.effect.diagnostics) << describe(built.problems);
    AssetCache assets;
    Renderer renderer(assets);
    plugin::PreviewStage stage;
    stage.setMesh(mesh);
    auto material = std::make_shared<Material>();
    std::vector<Diagnostic> problems;
    plugin::PreviewStage::apply(assets, built, key, file, *material, problems);
    EXPECT_TRUE(problems.empty()) << describe(problems);
    RenderTarget target(size, size);
    FrameStats stats = stage.draw(renderer, material, stage.frame(renderer, *material), target);
    EXPECT_EQ(stats.errorDraws, 0);
    EXPECT_TRUE(renderer.problems().empty()) << describe(renderer.problems());
    Image image = target.readPixels();
    if (const char* folder = std::getenv("LOOM_TEST_IMAGES"))  // to look at what was checked
        writePng(std::string(folder) + "/" +
                     testing::UnitTest::GetInstance()->current_test_info()->name() + "-" +
                     plugin::previewMeshName(mesh) + ".png",
                 image);
    return image;
}

// What covers the field: the pixels that are not the background (the corner's colour).
struct Coverage {
    double fraction = 0.0;  // of the field
    int borderPixels = 0;   // on the field's outermost rows and columns
    int colours = 0;        // distinct colours drawn
    glm::ivec2 min{1 << 20}, max{-1};
};

Coverage coverage(const Image& image) {
    glm::u8vec4 background = pixel(image, 0, 0);
    Coverage c;
    std::set<uint32_t> colours;
    int drawn = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            glm::u8vec4 p = pixel(image, x, y);
            if (p == background) continue;
            ++drawn;
            colours.insert(uint32_t(p.r) << 16 | uint32_t(p.g) << 8 | p.b);
            bool border = x == 0 || y == 0 || x == image.width - 1 || y == image.height - 1;
            c.borderPixels += border;
            c.min = glm::min(c.min, glm::ivec2(x, y));
            c.max = glm::max(c.max, glm::ivec2(x, y));
        }
    c.fraction = double(drawn) / (image.width * image.height);
    c.colours = int(colours.size());
    return c;
}

// The spread of the drawn pixels' brightness (0..255): a flat fill has none.
double brightnessSpread(const Image& image) {
    glm::u8vec4 background = pixel(image, 0, 0);
    double sum = 0.0, squares = 0.0;
    int n = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            glm::u8vec4 p = pixel(image, x, y);
            if (p == background) continue;
            double v = (p.r + p.g + p.b) / 3.0;
            sum += v, squares += v * v, ++n;
        }
    if (n == 0) return 0.0;
    double mean = sum / n;
    return std::sqrt(std::max(0.0, squares / n - mean * mean));
}

// [SECTION] A preview on every node that has an output
TEST(GraphPreview, EveryNodeWithAnOutputInTheContentHasAPreviewGroupsIncluded) {
    int previewed = 0, groups = 0;
    for (const fs::path& file : filesWithExtension(sourcePath("content/materials"), {".mat"})) {
        if (readText(file).find("\"graph\"") == std::string::npos) continue;  // an effect's
        Graph g = loadGraph(file);
        std::vector<const sg::Node*> nodes;
        collect(g.asset.document.graph.nodes, nodes);
        for (const sg::Node* node : nodes) {
            plugin::PreviewBuild built = plugin::buildPreview(
                g.asset.document.graph, *g.library, {node->id}, file.string() + "#preview");
            if (node->outputs.empty()) {  // the Output node: nothing to show, said so
                EXPECT_FALSE(built.ok());
                EXPECT_EQ(codeSet(built.effect.diagnostics),
                          std::set<std::string>{"graph.no_output"})
                    << file << " node " << node->id;
                continue;
            }
            EXPECT_TRUE(built.ok())
                << file << " node " << node->id << " '" << node->title() << "'\n"
                << describe(built.effect.diagnostics) << describe(built.problems);
            ++previewed;
            groups += node->isGroup();
        }
    }
    EXPECT_GT(previewed, 60);
    EXPECT_GE(groups, 1);  // silver.mat's Glossy
}

TEST(GraphPreview, SilversGlossyGroupShowsTheBrushedMetalItMakes) {
    fs::path file = sourcePath("content/materials/silver.mat");
    Graph g = loadGraph(file);
    sg::NodeId glossy = nodeTitled(g.asset.document.graph, "Glossy");
    ASSERT_TRUE(sg::findNode(g.asset.document.graph, glossy)->isGroup());
    Image image = drawPreview(g, file, {glossy});
    Coverage c = coverage(image);
    EXPECT_GT(c.fraction, 0.4);
    EXPECT_EQ(c.borderPixels, 0);
    EXPECT_GT(c.colours, 500);  // lit, textured, highlights: far from a flat fill
    EXPECT_GT(brightnessSpread(image), 12.0);
}

// [SECTION] Framing: the mesh as the graph's vertex stage puts it (thesis fig. 8.6)
TEST(GraphPreview, MagnifysAddNodeShowsTheWholeEnlargedSphere) {
    fs::path file = sourcePath("content/materials/magnify.mat");
    Graph g = loadGraph(file);
    sg::NodeId add = nodeTitled(g.asset.document.graph, "Add"),
               lerp = nodeTitled(g.asset.document.graph, "Lerp");
    Coverage enlarged = coverage(drawPreview(g, file, {add}));
    EXPECT_EQ(enlarged.borderPixels, 0) << "the enlarged sphere touches the field's border";
    EXPECT_GT(enlarged.fraction, 0.35) << "the sphere is drawn, and fills the field";
    EXPECT_LT(enlarged.min.x, 20);  // about centred: as far from each side
    EXPECT_GT(enlarged.max.x, 107);
    // Enlarged 4 times instead of 1.5 (Lerp's T = -2: Add = (2 - T) Position), the same.
    ASSERT_TRUE(
        sg::apply(g.asset.document, *g.library, sg::op::SetValue{{lerp, "T"}, -2.0}).applied);
    Coverage four = coverage(drawPreview(g, file, {add}));
    EXPECT_EQ(four.borderPixels, 0);
    EXPECT_NEAR(four.fraction, enlarged.fraction, 0.03);
}

// Framing runs the graph's vertex stage on the GPU, a program linked on the frame thread (15-17
// ms on llvmpipe for a new one with Mesa's shader cache off, 0.3 ms kept), after every edit. An
// edit that leaves the vertex stage as it was (here one on the fragment side) links nothing; one
// of the vertex side links again.
TEST(GraphPreview, FramingLinksTheVertexStageOnlyWhenItChanged) {
    gpu();
    fs::path file = sourcePath("content/materials/magnify.mat");
    Graph g = loadGraph(file);
    AssetCache assets;
    Renderer renderer(assets);
    plugin::PreviewStage stage;
    stage.setMesh(plugin::PreviewMesh::Sphere);
    int built = 0;
    auto frame = [&](const std::string& title) {
        std::string key = file.string() + "#preview" + std::to_string(built++);
        plugin::PreviewBuild preview = plugin::buildPreview(
            g.asset.document.graph, *g.library, {nodeTitled(g.asset.document.graph, title)}, key);
        ASSERT_TRUE(preview.ok()) << describe(preview.effect.diagnostics);
        auto material = std::make_shared<Material>();
        std::vector<Diagnostic> problems;
        plugin::PreviewStage::apply(assets, preview, key, file, *material, problems);
        stage.frame(renderer, *material);
    };
    frame("Add");
    EXPECT_EQ(renderer.positionFeedbackLinks(), 1);
    sg::NodeId multiply = nodeTitled(g.asset.document.graph, "Multiply");
    ASSERT_TRUE(
        sg::apply(g.asset.document, *g.library, sg::op::Disconnect{{multiply, "B"}}).applied);
    frame("Add");
    EXPECT_EQ(renderer.positionFeedbackLinks(), 1) << "a fragment-side edit";
    sg::NodeId lerp = nodeTitled(g.asset.document.graph, "Lerp");
    ASSERT_TRUE(
        sg::apply(g.asset.document, *g.library, sg::op::SetValue{{lerp, "T"}, -2.0}).applied);
    frame("Add");
    EXPECT_EQ(renderer.positionFeedbackLinks(), 2) << "the vertex stage changed";
}

TEST(GraphPreview, EveryPreviewMeshFitsTheFieldAndLooksItsOwn) {
    fs::path file = sourcePath("content/materials/magnify.mat");
    Graph g = loadGraph(file);
    sg::NodeId add = nodeTitled(g.asset.document.graph, "Add");
    std::vector<double> fractions;
    for (plugin::PreviewMesh mesh :
         {plugin::PreviewMesh::Sphere, plugin::PreviewMesh::Cube, plugin::PreviewMesh::Plane}) {
        Coverage c = coverage(drawPreview(g, file, {add}, mesh));
        EXPECT_EQ(c.borderPixels, 0) << plugin::previewMeshName(mesh);
        EXPECT_GT(c.fraction, 0.2) << plugin::previewMeshName(mesh);
        fractions.push_back(c.fraction);
    }
    // A sphere's disc, a cube's hexagon and a plane seen slanting cover the field differently.
    EXPECT_GT(std::abs(fractions[0] - fractions[1]), 0.02);
    EXPECT_GT(std::abs(fractions[0] - fractions[2]), 0.02);
}

// [SECTION] `loom preview`
TEST(GraphPreview, LoomPreviewWritesSilversGlossyGroup) {
    fs::path out = testDir() / "x.png";
    std::string command = std::string(LOOM_PROGRAM) + " preview " +
                          sourcePath("content/materials/silver.mat") +
                          " --node Glossy --size 128 -o " + out.string() + " > " +
                          (testDir() / "stdout.txt").string();
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
    std::vector<Diagnostic> problems;
    std::optional<Image> image = loadImage(out.string(), problems);
    ASSERT_TRUE(image) << describe(problems);
    EXPECT_EQ(image->width, 128);
    Coverage c = coverage(*image);
    EXPECT_GT(c.colours, 500);
    EXPECT_EQ(c.borderPixels, 0);
    EXPECT_GT(brightnessSpread(*image), 12.0);
    EXPECT_NE(readText(testDir() / "stdout.txt").find("node 4 'Glossy'"), std::string::npos);
}

}  // namespace
}  // namespace loom
