// `loom check FILE... [--json]`: every problem of each file, as `file:line:col: ...` lines on
// standard error, or as one JSON object on standard output; exit 1 when any file has an error.
#include <engine/check.h>
#include <plugin/graph_materials.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <iostream>

#include "commands.h"

namespace loom::tools {
namespace {

std::vector<Diagnostic> checkAnyFile(const std::string& file) {
    if (std::filesystem::path(file).extension() == ".json") return plugin::checkNodeFile(file);
    return checkFile(file);
}

// One problem; "origin" only when another library found it (a graph material's node).
nlohmann::json toJson(const Diagnostic& d) {
    nlohmann::json out = {{"file", d.where.file},
                          {"line", d.where.line},
                          {"column", d.where.column},
                          {"severity", std::string(severityName(d.severity))},
                          {"code", std::string(codeName(d.code))},
                          {"message", d.message}};
    if (!d.sourceLine.empty()) out["source_line"] = d.sourceLine;
    if (!d.origin.empty())
        out["origin"] = {{"code", d.origin.code},
                         {"node", d.origin.node},
                         {"node_title", d.origin.nodeTitle},
                         {"slot", d.origin.slot}};
    return out;
}

nlohmann::json toJson(const std::string& file, const std::vector<Diagnostic>& problems) {
    nlohmann::json list = nlohmann::json::array();
    for (const Diagnostic& d : problems) list.push_back(toJson(d));
    return {{"file", file}, {"problems", list}};
}

}  // namespace

Run addCheck(CLI::App& app) {
    auto* cmd = app.add_subcommand(
        "check",
        "Validate effect files (.shader, every variant compiled), materials (.mat), "
        "glTF scenes (.gltf/.glb, with every material and texture they use) and "
        "data-file nodes (.json); print every problem as file:line:col. References "
        "stay inside the project root (docs/project.md).");
    auto files = std::make_shared<std::vector<std::string>>();
    auto json = std::make_shared<bool>(false);
    cmd->add_option("files", *files, "files to check")->required();
    cmd->add_flag(
        "--json", *json,
        "one JSON object on standard output: {files: [{file, instance?, problems: [{file, "
        "line, column, severity, code, message, source_line?, origin?: {code, node, "
        "node_title, slot}}]}], errors, warnings}; origin is the shader graph's own "
        "code and node for a graph material's problem, instance what a material "
        "instance is an instance of");
    return [files, json] {
        int errors = 0, warnings = 0;
        nlohmann::json checked = nlohmann::json::array();
        for (const std::string& file : *files) {
            std::vector<Diagnostic> problems = checkAnyFile(file);
            // An instance's effect is its parent's: the variants checked are the parent's.
            std::optional<InstanceChain> instance = instanceChain(file);
            std::string note = instance ? instance->text + "; it compiles nothing of its own" : "";
            if (*json) {
                checked.push_back(toJson(file, problems));
                if (instance) checked.back()["instance"] = note;
            } else {
                printProblems(problems);
                if (instance) std::cerr << file << ": " << note << '\n';
            }
            for (const Diagnostic& d : problems)
                ++(d.severity == Severity::Error ? errors : warnings);
        }
        if (*json)
            std::cout << nlohmann::json{{"files", checked},
                                        {"errors", errors},
                                        {"warnings", warnings}}
                             .dump()
                      << '\n';
        std::cerr << files->size() << (files->size() == 1 ? " file" : " files")
                  << " checked: " << errors << " errors, " << warnings << " warnings\n";
        return errors ? 1 : 0;
    };
}

}  // namespace loom::tools
