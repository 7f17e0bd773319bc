// loom: the engine's command-line program. `loom --help`, `loom <command> --help`.
#include <filesystem>
#include <iostream>

#include <engine/assets.h>
#include <engine/content_file.h>
#include <engine/limits.h>
#include <engine/project.h>
#include <engine/startup.h>
#include <plugin/graph_materials.h>
#include <plugin/graph_plugin.h>
#include <nlohmann/json.hpp>

#include "commands.h"

namespace loom::tools {

std::string contentPath(const std::string& relative) {
    return std::string(LOOM_SOURCE_DIR) + "/content/" + relative;
}

std::optional<Effect> loadEffectOrMaterial(const std::string& file,
                                           std::vector<Diagnostic>& problems,
                                           std::function<void(Diagnostic&)>& explain) {
    if (!checkOpenedFile(file, problems)) return std::nullopt;
    if (std::filesystem::path(file).extension() != ".mat") return loadEffectFile(file, problems);
    AssetCache assets;
    std::shared_ptr<Material> material = assets.material(file);
    problems = assets.problems();
    if (!material->effect || !material->effect->effect) return std::nullopt;
    explain = material->effect->explain;
    return material->effect->effect;
}

std::optional<InstanceChain> instanceChain(const std::string& file) {
    namespace fs = std::filesystem;
    // Only a material with a "parent" is read again (a graph is not compiled twice).
    std::vector<Diagnostic> ignored;
    if (fs::path(file).extension() != ".mat" || !checkOpenedFile(file, ignored))
        return std::nullopt;
    std::optional<std::string> text =
        readContentFile(file, limits::kTextFileBytes, "material file", ignored);
    nlohmann::json root = text ? nlohmann::json::parse(*text, nullptr, false) : nlohmann::json();
    if (!root.is_object() || !root.contains("parent")) return std::nullopt;
    AssetCache assets;
    std::shared_ptr<Material> material = assets.material(file);
    InstanceChain chain;
    chain.text = "instance";
    std::vector<std::shared_ptr<Material>> parents = assets.parentChain(*material);
    for (const std::shared_ptr<Material>& parent : parents) {
        std::string kind = "instance";
        if (parent->parent.empty() && parent->effect) {
            size_t hash = parent->effect->path.rfind('#');
            kind = hash != std::string::npos ? parent->effect->path.substr(hash + 1)
                                             : "effect " + pathInProject(parent->effect->path);
        }
        chain.text += " of " + pathInProject(parent->path) + " (" + kind + ")";
        chain.root = parent->path;
        chain.rootIsGraph = parent->parent.empty() && kind == "graph";
    }
    if (parents.empty() || !parents.back()->parent.empty())
        chain.text += " of a parent that did not load";
    return chain;
}

bool printProblems(const std::vector<Diagnostic>& problems) {
    for (const Diagnostic& d : problems) std::cerr << d.format() << '\n';
    return hasErrors(problems);
}

}  // namespace loom::tools

int main(int argc, char** argv) {
    using namespace loom::tools;
    loom::startup::mark("main");
    // Graph materials load wherever a material does (render, check, variants, play, edit).
    loom::plugin::registerGraphMaterials();
    loom::plugin::registerGraphEditor();  // the graph editor panel in `loom edit`
    CLI::App app{
        "loom: a forward-rendering engine with keyword variants and a shader graph.\n"
        "Exit status: 0 success, 1 a failed check or bad input, 2 bad usage."};
    app.require_subcommand(1);
    app.fallthrough();  // --root may follow the command
    std::string root;
    app.add_option("--root", root,
                   "The project root every file reference must stay inside (default: the folder "
                   "holding loom.project above each file; docs/project.md)")
        ->check(CLI::ExistingDirectory);
    std::vector<std::pair<CLI::App*, Run>> commands;
    auto add = [&](Run (*make)(CLI::App&)) {
        size_t before = app.get_subcommands({}).size();
        Run run = make(app);
        commands.emplace_back(app.get_subcommands({})[before], std::move(run));
    };
    add(addEdit);
    add(addRender);
    add(addVariants);
    add(addCheck);
    add(addBench);
    add(addPlay);
    add(addShadowcheck);
    add(addTextures);
    add(addCompile);
    add(addPreview);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        int code = app.exit(e);
        return code == 0 ? 0 : 2;
    }
    loom::setProjectRoot(root);
    for (auto& [command, run] : commands)
        if (command->parsed()) return run();
    return 2;
}
