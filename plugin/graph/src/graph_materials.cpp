// Graph materials: the "graph" importer and the helpers tools share with it.
#include "plugin/graph_materials.h"

#include <algorithm>
#include <map>
#include <memory>
#include <mutex>

#include <engine/assets.h>
#include <engine/project.h>
#include <engine/startup.h>

namespace loom::plugin {
namespace fs = std::filesystem;

namespace {

std::mutex gLibraryMutex;

// The project root of the files in `folder` (docs/project.md), when it has a "nodes" folder
// inside it (not a symlink out of it).
std::optional<fs::path> projectWithNodes(const fs::path& folder) {
    fs::path root = projectRootFor(folder);
    std::error_code ec;
    if (fs::is_directory(root / "nodes", ec) && insideRoot(root / "nodes", root)) return root;
    return std::nullopt;
}

// The project's node files a graph in `folder` is read with (libraryFor loads them), sorted.
std::vector<std::string> nodeFiles(const fs::path& folder) {
    std::vector<std::string> files;
    std::optional<fs::path> project = projectWithNodes(folder);
    if (!project) return files;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(*project / "nodes", ec))
        if (entry.path().extension() == ".json") files.push_back(entry.path().string());
    std::sort(files.begin(), files.end());
    return files;
}

std::string title(const sg::Graph& graph, sg::NodeId id) {
    const sg::Node* node = sg::findNode(graph, id);
    return node ? node->title() : std::string("?");
}

// The title of node `id` for a diagnostic's origin; empty when `graph` has no such node (one
// the compiler added, or one of a file that did not load).
std::string originTitle(const sg::Graph& graph, sg::NodeId id) {
    const sg::Node* node = id != sg::kNoNode ? sg::findNode(graph, id) : nullptr;
    return node ? node->title() : std::string();
}

void addNodeTitles(std::vector<Diagnostic>& problems, size_t from, const sg::Graph& graph) {
    for (size_t i = from; i < problems.size(); ++i)
        problems[i].origin.nodeTitle = originTitle(graph, problems[i].origin.node);
}

// A GLSL problem in the generated text, pinned on the node whose code it is. glslang found
// it, not the graph: the origin names the node and no graph code.
void pinOnNode(Diagnostic& problem, const sg::CompiledEffect& effect, const sg::Graph& graph) {
    sg::Diagnostic onNode = nodeDiagnostic(problem, effect, graph);
    if (onNode.node == sg::kNoNode) return;
    problem.origin.node = onNode.node;
    problem.origin.nodeTitle = originTitle(graph, onNode.node);
}

Severity engineSeverity(sg::Severity severity) {
    switch (severity) {
        case sg::Severity::Error: return Severity::Error;
        case sg::Severity::Warning: return Severity::Warning;
        case sg::Severity::Note: return Severity::Note;
    }
    return Severity::Error;
}

// Compiles the "graph" section of a material document for the engine.
std::optional<ImportedEffect> importGraph(const nlohmann::json& section, const std::string& path,
                                          std::vector<Diagnostic>& problems) {
    startup::Timed timed(startup::Part::Graphs);
    fs::path folder = fs::path(path).parent_path();
    sg::Diagnostics graphProblems;
    const sg::NodeLibrary& library = libraryFor(folder, &graphProblems);
    sg::LoadOptions load;
    load.file = path;
    load.projectRoot = projectRootFor(folder);
    nlohmann::ordered_json graph = nlohmann::ordered_json::parse(section.dump());
    auto document =
        std::make_shared<sg::Document>(sg::graphFromJson(graph, library, load, graphProblems));
    sg::CompilerOptions options;
    options.name = effectNameFor(path);
    auto effect =
        std::make_shared<sg::CompiledEffect>(sg::compileGraph(document->graph, library, options));
    size_t before = problems.size();
    for (const auto& p : graphProblems) problems.push_back(toEngineDiagnostic(p, path));
    for (const auto& p : effect->diagnostics) problems.push_back(toEngineDiagnostic(p, path));
    addNodeTitles(problems, before, document->graph);
    if (!effect->ok()) return std::nullopt;
    ImportedEffect imported;
    imported.text = effect->text;
    imported.properties = effect->textures;
    imported.dependencies = nodeFiles(folder);
    imported.explain = [effect, document](Diagnostic& d) {
        pinOnNode(d, *effect, document->graph);
    };
    return imported;
}

}  // namespace

void registerGraphMaterials() {
    registerEffectImporter("graph", importGraph);
}

std::vector<Diagnostic> checkNodeFile(const fs::path& file) {
    std::vector<Diagnostic> problems;
    if (!checkOpenedFile(file.string(), problems)) return problems;
    sg::NodeLibrary library = sg::NodeLibrary::builtIn();
    for (const sg::Diagnostic& p : library.loadFile(file))
        problems.push_back(toEngineDiagnostic(p, file.string()));
    return problems;
}

fs::path projectRootFor(const fs::path& folder) {
    return projectRootOf(folder / kProjectMarker);  // the root of a file in `folder`
}

const sg::NodeLibrary& libraryFor(const fs::path& folder, sg::Diagnostics* problems) {
    static std::map<fs::path, std::pair<std::unique_ptr<sg::NodeLibrary>, sg::Diagnostics>> cache;
    std::optional<fs::path> project = projectWithNodes(folder);
    fs::path key = project ? *project : fs::path();
    std::lock_guard<std::mutex> lock(gLibraryMutex);
    auto& entry = cache[key];
    if (!entry.first) {
        entry.first = std::make_unique<sg::NodeLibrary>(sg::NodeLibrary::builtIn());
        if (project) entry.second = entry.first->loadDirectory(*project / "nodes");
    }
    if (problems) problems->insert(problems->end(), entry.second.begin(), entry.second.end());
    return *entry.first;
}

std::string effectNameFor(const fs::path& file) {
    return file.stem().string();
}

sg::MaterialAsset loadGraphFile(const fs::path& file, const sg::NodeLibrary& library,
                                sg::Diagnostics& problems) {
    sg::LoadOptions load;
    load.file = file;
    load.projectRoot = projectRootFor(file.parent_path());
    if (!insideRoot(file, load.projectRoot)) {
        problems.push_back({sg::Code::PathOutsideProject,
                            sg::Severity::Error,
                            sg::kNoNode,
                            {},
                            file.string() + " lies outside the project root " +
                                load.projectRoot.string() + " (a symlink out of it); not read"});
        return {};
    }
    return sg::loadMaterial(file, library, load, problems);
}

GraphMaterial compileMaterialFile(const fs::path& file, sg::Diagnostics& problems,
                                  sg::CompilerOptions options) {
    GraphMaterial material;
    const sg::NodeLibrary& library = libraryFor(file.parent_path(), &problems);
    size_t before = problems.size();
    material.asset = loadGraphFile(file, library, problems);
    for (size_t i = before; i < problems.size(); ++i)
        if (problems[i].code == sg::Code::PathOutsideProject && problems[i].node == sg::kNoNode)
            return material;  // the file itself was not read: nothing to compile
    if (options.name == "Graph") options.name = effectNameFor(file);
    material.effect = sg::compileGraph(material.asset.document.graph, library, options);
    problems.insert(problems.end(), material.effect.diagnostics.begin(),
                    material.effect.diagnostics.end());
    return material;
}

Diagnostic toEngineDiagnostic(const sg::Diagnostic& problem, const std::string& file) {
    // The graph's code, node and slot stay data (the origin); the engine's code says only
    // that an importer found the problem.
    Diagnostic d = makeDiagnostic(DiagnosticCode::MaterialImport, engineSeverity(problem.severity),
                                  file, "", 0, 0, problem.message);
    d.origin = {std::string(sg::codeName(problem.code)), problem.node, {}, problem.slot};
    return d;
}

sg::Diagnostic nodeDiagnostic(const Diagnostic& problem, const sg::CompiledEffect& effect,
                              const sg::Graph& graph) {
    sg::Diagnostic d{sg::Code::GlslError, sg::Severity::Error, sg::kNoNode, {}, problem.message};
    if (problem.severity == Severity::Warning) d.severity = sg::Severity::Warning;
    bool generated = problem.where.file.find('#') != std::string::npos;
    if (!generated || problem.where.line <= 0) return d;
    d.node = effect.sourceMap.nodeAt(problem.where.line);
    if (d.node == sg::kNoNode) return d;
    d.message =
        "node " + std::to_string(d.node) + " '" + title(graph, d.node) + "': " + problem.message;
    return d;
}

}  // namespace loom::plugin
