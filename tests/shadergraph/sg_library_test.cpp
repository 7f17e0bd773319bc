// The node library: every node declared once with a GLSL emission (the MaterialX habit),
// the nodes users of other tools look for, data-file nodes added without rebuilding, saved
// groups instantiated in another graph, and the generated reference page.
//
// LOOM_UPDATE_DOCS=1 rewrites docs/nodes.md and content/nodes/glossy.json from the code
// instead of comparing them.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>

#include "sg_test_util.h"
#include "shadergraph/material_file.h"

using namespace loom::sg;
using loom::sg::test::Editor;
using loom::test::describe;
using loom::test::readText;
namespace fs = std::filesystem;

namespace {

const fs::path kSource = LOOM_SOURCE_DIR;

bool updating() {
    return std::getenv("LOOM_UPDATE_DOCS") != nullptr;
}

// Compares `text` with the file, or rewrites the file when updating.
void expectFile(const fs::path& path, const std::string& text) {
    if (updating()) {
        std::ofstream(path, std::ios::binary) << text;
        return;
    }
    EXPECT_EQ(readText(path), text) << path << " is out of date: run the test with "
                                    << "LOOM_UPDATE_DOCS=1 to regenerate it";
}

NodeLibrary fullLibrary() {
    NodeLibrary library = NodeLibrary::builtIn();
    Diagnostics problems = library.loadDirectory(kSource / "content/nodes");
    EXPECT_FALSE(hasErrors(problems)) << describe(problems);
    return library;
}

// Every placeholder an output needs is assigned somewhere in the snippet.
bool assigns(const std::string& glsl, const std::string& port) {
    return glsl.find("{" + port + "} =") != std::string::npos;
}

// [SECTION] Declarations
TEST(Library, EveryBuiltInDeclarationIsSound) {
    for (const auto& d : test::library().definitions()) {
        EXPECT_TRUE(checkDefinition(d).empty()) << d.type << "\n" << describe(checkDefinition(d));
    }
}

TEST(Library, EveryNodeTypeHasAGlslEmission) {
    NodeLibrary library = fullLibrary();
    for (const auto& d : library.definitions()) {
        if (d.groupTemplate) continue;  // a group emits its nodes' GLSL
        std::vector<Settings> variants = {d.defaultSettings()};
        for (const auto& setting : d.settings) {
            for (const auto& option : setting.options) {
                Settings s = d.defaultSettings();
                s[setting.name] = option;
                variants.push_back(s);
            }
        }
        for (const auto& settings : variants) {
            std::vector<PortDefinition> inputs, outputs;
            ASSERT_EQ(d.portsFor(settings, inputs, outputs), "") << d.type;
            std::string glsl = d.glslFor(settings);
            EXPECT_FALSE(glsl.empty()) << d.type;
            for (const auto& port : outputs) {
                EXPECT_TRUE(assigns(glsl, port.name)) << d.type << " " << port.name << "\n" << glsl;
            }
            if (!d.baseGlsl.empty()) {
                for (const auto& port : outputs) {
                    EXPECT_TRUE(assigns(d.glslFor(settings, true), port.name)) << d.type;
                }
            }
        }
    }
}

TEST(Library, TransformsEmitAConversionForEverySpaceAndKind) {
    const NodeDefinition* transform = test::library().find("Transform");
    ASSERT_NE(transform, nullptr);
    for (const char* from : {"object", "world", "tangent", "view"}) {
        for (const char* to : {"object", "world", "tangent", "view"}) {
            for (const char* kind : {"direction", "point", "normal"}) {
                Settings s = transform->defaultSettings();
                s["From"] = std::string(from);
                s["To"] = std::string(to);
                s["Kind"] = std::string(kind);
                std::string glsl = transform->glslFor(s);
                EXPECT_TRUE(assigns(glsl, "Out")) << glsl;
                EXPECT_NE(glsl.find("{In}"), std::string::npos) << glsl;
                for (size_t at = glsl.find('$'); at != std::string::npos;
                     at = glsl.find('$', at + 1)) {
                    size_t end = glsl.find_first_not_of(
                        "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789", at + 1);
                    EXPECT_NE(findBuiltin(glsl.substr(at + 1, end - at - 1)), nullptr) << glsl;
                }
            }
        }
    }
}

TEST(Library, BuiltinValuesOnlyUseBuiltinValues) {
    for (const auto& b : builtinValues()) {
        for (size_t at = b.glsl.find('$'); at != std::string::npos; at = b.glsl.find('$', at + 1)) {
            size_t end = b.glsl.find_first_not_of(
                "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789", at + 1);
            std::string name = b.glsl.substr(at + 1, end - at - 1);
            EXPECT_NE(findBuiltin(name), nullptr) << b.name << " uses $" << name;
            EXPECT_NE(name, b.name);
        }
        EXPECT_EQ(b.light, !b.baseGlsl.empty()) << b.name;
    }
}

TEST(Library, SlotsWithASpaceAreVectors) {
    for (const auto& d : test::library().definitions()) {
        std::vector<PortDefinition> inputs, outputs;
        d.portsFor(d.defaultSettings(), inputs, outputs);
        std::set<std::string> names;
        for (const auto* list : {&inputs, &outputs}) {
            for (const auto& port : *list) {
                if (port.space != Space::Generic) {
                    EXPECT_EQ(port.type, SlotType::Vec3) << d.type << "." << port.name;
                }
                EXPECT_TRUE(names.insert(port.name).second) << d.type << "." << port.name;
            }
        }
    }
}

TEST(Library, StagesAndLightFlags) {
    const auto& lib = test::library();
    for (const char* type : {"Texture 2D", "Normal Map", "Cube Map"}) {
        EXPECT_EQ(lib.find(type)->stage, Stage::Fragment) << type;
    }
    for (const char* type : {"Light", "Lambert", "Blinn-Phong", "Ward", "Cook-Torrance"}) {
        EXPECT_TRUE(lib.find(type)->light) << type;
    }
    for (const char* type : {"Transform", "UV", "Position", "Add", "Multiply", "Lerp", "Value"}) {
        EXPECT_TRUE(lib.find(type)->linear) << type;
    }
    for (const char* type : {"Normalize", "Power", "Texture 2D", "Divide"}) {
        EXPECT_FALSE(lib.find(type)->linear) << type;
    }
    const NodeDefinition* light = lib.find("Light");
    EXPECT_EQ(light->outputs[2].keywords, (std::vector<std::string>{"POINT SPOT DIRECTIONAL"}));
    EXPECT_EQ(light->outputs[3].keywords, (std::vector<std::string>{"SHADOW NOSHADOW"}));
    EXPECT_EQ(lib.find("Output")->inputs[3].stage, Stage::Vertex);
}

// [SECTION] The nodes users look for
const std::vector<std::string> kRequired = {"Value",
                                            "Color",
                                            "Vector 2",
                                            "Vector 3",
                                            "Vector 4",
                                            "Time",
                                            "UV",
                                            "Position",
                                            "Normal",
                                            "Tangent",
                                            "View Direction",
                                            "Camera Position",
                                            "Light",
                                            "Add",
                                            "Subtract",
                                            "Multiply",
                                            "Divide",
                                            "Negate",
                                            "One Minus",
                                            "Abs",
                                            "Floor",
                                            "Fraction",
                                            "Min",
                                            "Max",
                                            "Clamp",
                                            "Saturate",
                                            "Power",
                                            "Sqrt",
                                            "Exp",
                                            "Log",
                                            "Sin",
                                            "Cos",
                                            "Lerp",
                                            "Step",
                                            "Smoothstep",
                                            "Dot",
                                            "Cross",
                                            "Length",
                                            "Distance",
                                            "Normalize",
                                            "Reflect",
                                            "Refract",
                                            "Fresnel",
                                            "Swizzle",
                                            "Split",
                                            "Combine",
                                            "Texture 2D",
                                            "Normal Map",
                                            "Cube Map",
                                            "Parallax Offset",
                                            "Transform",
                                            "Lambert",
                                            "Blinn-Phong",
                                            "Ward",
                                            "Cook-Torrance",
                                            "Output",
                                            "Custom GLSL"};

TEST(Library, HasTheNodesTheIssueAsksFor) {
    for (const auto& type : kRequired) EXPECT_NE(test::library().find(type), nullptr) << type;
}

TEST(Library, UsersFindNodesByTheNamesOfOtherTools) {
    struct Case {
        const char* search;
        const char* finds;
    };
    for (const Case& c :
         {Case{"mix", "Lerp"}, Case{"environment", "Cube Map"}, Case{"frac", "Fraction"},
          Case{"separate", "Split"}, Case{"append", "Combine"}, Case{"anisotropic", "Ward"},
          Case{"pbr", "Cook-Torrance"}, Case{"self", "Output"}, Case{"bump", "Normal Map"},
          Case{"custom function", "Custom GLSL"}, Case{"texcoord", "UV"}}) {
        bool found = false;
        for (const auto* d : test::library().search(c.search)) found = found || d->type == c.finds;
        EXPECT_TRUE(found) << c.search << " should find " << c.finds;
    }
}

TEST(Library, OutputCarriesTheRenderState) {
    const NodeDefinition* output = test::library().find("Output");
    std::set<std::string> settings;
    for (const auto& s : output->settings) settings.insert(s.name);
    EXPECT_EQ(settings, (std::set<std::string>{"Blend", "Cull", "Depth Write", "Queue"}));
    std::set<std::string> inputs;
    for (const auto& p : output->inputs) inputs.insert(p.name);
    EXPECT_EQ(inputs, (std::set<std::string>{"Color", "Alpha", "Emission", "Vertex Position"}));
}

// [SECTION] Data-file nodes
TEST(DataFileNodes, TheExampleLoadsAndWorksLikeABuiltInNode) {
    NodeLibrary library = fullLibrary();
    const NodeDefinition* checker = library.find("Checker");
    ASSERT_NE(checker, nullptr);
    EXPECT_EQ(checker->source, "checker.json");
    EXPECT_EQ(checker->inputs[0].binding, "$uv0");
    Document doc;
    EditResult added = apply(doc, library, makeAddNode(library, "Checker"));
    ASSERT_TRUE(added.applied);
    EditResult out = apply(doc, library, makeAddNode(library, "Output"));
    ASSERT_TRUE(
        apply(doc, library, op::Connect{{added.created[0], "Color"}, {out.created[0], "Color"}})
            .applied);
    CompileGraph compiled = buildCompileGraph(doc.graph, library);
    ASSERT_NE(compiled.find(added.created[0]), nullptr);
    EXPECT_NE(compiled.find(added.created[0])->glsl.find("floor({UV} * {Scale})"),
              std::string::npos);
}

TEST(DataFileNodes, ANodeIsOneJsonObject) {
    NodeLibrary library = NodeLibrary::builtIn();
    const char* posterize = R"({
        "version": 1, "type": "Posterize", "category": "Math",
        "inputs": [{"name": "In", "default": 0.5},
                   {"name": "Steps", "type": "float", "default": 4}],
        "outputs": [{"name": "Out"}],
        "glsl": "{Out} = floor({In} * {Steps}) / {Steps};"
    })";
    Diagnostics problems = library.addFromJson(posterize, "inline");
    EXPECT_TRUE(problems.empty()) << describe(problems);
    ASSERT_NE(library.find("Posterize"), nullptr);
    Editor e;
    NodeId v = e.add("Vector 3");
    EditResult p = apply(e.doc, library, makeAddNode(library, "Posterize"));
    ASSERT_TRUE(apply(e.doc, library, op::Connect{{v, "Out"}, {p.created[0], "In"}}).applied);
    EXPECT_EQ(e.type(p.created[0], "Out"), SlotType::Vec3);  // generic like a built-in node
}

// A data-file definition of type A made of JSON fields.
std::string definitionOf(const std::string& fields, bool versioned = true) {
    return std::string("{") + (versioned ? R"("version": 1, )" : "") + R"("type": "A", )" + fields +
           "}";
}

const std::string kOut = R"("outputs": [{"name": "Out", "type": "float"}])";
const std::string kGlsl = R"("glsl": "{Out} = 1.0;")";

TEST(DataFileNodes, BadDefinitionsAreRefusedWithCodes) {
    struct Case {
        std::string json;
        Code code;
    };
    const Case cases[] = {
        {"not json", Code::JsonSyntax},
        {definitionOf(kOut + ", " + kGlsl, false), Code::GraphVersion},
        {definitionOf(kOut + R"(, "glsl": "{Out} = {Nope};")"), Code::LibraryBadPlaceholder},
        {definitionOf(kOut + R"(, "glsl": "{Out} = $nope;")"), Code::LibraryBadPlaceholder},
        {definitionOf(R"("outputs": [{"name": "Out", "type": "float4"}], )" + kGlsl),
         Code::LibraryBadDefinition},
        {R"({"version": 1, "type": "Add", )" + kOut + ", " + kGlsl + "}",
         Code::LibraryDuplicateType},
        {definitionOf(kOut), Code::LibraryBadDefinition},
        {definitionOf(R"("inputs": [{"name": "X", "type": "vec3", "default": [1, 2]}], )" + kOut +
                      ", " + kGlsl),
         Code::LibraryBadDefinition},
        {definitionOf(R"("inputs": [{"name": "X", "type": "float", "space": "world"}], )" + kOut +
                      R"(, "glsl": "{Out} = {X};")"),
         Code::LibraryBadDefinition},
        {definitionOf(R"("inputs": [{"name": "Out", "type": "float"}], )" + kOut + ", " + kGlsl),
         Code::LibraryBadDefinition},
    };
    for (const auto& c : cases) {
        NodeLibrary library = NodeLibrary::builtIn();
        size_t before = library.definitions().size();
        Diagnostics problems = library.addFromJson(c.json, "case");
        EXPECT_TRUE(hasCode(problems, c.code)) << c.json << "\n" << describe(problems);
        EXPECT_EQ(library.definitions().size(), before) << c.json;
    }
}

// [SECTION] Saved groups (thesis §6.2.1, fig. 8.5)
// The thesis's "Glossy" group: texture times a color into Blinn-Phong, gloss from alpha.
Document glossyGraph(NodeId& group) {
    Editor e;
    NodeId tex = e.add("Texture 2D", kNoNode, {0, 0}), tint = e.add("Color", kNoNode, {0, 160}),
           multiply = e.add("Multiply", kNoNode, {180, 60}),
           blinn = e.add("Blinn-Phong", kNoNode, {360, 60});
    e.wire(tex, "Color", multiply, "A");
    e.wire(tint, "Out", multiply, "B");
    e.wire(multiply, "Out", blinn, "Diffuse");
    e.wire(tex, "Alpha", blinn, "Gloss");
    group = e.apply(op::Group{{tex, tint, multiply, blinn}, "Glossy"}).created.at(0);
    for (auto [node, slot, name] : std::vector<std::tuple<NodeId, std::string, std::string>>{
             {tex, "Texture", "Main Texture"},
             {tex, "UV", "UV"},
             {tint, "Color", "Main Color"},
             {blinn, "Normal", "Normal"},
             {blinn, "Shininess", "Shininess"},
             {blinn, "Color", "Color"}}) {
        EditResult published = e.apply(op::Publish{{node, slot}, name, {}});
        EXPECT_TRUE(published.applied) << name << describe(published.diagnostics);
    }
    return e.doc;
}

TEST(SavedGroups, AGroupSavesAsADefinitionFile) {
    NodeId group;
    Document doc = glossyGraph(group);
    std::string text = saveGroupDefinition(
        doc, group, "Glossy", "Groups",
        "Textured Blinn-Phong with the gloss in the texture's alpha (thesis fig. 8.5).");
    ASSERT_FALSE(text.empty());
    expectFile(kSource / "content/nodes/glossy.json", text);
}

TEST(SavedGroups, ASavedGroupInstantiatesInAnotherGraph) {
    NodeId group;
    Document source = glossyGraph(group);
    NodeLibrary library = NodeLibrary::builtIn();
    Diagnostics problems = library.addFromJson(
        saveGroupDefinition(source, group, "Glossy", "Groups", "x"), "glossy.json");
    ASSERT_FALSE(hasErrors(problems)) << describe(problems);
    const NodeDefinition* glossy = library.find("Glossy");
    ASSERT_NE(glossy, nullptr);
    ASSERT_TRUE(glossy->groupTemplate);

    Document doc;  // another graph, with nodes of its own first
    ASSERT_TRUE(apply(doc, library, makeAddNode(library, "Normal Map")).applied);
    ASSERT_TRUE(apply(doc, library, makeAddNode(library, "Output")).applied);
    EditResult added = apply(doc, library, makeAddNode(library, "Glossy", kNoNode, {300, 0}));
    ASSERT_TRUE(added.applied) << describe(added.diagnostics);
    NodeId instance = added.created[0];
    EXPECT_TRUE(invariantViolations(doc).empty());
    const Node node = *findNode(doc.graph, instance);  // a copy: edits replace the document
    EXPECT_EQ(node.children.size(), 4u);
    EXPECT_EQ(node.name, "Glossy");
    std::vector<std::string> slots;
    for (const auto& s : node.inputs) slots.push_back(s.name);
    EXPECT_EQ(slots, (std::vector<std::string>{"Main Texture", "UV", "Main Color", "Normal",
                                               "Shininess"}));
    // Wire it in: the normal map's tangent normal goes straight in (no transform).
    EditResult normal = apply(doc, library, op::Connect{{1, "Normal"}, {instance, "Normal"}});
    ASSERT_TRUE(normal.applied) << describe(normal.diagnostics);
    EXPECT_TRUE(normal.created.empty());
    ASSERT_TRUE(apply(doc, library, op::Connect{{instance, "Color"}, {2, "Color"}}).applied);
    CompileGraph compiled = buildCompileGraph(doc.graph, library);
    EXPECT_FALSE(hasErrors(compiled.diagnostics)) << describe(compiled.diagnostics);
    EXPECT_GE(compiled.nodes.size(), 5u);
    // Its inner nodes sit where they sat in the saved group.
    NodeId firstChild = node.children.front().id;
    EXPECT_EQ(doc.layout.nodes.at(firstChild).position, (Vec2{0, 0}));
    // A second copy gets ids of its own.
    EditResult again = apply(doc, library, makeAddNode(library, "Glossy"));
    ASSERT_TRUE(again.applied);
    EXPECT_TRUE(invariantViolations(doc).empty());
}

TEST(SavedGroups, ASavedGroupKeepsItsNodesStages) {
    NodeId group;
    Document source = glossyGraph(group);
    NodeId blinn = findNode(source.graph, group)->children.back().id;
    ASSERT_EQ(findNode(source.graph, blinn)->type, "Blinn-Phong");
    ASSERT_TRUE(apply(source, test::library(), op::SetStage{blinn, Stage::Vertex}).applied);
    NodeLibrary library = NodeLibrary::builtIn();
    Diagnostics problems = library.addFromJson(
        saveGroupDefinition(source, group, "Glossy", "Groups", "x"), "glossy.json");
    ASSERT_FALSE(hasErrors(problems)) << describe(problems);
    const Node& copy = library.find("Glossy")->groupTemplate->children.back();
    EXPECT_EQ(copy.type, "Blinn-Phong");
    EXPECT_EQ(copy.stage, Stage::Vertex);  // per-vertex lighting, in every copy of the group
}

// [SECTION] The reference page
TEST(Docs, NodeReferenceMatchesTheDeclarations) {
    expectFile(kSource / "docs/nodes.md", nodeReferenceMarkdown(fullLibrary()));
}

TEST(Docs, NodeReferenceListsEveryRequiredNode) {
    std::string page = nodeReferenceMarkdown(fullLibrary());
    for (const auto& type : kRequired) {
        EXPECT_NE(page.find("\n### " + type + "\n"), std::string::npos) << type;
    }
    EXPECT_NE(page.find("\n### Checker\n"), std::string::npos);
    EXPECT_NE(page.find("\n### Glossy\n"), std::string::npos);
}

}  // namespace
