#pragma once
// Graph materials in the engine: the shader graph plugin's importer for the "graph" section
// of a `.mat` file (engine/effects/include/engine/assets.h), and the same steps for tools
// (`loom compile`) and tests. The engine never calls this code by name: registerGraphMaterials()
// hands it the importer, like any other plugin.
//
//     loom::plugin::registerGraphMaterials();
//     auto material = assets.material("content/materials/silver.mat");  // compiled from its graph
#include <filesystem>
#include <string>
#include <vector>

#include <engine/diagnostics.h>
#include <shadergraph/compiler.h>
#include <shadergraph/material_file.h>

namespace loom::plugin {

// Registers the "graph" importer with the engine. Idempotent.
void registerGraphMaterials();

// The node library for graphs under `folder`: the built-in nodes plus the data-file nodes of
// the "nodes" folder at their project root (content/nodes for content/materials). Cached.
const sg::NodeLibrary& libraryFor(const std::filesystem::path& folder,
                                  sg::Diagnostics* problems = nullptr);

// The project root of the files in `folder` (docs/project.md): graph texture paths may not
// leave it.
std::filesystem::path projectRootFor(const std::filesystem::path& folder);

// `loom check` of a data-file node (docs/nodes.md): its problems as engine diagnostics.
std::vector<Diagnostic> checkNodeFile(const std::filesystem::path& file);

// A graph material file, read only when it lies inside its project root once symlinks are
// followed (else path.outside_project, and nothing of it is read).
sg::MaterialAsset loadGraphFile(const std::filesystem::path& file, const sg::NodeLibrary& library,
                                sg::Diagnostics& problems);

struct GraphMaterial {
    sg::MaterialAsset asset;
    sg::CompiledEffect effect;
};

// Loads a graph material and compiles its graph; the problems of both, all at once.
GraphMaterial compileMaterialFile(const std::filesystem::path& file, sg::Diagnostics& problems,
                                  sg::CompilerOptions options = {});

// The effect name a material's graph compiles to ("Graph/silver").
std::string effectNameFor(const std::filesystem::path& file);

// A graph problem as the engine reports it, located at the material file.
Diagnostic toEngineDiagnostic(const sg::Diagnostic& problem, const std::string& file);

// A problem found in the generated text (a GLSL error) said in terms of the node whose code
// it is: "node 7 'Custom GLSL': ...". Leaves problems elsewhere as they are.
sg::Diagnostic nodeDiagnostic(const Diagnostic& problem, const sg::CompiledEffect& effect,
                              const sg::Graph& graph);

}  // namespace loom::plugin
