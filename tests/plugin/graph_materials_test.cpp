// Graph materials in the engine: every node's generated GLSL compiles with glslang in each
// stage it can run in, every content material compiles in every variant, stage placement is
// visible in the image, a GLSL error lands on its node while the last good shader keeps
// drawing, and the silver graph is no longer than its hand-written twin.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include <engine/assets.h>
#include <engine/check.h>
#include <engine/startup.h>
#include <engine/variants.h>
#include <plugin/graph_materials.h>
#include <shadergraph/material_file.h>

#include <chrono>
#include <thread>

#include "../engine/render_support.h"
#include "../shadergraph/sg_test_util.h"
#include "graph_compiler.h"  // plugin/graph_editor/src: the build worker

namespace loom {
namespace {

using namespace loom::test;
namespace fs = std::filesystem;

struct Registered {
    Registered() { plugin::registerGraphMaterials(); }
};
const Registered registered;

// Every problem glslang finds in any variant of any pass of `text`.
std::vector<Diagnostic> variantProblems(const std::string& text, const std::string& key,
                                        uint64_t* variantCount = nullptr) {
    std::vector<Diagnostic> problems;
    std::optional<Effect> effect = parseEffect(text, key, defaultIncludeResolver(), problems);
    if (!effect) return problems;
    VariantCompiler compiler(false);
    uint64_t count = 0;
    for (size_t p = 0; p < effect->subShaders.front().passes.size(); ++p) {
        PassVariants variants(effect->subShaders.front().passes[p]);
        for (VariantKey k = 0; k < variants.count(); ++k, ++count) {
            CompiledVariant v = compiler.compile(*effect, p, variants, k);
            for (const auto* stage : {v.vertex.get(), v.fragment.get()})
                problems.insert(problems.end(), stage->problems.begin(), stage->problems.end());
        }
    }
    if (variantCount) *variantCount = count;
    return problems;
}

// [SECTION] Every node, every stage
TEST(GraphNodes, EveryNodeCompilesWithGlslangInEachStageItCanRunIn) {
    sg::NodeLibrary library = sg::NodeLibrary::builtIn();
    ASSERT_TRUE(library.loadDirectory(sourcePath("content/nodes")).empty());
    int compiled = 0;
    for (const sg::NodeDefinition& definition : library.definitions()) {
        if (definition.type == "Output") continue;
        std::vector<sg::Stage> stages = {sg::Stage::Either};
        if (definition.stage != sg::Stage::Fragment) stages.push_back(sg::Stage::Vertex);
        stages.push_back(sg::Stage::Fragment);
        for (sg::Stage stage : stages) {
            sg::Document document;
            auto added = sg::apply(document, library,
                                   sg::makeAddNode(library, definition.type, sg::kNoNode, {}));
            ASSERT_TRUE(added.applied) << definition.type;
            sg::NodeId node = added.created.front();
            auto output =
                sg::apply(document, library, sg::makeAddNode(library, "Output", sg::kNoNode, {}));
            sg::NodeId out = output.created.front();
            sg::CompilerOptions options;
            if (definition.groupTemplate) {
                // A saved group is not a node of its own: preview what it wires to the Output.
                const sg::Node* group = sg::findNode(document.graph, node);
                ASSERT_FALSE(group->outputs.empty()) << definition.type;
                auto wired =
                    sg::apply(document, library,
                              sg::op::Connect{{node, group->outputs[0].name}, {out, "Color"}});
                ASSERT_TRUE(wired.applied) << definition.type;
            } else {
                options.preview = node;
                if (stage != sg::Stage::Either) {
                    ASSERT_TRUE(
                        sg::apply(document, library, sg::op::SetStage{node, stage}).applied);
                }
            }
            sg::CompiledEffect effect = sg::compileGraph(document.graph, library, options);
            ASSERT_TRUE(effect.ok())
                << definition.type << " in stage " << sg::stageName(stage) << ":\n"
                << describe(effect.diagnostics);
            std::vector<Diagnostic> problems =
                variantProblems(effect.text, definition.type + ".mat#graph");
            EXPECT_TRUE(problems.empty())
                << definition.type << " in stage " << sg::stageName(stage) << ":\n"
                << describe(problems) << effect.text;
            ++compiled;
            if (definition.groupTemplate) break;
        }
    }
    EXPECT_GT(compiled, 150);
}

// [SECTION] Content
std::vector<fs::path> contentMaterials() {
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(sourcePath("content/materials")))
        if (entry.path().extension() == ".mat") files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    return files;
}

TEST(GraphContent, EveryContentMaterialCompilesInEveryVariant) {
    int graphs = 0;
    for (const fs::path& file : contentMaterials()) {
        AssetCache assets;
        std::shared_ptr<Material> material = assets.material(file.string());
        ASSERT_FALSE(hasErrors(assets.problems())) << file << ":\n" << describe(assets.problems());
        ASSERT_TRUE(material->effect && material->effect->effect) << file;
        const Effect& effect = *material->effect->effect;
        VariantCompiler compiler(false);
        for (size_t p = 0; p < effect.subShaders.front().passes.size(); ++p) {
            PassVariants variants(effect.subShaders.front().passes[p]);
            for (VariantKey k = 0; k < variants.count(); ++k) {
                CompiledVariant v = compiler.compile(effect, p, variants, k);
                EXPECT_TRUE(v.ok())
                    << file << " pass " << p << " variant " << k << ":\n"
                    << describe(v.vertex->problems) << describe(v.fragment->problems);
            }
        }
        graphs += material->effect->path.find("#graph") != std::string::npos;
    }
    EXPECT_GE(graphs, 1);
}

// Pass LightMode -> keyword combinations of an effect.
std::multimap<LightMode, std::vector<std::string>> variantsOf(const Effect& effect) {
    std::multimap<LightMode, std::vector<std::string>> out;
    for (const Pass& pass : effect.subShaders.front().passes) {
        PassVariants variants(pass);
        for (VariantKey k = 0; k < variants.count(); ++k)
            out.insert({pass.lightMode, variants.keywords(k)});
    }
    return out;
}

TEST(GraphContent, AGraphWithoutLightHasExactlyOneVariant) {
    sg::test::Editor e;
    sg::NodeId texture = e.add("Texture 2D"), output = e.add("Output");
    e.wire(texture, "Color", output, "Color");
    sg::CompiledEffect effect = sg::compileGraph(e.doc.graph, e.lib);
    uint64_t count = 0;
    EXPECT_TRUE(variantProblems(effect.text, "unlit.mat#graph", &count).empty());
    EXPECT_EQ(count, 1u);
}

TEST(GraphContent, TheSilverGraphHasExactlyTheLightTypeTimesShadowVariants) {
    AssetCache assets;
    auto material = assets.material(sourcePath("content/materials/silver.mat"));
    ASSERT_TRUE(material->effect && material->effect->effect) << describe(assets.problems());
    auto variants = variantsOf(*material->effect->effect);
    EXPECT_EQ(variants.count(LightMode::Base), 1u);
    std::set<std::vector<std::string>> light;
    for (auto [it, end] = variants.equal_range(LightMode::Light); it != end; ++it)
        light.insert(it->second);
    std::set<std::vector<std::string>> expected;
    for (const char* type : {"POINT", "SPOT", "DIRECTIONAL"})
        for (const char* shadow : {"SHADOW", "NOSHADOW"}) expected.insert({type, shadow});
    EXPECT_EQ(light, expected);
    EXPECT_EQ(variants.size(), 7u);
}

// Thesis table 9.2, as a regression guard: the graph is never longer than the hand-written
// effect, in any pass and variant, in either stage.
TEST(GraphContent, TheSilverGraphIsNoLongerThanTheHandWrittenEffect) {
    AssetCache assets;
    auto material = assets.material(sourcePath("content/materials/silver.mat"));
    ASSERT_TRUE(material->effect && material->effect->effect) << describe(assets.problems());
    std::vector<Diagnostic> problems;
    auto hand = loadEffectFile(sourcePath("content/shaders/silver-handwritten.shader"), problems);
    ASSERT_TRUE(hand) << describe(problems);
    const Effect& graph = *material->effect->effect;
    VariantCompiler compiler(true);
    auto counts = [&](const Effect& effect) {
        std::map<std::pair<LightMode, std::vector<std::string>>, std::pair<int, int>> out;
        for (size_t p = 0; p < effect.subShaders.front().passes.size(); ++p) {
            PassVariants variants(effect.subShaders.front().passes[p]);
            for (VariantKey k = 0; k < variants.count(); ++k) {
                CompiledVariant v = compiler.compile(effect, p, variants, k);
                out[{effect.subShaders.front().passes[p].lightMode, variants.keywords(k)}] = {
                    v.vertex->instructions, v.fragment->instructions};
            }
        }
        return out;
    };
    auto graphCounts = counts(graph), handCounts = counts(*hand);
    int rows = 0;
    for (const auto& [key, hand2] : handCounts) {
        auto it = graphCounts.find(key);
        if (it == graphCounts.end()) continue;
        ++rows;
        std::string name = std::to_string(int(key.first));
        for (const auto& k : key.second) name += " " + k;
        EXPECT_LE(it->second.first, hand2.first) << "vertex " << name;
        EXPECT_LE(it->second.second, hand2.second) << "fragment " << name;
    }
    EXPECT_EQ(rows, 7);
}

// [SECTION] Rendering graphs
// A coarse sphere seen from above, lit by a point light close to it: per-vertex and
// per-pixel lighting differ clearly on it.
struct LitSphere {
    AssetCache assets;
    Scene scene;
    NodeId camera;
    std::shared_ptr<Material> material = std::make_shared<Material>();
    explicit LitSphere() {
        gpu();
        scene.ambient = glm::vec3(0.0f);
        addMeshNode(scene, "Ball", makeSphere(1.0f, 8, 12), material);
        camera = addTopCamera(scene, 1.2f);
        Light light;
        light.type = LightType::Point;
        light.intensity = 1.2f;
        light.castShadows = false;
        addLight(scene, light, {0.9f, 1.3f, 0.2f}, {0.0f, -1.0f, 0.0f});
    }
    Image render() {
        Renderer renderer(assets);
        RenderTarget target(256, 256);
        renderer.render(scene, sceneCameraView(scene, camera, 1.0f), target);
        problems = renderer.problems();
        return target.readPixels();
    }
    std::vector<Diagnostic> problems;
};

// Pixels (of 256 x 256) where the two images differ by more than `tolerance` in a channel.
int differing(const Image& a, const Image& b, int tolerance) {
    int n = 0;
    for (size_t i = 0; i < a.rgba.size(); i += 4)
        for (int c = 0; c < 3; ++c)
            if (std::abs(int(a.rgba[i + c]) - int(b.rgba[i + c])) > tolerance) {
                ++n;
                break;
            }
    return n;
}

const char* kPerPixelLambert = R"(Shader "Test/PerPixel" {
    SubShader {
        Pass { Tags { "LightMode" = "Base" }
            GLSLPROGRAM
            #include "Loom.glsl"
            #ifdef VERTEX
            void main() { gl_Position = loom_worldToClip(loom_objectToWorld(loom_Position)); }
            #endif
            #ifdef FRAGMENT
            out vec4 color;
            void main() { color = vec4(0.0, 0.0, 0.0, 1.0); }
            #endif
            ENDGLSL
        }
        Pass { Tags { "LightMode" = "Light" }
            GLSLPROGRAM
            #pragma multi_compile POINT SPOT DIRECTIONAL
            #include "Loom.glsl"
            #ifdef VERTEX
            out vec3 worldPos;
            out vec3 normal;
            void main() {
                worldPos = loom_objectToWorld(loom_Position);
                normal = loom_normalToWorld(loom_Normal);
                gl_Position = loom_worldToClip(worldPos);
            }
            #endif
            #ifdef FRAGMENT
            in vec3 worldPos;
            in vec3 normal;
            out vec4 color;
            void main() {
                float nl = dot(normalize(normal), loom_lightDirection(worldPos));
                color = vec4(loom_LightColor * loom_attenuation(worldPos) * nl, 0.0);
            }
            #endif
            ENDGLSL
        }
    }
}
)";

TEST(GraphRender, PerPixelLightingMatchesTheHandWrittenShaderAndForcingVertexChangesIt) {
    // dot(normal, light direction) x light color x attenuation, as nodes.
    sg::test::Editor e;
    sg::NodeId normal = e.add("Normal"), light = e.add("Light"), dot = e.add("Dot"),
               color = e.add("Multiply"), attenuation = e.add("Multiply"), output = e.add("Output");
    e.wire(normal, "Normal", dot, "A");
    e.wire(light, "Direction", dot, "B");
    e.wire(light, "Color", color, "A");
    e.wire(dot, "Out", color, "B");
    e.wire(color, "Out", attenuation, "A");
    e.wire(light, "Attenuation", attenuation, "B");
    e.wire(attenuation, "Out", output, "Color");

    LitSphere hand;
    hand.material->effect = hand.assets.generatedEffect("hand.shader", kPerPixelLambert);
    Image reference = hand.render();
    ASSERT_TRUE(hand.problems.empty()) << describe(hand.problems);

    auto renderGraph = [&](const sg::CompiledEffect& effect) {
        LitSphere graph;
        EXPECT_TRUE(effect.ok()) << describe(effect.diagnostics);
        graph.material->effect = graph.assets.generatedEffect("graph.mat#graph", effect.text);
        Image image = graph.render();
        EXPECT_TRUE(graph.problems.empty()) << describe(graph.problems);
        if (std::getenv("LOOM_TEST_IMAGES"))
            writePng(std::string(std::getenv("LOOM_TEST_IMAGES")) + "/placement-" +
                         std::to_string(effect.passes.size()) + "-" +
                         std::to_string(effect.text.size()) + ".png",
                     image);
        return image;
    };
    Image perPixel = renderGraph(sg::compileGraph(e.doc.graph, e.lib));
    int lit = 0;
    for (size_t i = 0; i < reference.rgba.size(); i += 4) lit += reference.rgba[i] > 20;
    ASSERT_GT(lit, 5000);  // the sphere is there and lit
    EXPECT_LE(differing(perPixel, reference, 2), int(reference.rgba.size() / 4 / 1000));

    ASSERT_TRUE(e.apply(sg::op::SetStage{dot, sg::Stage::Vertex}).applied);
    sg::CompiledEffect forced = sg::compileGraph(e.doc.graph, e.lib);
    if (std::getenv("LOOM_TEST_IMAGES"))
        writeFile(std::string(std::getenv("LOOM_TEST_IMAGES")) + "/forced.shader", forced.text);
    Image perVertex = renderGraph(forced);
    EXPECT_GT(differing(perVertex, reference, 4), 1000);
}

TEST(GraphRender, AGlslErrorLandsOnItsNodeAndTheLastGoodShaderKeepsDrawing) {
    sg::test::Editor e;
    sg::NodeId custom = e.add("Custom GLSL"), lambert = e.add("Lambert"), output = e.add("Output");
    e.set(custom, "Inputs", std::string(""));
    e.set(custom, "Outputs", std::string("Out: color"));
    e.set(custom, "Code", std::string("{Out} = vec3(1.0, 0.5, 0.25);"));
    e.wire(custom, "Out", lambert, "Diffuse");
    e.wire(lambert, "Color", output, "Color");
    sg::CompiledEffect good = sg::compileGraph(e.doc.graph, e.lib);
    ASSERT_TRUE(good.ok()) << describe(good.diagnostics);

    LitSphere scene;
    scene.material->effect = scene.assets.generatedEffect("typo.mat#graph", good.text);
    Renderer renderer(scene.assets);
    RenderTarget target(256, 256);
    View view = sceneCameraView(scene.scene, scene.camera, 1.0f);
    renderer.render(scene.scene, view, target);
    ASSERT_TRUE(renderer.problems().empty()) << describe(renderer.problems());
    Image before = target.readPixels();

    // A typo: the graph is fine, the GLSL it makes is not.
    e.set(custom, "Code", std::string("{Out} = vec3(1.0, 0.5, 0.25) * brightnes;"));
    sg::CompiledEffect broken = sg::compileGraph(e.doc.graph, e.lib);
    ASSERT_TRUE(broken.ok());
    std::vector<Diagnostic> glsl = variantProblems(broken.text, "typo.mat#graph");
    ASSERT_FALSE(glsl.empty());
    bool named = false;
    for (const Diagnostic& d : glsl) {
        sg::Diagnostic onNode = plugin::nodeDiagnostic(d, broken, e.doc.graph);
        EXPECT_EQ(onNode.node, custom) << d.format();
        EXPECT_EQ(onNode.code, sg::Code::GlslError);
        EXPECT_EQ(onNode.message.rfind("node " + std::to_string(custom) + " 'Custom GLSL': ", 0),
                  0u)
            << onNode.message;
        named = named ||
                onNode.message.find("'brightnes' : undeclared identifier") != std::string::npos;
    }
    EXPECT_TRUE(named) << describe(glsl);

    // As the plugin hands it over: the problems the renderer reports say which node.
    scene.assets.generatedEffect("typo.mat#graph", broken.text, [&](Diagnostic& d) {
        sg::Diagnostic onNode = plugin::nodeDiagnostic(d, broken, e.doc.graph);
        if (onNode.node != sg::kNoNode) d.message = onNode.message;
    });
    renderer.render(scene.scene, view, target);
    Image after = target.readPixels();
    ASSERT_FALSE(renderer.problems().empty());
    for (const Diagnostic& d : renderer.problems())
        EXPECT_EQ(d.message.rfind("node " + std::to_string(custom) + " 'Custom GLSL': ", 0), 0u)
            << d.format();
    EXPECT_EQ(differing(before, after, 0), 0) << "the last good shader should still draw";
}

TEST(GraphRender, AGraphMaterialFileRendersWithItsTextures) {
    // A graph material on disk: the importer compiles it, texture paths reach the material
    // (from materials/ to textures/, inside the project that loom.project marks).
    fs::path dir = scratchDir("graph-material");
    writeFile(dir / "loom.project", "");
    Image red{2, 2, std::vector<uint8_t>(16, 0)};
    for (int i = 0; i < 4; ++i) red.rgba[i * 4] = 255, red.rgba[i * 4 + 3] = 255;
    fs::create_directories(dir / "textures");
    writePng((dir / "textures" / "red.png").string(), red);
    sg::test::Editor e;
    sg::NodeId texture = e.add("Texture 2D"), output = e.add("Output");
    ASSERT_TRUE(e.apply(sg::op::SetValue{{texture, "Texture"}, std::string("../textures/red.png")})
                    .applied);
    e.wire(texture, "Color", output, "Emission");
    sg::MaterialAsset asset;
    asset.document = e.doc;
    fs::create_directories(dir / "materials");
    writeFile(dir / "materials" / "red.mat", sg::saveMaterial(asset));

    LitSphere scene;
    scene.material = scene.assets.material((dir / "materials" / "red.mat").string());
    ASSERT_FALSE(hasErrors(scene.assets.problems())) << describe(scene.assets.problems());
    scene.scene = Scene();
    scene.scene.ambient = glm::vec3(0.0f);
    addMeshNode(scene.scene, "Ball", makeSphere(1.0f, 8, 12), scene.material);
    scene.camera = addTopCamera(scene.scene, 1.2f);
    Image image = scene.render();
    ASSERT_TRUE(scene.problems.empty()) << describe(scene.problems);
    glm::u8vec4 center = pixel(image, 128, 128);
    EXPECT_EQ(center.r, 255);
    EXPECT_EQ(center.g, 0);
}

// [SECTION] The background compiler
sg::Graph silverGraph() {
    fs::path file = sourcePath("content/materials/silver.mat");
    sg::Diagnostics problems;
    sg::MaterialAsset asset =
        sg::loadMaterial(file, plugin::libraryFor(file.parent_path()), {.file = file}, problems);
    EXPECT_FALSE(sg::hasErrors(problems));
    return asset.document.graph;
}

TEST(GraphCompiler, ValidatesFirstThenCountsAndACountGivesWayToANewerEdit) {
    sg::Graph graph = silverGraph();
    const sg::NodeLibrary& library = plugin::libraryFor(sourcePath("content/materials"));
    plugin::GraphBuild build = plugin::GraphCompiler::validate(1, graph, library, "silver");
    ASSERT_TRUE(build.ok());
    EXPECT_FALSE(build.counted);
    EXPECT_TRUE(build.variants.empty());
    ASSERT_TRUE(build.compiled && build.parsed);  // the stages the renderer takes over
    std::optional<plugin::GraphCounts> counts = plugin::GraphCompiler::count(build);
    ASSERT_TRUE(counts);
    EXPECT_GT(counts->maxFragmentInstructions, 100);
    EXPECT_EQ(std::count(counts->variants.begin(), counts->variants.end(), '\n'), 7);  // Base + 6
    EXPECT_FALSE(plugin::GraphCompiler::count(build, [] { return true; }));

    plugin::GraphCompiler worker;  // on its thread: the build, then its counts
    worker.request(1, 5, graph, library, "silver");
    std::optional<plugin::GraphBuild> taken;
    std::optional<plugin::GraphCounts> counted;
    auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while ((!taken || !counted) && std::chrono::steady_clock::now() < until) {
        if (!taken) taken = worker.take();
        if (taken && !counted) counted = worker.takeCounts();
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    ASSERT_TRUE(taken && counted);
    EXPECT_EQ(taken->revision, 5u);
    EXPECT_EQ(counted->revision, 5u);
    EXPECT_EQ(counted->maxFragmentInstructions, counts->maxFragmentInstructions);
}

// [SECTION] Graph diagnostics in the engine
// The problem whose origin has `code`, or null.
const Diagnostic* withOrigin(const std::vector<Diagnostic>& problems, const std::string& code) {
    auto found = std::find_if(problems.begin(), problems.end(),
                              [&](const Diagnostic& d) { return d.origin.code == code; });
    return found == problems.end() ? nullptr : &*found;
}

// The problems of a graph material in the corpus, as the engine reports them.
std::vector<Diagnostic> graphCorpusProblems(const std::string& file) {
    AssetCache assets;
    assets.material(sourcePath("tests/corpus/graphs/" + file));
    return assets.problems();
}

TEST(GraphDiagnostics, AGraphProblemKeepsTheGraphsCodeAndNodeAsData) {
    std::vector<Diagnostic> problems = graphCorpusProblems("cycle.mat");
    const Diagnostic* cycle = withOrigin(problems, "graph.cycle");
    ASSERT_TRUE(cycle) << describe(problems);
    EXPECT_EQ(cycle->code, DiagnosticCode::MaterialImport);
    EXPECT_EQ(cycle->origin.node, 2);  // Negate's input closes the cycle (the file's node ids)
    EXPECT_EQ(cycle->origin.nodeTitle, "Negate");
    EXPECT_EQ(cycle->origin.slot, "In");
    std::string shown = "cycle.mat: error: node 2 'Negate' slot 'In': " + cycle->message +
                        " [graph.cycle] [material.import]";
    EXPECT_NE(cycle->format().find(shown), std::string::npos) << cycle->format();
    const Diagnostic* noOutput = withOrigin(problems, "graph.no_output");
    ASSERT_TRUE(noOutput) << describe(problems);
    EXPECT_EQ(noOutput->origin.node, 0);  // the graph's, not a node's
    EXPECT_TRUE(noOutput->origin.nodeTitle.empty());
}

TEST(GraphDiagnostics, AConnectionOfTheWrongTypeNamesItsNodeAndSlot) {
    std::vector<Diagnostic> problems = graphCorpusProblems("type_mismatch.mat");
    const Diagnostic* mismatch = withOrigin(problems, "type.mismatch");
    ASSERT_TRUE(mismatch) << describe(problems);
    EXPECT_EQ(mismatch->origin.node, 2);
    EXPECT_EQ(mismatch->origin.nodeTitle, "Cube Map");
    EXPECT_EQ(mismatch->origin.slot, "Direction");
    EXPECT_EQ(mismatch->severity, Severity::Error);
}

TEST(GraphDiagnostics, AGlslErrorOfAGraphMaterialNamesTheNodeWhoseCodeItIs) {
    std::vector<Diagnostic> problems =
        checkFile(sourcePath("tests/corpus/compile/custom_typo.mat"));
    auto glsl = std::find_if(problems.begin(), problems.end(), [](const Diagnostic& d) {
        return d.code == DiagnosticCode::GlslError;
    });
    ASSERT_NE(glsl, problems.end()) << describe(problems);
    EXPECT_EQ(glsl->origin.node, 1);
    EXPECT_EQ(glsl->origin.nodeTitle, "Custom GLSL");
    EXPECT_TRUE(glsl->origin.code.empty()) << "glslang found it, not the graph";
    EXPECT_NE(
        glsl->format().find(": error: node 1 'Custom GLSL': 'brightnes' : undeclared identifier"),
        std::string::npos)
        << glsl->format();
}

// [SECTION] Material instances (docs/materials.md, "Material instances")
// A copy of content/ (with its loom.project) holding a red instance of glossy-graph.mat.
struct InstanceContent {
    fs::path dir = scratchDir("content");
    std::string parent, instance;
    InstanceContent() {
        fs::copy(sourcePath("content"), dir, fs::copy_options::recursive);
        parent = (dir / "materials" / "glossy-graph.mat").string();
        instance = (dir / "materials" / "red-glossy.mat").string();
        writeFile(
            instance,
            R"({"parent": "glossy-graph.mat", "properties": {"Main Color": [1.0, 0.05, 0.05]}})");
    }
};

// LitSphere's ball, light and camera, drawn with `material` by `renderer`.
Image drawSphere(Renderer& renderer, const std::shared_ptr<Material>& material,
                 FrameStats* stats = nullptr) {
    Scene scene;
    scene.ambient = glm::vec3(0.0f);
    addMeshNode(scene, "Ball", makeSphere(1.0f, 16, 24), material);
    NodeId camera = addTopCamera(scene, 1.2f);
    Light light;
    light.type = LightType::Point;
    light.intensity = 1.2f;
    light.castShadows = false;
    addLight(scene, light, {0.9f, 1.3f, 0.2f}, {0.0f, -1.0f, 0.0f});
    RenderTarget target(256, 256);
    FrameStats frame = renderer.render(scene, sceneCameraView(scene, camera, 1.0f), target);
    if (stats) *stats = frame;
    EXPECT_TRUE(renderer.problems().empty()) << describe(renderer.problems());
    return target.readPixels();
}

// Pixels where channel `c` of `a` and `b` differ by more than `tolerance`.
int differingIn(const Image& a, const Image& b, int c, int tolerance) {
    int n = 0;
    for (size_t i = 0; i < a.rgba.size(); i += 4)
        n += std::abs(int(a.rgba[i + c]) - int(b.rgba[i + c])) > tolerance;
    return n;
}

TEST(GraphInstance, AnInstanceDrawsItsColorWithTheParentsShadingAndEffect) {
    gpu();
    InstanceContent content;
    AssetCache assets;
    auto parent = assets.material(content.parent);
    auto instance = assets.material(content.instance);
    ASSERT_TRUE(assets.problems().empty()) << describe(assets.problems());
    EXPECT_EQ(instance->effect, parent->effect);
    EXPECT_EQ(std::get<glm::vec4>(instance->values.at("_MainColor")),
              glm::vec4(1.0f, 0.05f, 0.05f, 1.0f));
    // The parent's brick texture (an importer's value) is inherited.
    EXPECT_EQ(std::get<std::shared_ptr<Texture>>(instance->values.at("_BaseRGBGlossA")),
              std::get<std::shared_ptr<Texture>>(parent->values.at("_BaseRGBGlossA")));
    Renderer renderer(assets);
    Image white = drawSphere(renderer, parent), red = drawSphere(renderer, instance);
    // Main Color multiplies the texture: green and blue fall where the ball is, red stays,
    // and the highlight (Specular Color, not multiplied) and the background are the same.
    EXPECT_GT(differingIn(white, red, 1, 16), 5000);
    EXPECT_GT(differingIn(white, red, 2, 16), 5000);
    EXPECT_LT(differingIn(white, red, 0, 2), 256 * 256 / 100);
    EXPECT_EQ(pixel(white, 2, 2), pixel(red, 2, 2));
}

TEST(GraphInstance, LoadingAndDrawingAnInstanceCompilesNothing) {
    gpu();
    InstanceContent content;
    AssetCache assets;
    auto parent = assets.material(content.parent);
    Renderer renderer(assets);
    FrameStats first;
    drawSphere(renderer, parent, &first);
    EXPECT_GT(first.programsBuilt, 0);
    double graphs = startup::total(startup::Part::Graphs);
    double glslang = startup::total(startup::Part::Validation);
    uint64_t revision = parent->effect->revision;
    size_t effects = assets.effects().size();
    auto instance = assets.material(content.instance);
    ASSERT_TRUE(assets.problems().empty()) << describe(assets.problems());
    EXPECT_EQ(startup::total(startup::Part::Graphs), graphs);  // no graph compiled
    EXPECT_EQ(parent->effect->revision, revision);             // no effect parsed
    EXPECT_EQ(assets.effects().size(), effects);
    FrameStats second;
    drawSphere(renderer, instance, &second);
    EXPECT_EQ(second.programsBuilt, 0);  // no GL link: the parent's programs draw it
    EXPECT_EQ(startup::total(startup::Part::Validation), glslang);  // no glslang
}

TEST(GraphInstance, AGraphEditOfTheParentShowsOnTheInstance) {
    gpu();
    InstanceContent content;
    AssetCache assets;
    auto instance = assets.material(content.instance);
    auto parent = assets.loadedMaterial(content.parent);
    ASSERT_TRUE(parent);
    Image before = [&] {
        Renderer renderer(assets);
        return drawSphere(renderer, instance);
    }();
    uint64_t effectRevision = instance->effect->revision, revision = instance->revision;
    // The graph's Specular Color default, which the instance does not override: from gray
    // to none.
    std::string text = readText(content.parent);
    const std::string from = R"("Specular": {"value": [0.6, 0.6, 0.6])";
    size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos);
    text.replace(at, from.size(), R"("Specular": {"value": [0.0, 0.0, 0.0])");
    fs::file_time_type stamp = fs::last_write_time(content.parent);
    writeFile(content.parent, text);
    fs::last_write_time(content.parent, stamp + std::chrono::seconds(1));
    std::vector<std::string> reloaded;
    for (int i = 0; i < 50 && reloaded.empty(); ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        reloaded = assets.poll(std::chrono::milliseconds(0));
    }
    EXPECT_TRUE(std::count(reloaded.begin(), reloaded.end(), parent->path));
    EXPECT_TRUE(std::count(reloaded.begin(), reloaded.end(), instance->path));
    ASSERT_TRUE(assets.problems().empty()) << describe(assets.problems());
    EXPECT_EQ(instance->effect, parent->effect);
    EXPECT_GT(instance->effect->revision, effectRevision);
    EXPECT_GT(instance->revision, revision);
    EXPECT_EQ(std::get<glm::vec4>(instance->values.at("_MainColor")),
              glm::vec4(1.0f, 0.05f, 0.05f, 1.0f));
    Renderer renderer(assets);
    Image after = drawSphere(renderer, instance);
    EXPECT_GT(differing(before, after, 8), 100);
}

}  // namespace
}  // namespace loom
