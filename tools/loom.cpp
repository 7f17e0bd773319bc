// loom: the engine's command-line program. `loom --help`, `loom <command> --help`.
#include <iostream>

#include "commands.h"

namespace loom::tools {

std::string contentPath(const std::string& relative) {
    return std::string(LOOM_SOURCE_DIR) + "/content/" + relative;
}

bool printProblems(const std::vector<Diagnostic>& problems) {
    for (const Diagnostic& d : problems) std::cerr << d.format() << '\n';
    return hasErrors(problems);
}

}  // namespace loom::tools

int main(int argc, char** argv) {
    using namespace loom::tools;
    CLI::App app{"loom: a forward-rendering engine with keyword variants and a shader graph.\n"
                 "Exit status: 0 success, 1 a failed check or bad input, 2 bad usage."};
    app.require_subcommand(1);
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
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        int code = app.exit(e);
        return code == 0 ? 0 : 2;
    }
    for (auto& [command, run] : commands)
        if (command->parsed()) return run();
    return 2;
}
