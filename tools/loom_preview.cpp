// `loom preview MATERIAL.mat --node ID|NAME -o OUT.png`: a node's preview drawn headless, as
// the graph editor draws it in a maximized node (plugin/graph_preview.h): the node's output
// on a sphere, cube or plane, framed on where the graph's vertex stage puts the mesh.
#include <algorithm>
#include <cctype>
#include <iostream>
#include <set>

#include <engine/gpu.h>
#include <plugin/graph_materials.h>
#include <plugin/graph_preview.h>

#include "commands.h"

namespace loom::tools {

namespace {

struct PreviewOptions {
    std::string file, node, slot, mesh = "sphere", out;
    int size = 256;
    bool lit = false;
};

void collect(const std::vector<sg::Node>& nodes, std::vector<const sg::Node*>& into) {
    for (const sg::Node& node : nodes) {
        into.push_back(&node);
        collect(node.children, into);
    }
}

bool isNumber(const std::string& text) {
    return !text.empty() && std::all_of(text.begin(), text.end(), [](char c) {
        return std::isdigit(static_cast<unsigned char>(c));
    });
}

// The node `spec` names in `graph`: its id, or its title (its name, or its type when it has
// none); null, with the reason printed, when none or several do.
const sg::Node* findNamed(const sg::Graph& graph, const std::string& spec,
                          const std::string& file) {
    std::vector<const sg::Node*> nodes, found;
    collect(graph.nodes, nodes);
    for (const sg::Node* node : nodes)
        if (isNumber(spec) ? std::to_string(node->id) == spec : node->title() == spec)
            found.push_back(node);
    if (found.size() == 1) return found.front();
    if (found.empty()) {
        std::cerr << file << ": error: no node " << (isNumber(spec) ? "with id " : "named '")
                  << spec << (isNumber(spec) ? "" : "'") << "; its nodes are:";
        for (const sg::Node* node : nodes)
            std::cerr << ' ' << node->id << " '" << node->title() << "'";
        std::cerr << '\n';
        return nullptr;
    }
    std::cerr << file << ": error: " << found.size() << " nodes are named '" << spec << "' (ids";
    for (const sg::Node* node : found) std::cerr << ' ' << node->id;
    std::cerr << "): give the id of one with --node\n";
    return nullptr;
}

// A file as the user would type it: from the current folder when it lies below it.
std::string asTyped(const std::string& file) {
    std::error_code ec;
    std::filesystem::path here = std::filesystem::current_path(ec);
    std::filesystem::path relative = std::filesystem::path(file).lexically_relative(here);
    bool below = !ec && !relative.empty() && *relative.begin() != "..";
    return below ? relative.generic_string() : file;
}

int preview(const PreviewOptions& o) {
    std::optional<plugin::PreviewMesh> mesh = plugin::previewMeshFromName(o.mesh);
    if (!mesh || *mesh == plugin::PreviewMesh::Object) {
        std::cerr << "loom preview: error: --mesh wants sphere, cube or plane, got '" << o.mesh
                  << "'\n";
        return 1;
    }
    if (std::optional<InstanceChain> instance = instanceChain(o.file)) {
        std::cerr << o.file << ": error: an " << instance->text
                  << " has no graph of its own; preview a node of "
                  << (instance->rootIsGraph ? asTyped(instance->root)
                                            : std::string("its parent's graph"))
                  << '\n';
        return 1;
    }
    sg::Diagnostics problems;
    std::filesystem::path file = o.file;
    const sg::NodeLibrary& library = plugin::libraryFor(file.parent_path(), &problems);
    sg::MaterialAsset asset = plugin::loadGraphFile(file, library, problems);
    for (const auto& p : problems)
        std::cerr << plugin::toEngineDiagnostic(p, o.file).format() << '\n';
    if (sg::hasErrors(problems)) return 1;
    const sg::Node* node = findNamed(asset.document.graph, o.node, o.file);
    if (!node) return 1;

    std::string error;
    std::unique_ptr<GpuContext> gpu = GpuContext::createOffscreen(error);
    if (!gpu) {
        std::cerr << "loom preview: " << error << '\n';
        return 1;
    }
    plugin::PreviewRequest request{node->id, o.slot, o.lit};
    std::string key = o.file + "#preview";
    plugin::PreviewBuild built =
        plugin::buildPreview(asset.document.graph, library, request, key, 0);
    if (!built.ok()) {
        for (const auto& p : built.effect.diagnostics)
            std::cerr << plugin::toEngineDiagnostic(p, o.file).format() << '\n';
        std::set<std::string> said;  // glslang says the same of every variant
        for (const Diagnostic& d : built.problems) {
            if (d.severity != Severity::Error) continue;
            sg::Diagnostic onNode = plugin::nodeDiagnostic(d, built.effect, asset.document.graph);
            std::string text = plugin::toEngineDiagnostic(onNode, o.file).format();
            if (said.insert(text).second) std::cerr << text << '\n';
        }
        std::cerr << o.file << ": error: node " << node->id << " '" << node->title()
                  << "' has no preview\n";
        return 1;
    }
    AssetCache assets;
    Renderer renderer(assets);
    plugin::PreviewStage stage;
    stage.setMesh(*mesh);
    auto material = std::make_shared<Material>();
    std::vector<Diagnostic> drawProblems;
    plugin::PreviewStage::apply(assets, built, key, file, *material, drawProblems);
    RenderTarget target(o.size, o.size);
    FrameStats stats = stage.draw(renderer, material, stage.frame(renderer, *material), target);
    drawProblems.insert(drawProblems.end(), renderer.problems().begin(), renderer.problems().end());
    bool failed = printProblems(drawProblems) || stats.errorDraws > 0;
    if (!writePng(o.out, target.readPixels())) {
        std::cerr << "loom preview: cannot write " << o.out << '\n';
        return 1;
    }
    std::cout << "wrote " << o.out << " (" << o.size << "x" << o.size << ": node " << node->id
              << " '" << node->title() << "'"
              << (o.slot.empty() ? std::string() : ", output " + o.slot) << ", on a " << o.mesh
              << (built.request.lit ? ", lit" : "") << ")\n";
    return failed ? 1 : 0;
}

}  // namespace

Run addPreview(CLI::App& app) {
    auto o = std::make_shared<PreviewOptions>();
    auto* cmd = app.add_subcommand(
        "preview",
        "Render a node's preview offscreen (no display needed) into a PNG, as the graph editor "
        "shows it in a maximized node: what the node computes (a group: what feeds its "
        "output) drawn as colour on a sphere, cube or plane, lit from the upper left, framed on "
        "where the graph's vertex stage puts the mesh. An unknown node, mesh or output, or a "
        "graph that does not compile, prints the problem and exits with status 1.");
    cmd->add_option("material", o->file, "graph material (.mat)")
        ->required()
        ->check(CLI::ExistingFile);
    cmd->add_option("--node", o->node,
                    "the node: its id, or its name as the graph editor shows it (a node without "
                    "a name shows its type: \"Add\")")
        ->required();
    cmd->add_option("--slot", o->slot,
                    "which output of the node (default: its first colour output, else its "
                    "first; a group's first)");
    cmd->add_option("--mesh", o->mesh, "what the preview draws on: sphere (default), cube, plane");
    cmd->add_option("--size", o->size, "the image's width and height in pixels (default 256)")
        ->check(CLI::Range(16, 4096));
    cmd->add_flag("--lit", o->lit,
                  "light the colour as a matte surface, as Preview on object does (a lighting "
                  "node's output is lit either way)");
    cmd->add_option("-o,--output", o->out, "PNG file to write")->required();
    return [o] { return preview(*o); };
}

}  // namespace loom::tools
