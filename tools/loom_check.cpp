#include <engine/check.h>
#include <plugin/graph_materials.h>

#include <filesystem>

#include <iostream>

#include "commands.h"

namespace loom::tools {

Run addCheck(CLI::App& app) {
    auto* cmd = app.add_subcommand(
        "check", "Validate effect files (.shader, every variant compiled), materials (.mat), "
                 "glTF scenes (.gltf/.glb, with every material and texture they use) and "
                 "data-file nodes (.json); print every problem as file:line:col. References "
                 "stay inside the project root (docs/project.md).");
    auto files = std::make_shared<std::vector<std::string>>();
    cmd->add_option("files", *files, "files to check")->required();
    return [files] {
        int errors = 0, warnings = 0;
        for (const std::string& file : *files) {
            std::vector<Diagnostic> problems = std::filesystem::path(file).extension() == ".json"
                                                   ? plugin::checkNodeFile(file)
                                                   : checkFile(file);
            printProblems(problems);
            for (const Diagnostic& d : problems)
                ++(d.severity == Severity::Error ? errors : warnings);
        }
        std::cerr << files->size() << (files->size() == 1 ? " file" : " files") << " checked: "
                  << errors << " errors, " << warnings << " warnings\n";
        return errors ? 1 : 0;
    };
}

}  // namespace loom::tools
