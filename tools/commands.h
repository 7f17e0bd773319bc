#pragma once
// The `loom` subcommands. Each registers itself on the CLI11 app and returns the exit
// status through `run` (0 ok, 1 failed check or bad input, 2 bad usage).
#include <CLI/CLI.hpp>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <engine/diagnostics.h>
#include <engine/effect.h>

namespace loom::tools {

using Run = std::function<int()>;

Run addRender(CLI::App& app);
Run addVariants(CLI::App& app);
Run addCheck(CLI::App& app);
Run addBench(CLI::App& app);
Run addPlay(CLI::App& app);
Run addShadowcheck(CLI::App& app);
Run addTextures(CLI::App& app);
Run addEdit(CLI::App& app);
Run addCompile(CLI::App& app);
Run addPreview(CLI::App& app);

struct EditBench {
    std::string scene, node = "Steel Wall";
    int width = 1280, height = 720, samples = 10;
    bool json = false;
};
int benchEdit(const EditBench& options);

struct BrowserBench {
    int materials = 200, width = 1280, height = 720;
    bool json = false, paintOnly = false;
};
int benchBrowser(const BrowserBench& options);

struct OpenBench {
    std::string scene;  // default: the entrance scene
    int generateMaterials = 0, generateInstances = 0, width = 1280, height = 720, runs = 3;
    bool json = false, coldOnly = false, warmOnly = false;
};
int benchOpen(const OpenBench& options);

struct TruthBench {
    std::string scene;  // default: the entrance scene
    std::string light;  // only this light (default: each shadow-casting light, then all)
    int width = 1280, height = 720, samples = 20;
    bool json = false;
};
int benchTruth(const TruthBench& options);

// Writes `count` graph materials into `folder` (m000.mat, ...), each glossy-graph.mat with
// its own unpublished constant color, so that each compiles to a shader of its own; texture
// paths are made relative to `folder` from the content folder `content`.
void writeGeneratedMaterials(const std::filesystem::path& content,
                             const std::filesystem::path& folder, int count);

// Writes `count` material instances of glossy-graph.mat into `folder` (i000.mat, ...), each
// with its own "Main Color" (docs/materials.md, "Material instances"): one graph, one
// shader, `count` materials.
void writeGeneratedInstances(const std::filesystem::path& content,
                             const std::filesystem::path& folder, int count);

// The content folder of the source tree (for default scene and effect paths).
std::string contentPath(const std::string& relative);
// An effect file, or the effect of a material (a graph material's generated effect, with
// `explain` set to say GLSL problems in terms of its nodes).
std::optional<Effect> loadEffectOrMaterial(const std::string& file,
                                           std::vector<Diagnostic>& problems,
                                           std::function<void(Diagnostic&)>& explain);
// A material instance (docs/materials.md, "Material instances"): its parents nearest first,
// each as its path in the project and what it is, and the file of the last one; nullopt for
// a file that names no "parent".
struct InstanceChain {
    std::string text;  // "instance of materials/silver.mat (graph)"
    std::string root;  // the file of the material at the end of the chain
    bool rootIsGraph = false;
};
std::optional<InstanceChain> instanceChain(const std::string& file);
// Prints problems to stderr; returns true when there was an error among them.
bool printProblems(const std::vector<Diagnostic>& problems);

}  // namespace loom::tools
