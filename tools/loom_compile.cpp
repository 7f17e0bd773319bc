// `loom compile MATERIAL.mat -o OUT.shader`: a graph material's generated effect file.
#include <fstream>
#include <iostream>

#include <plugin/graph_materials.h>

#include "commands.h"

namespace loom::tools {

Run addCompile(CLI::App& app) {
    struct Options {
        std::string file, out, placement = "exact";
        int preview = 0;
        bool sourceMap = false;
    };
    auto o = std::make_shared<Options>();
    auto* cmd = app.add_subcommand(
        "compile",
        "Compile a graph material (.mat with a \"graph\") to an effect file: the .shader text "
        "the engine draws it with. Prints every problem with the node it is on.");
    cmd->add_option("material", o->file, "graph material (.mat)")
        ->required()
        ->check(CLI::ExistingFile);
    cmd->add_option("-o,--output", o->out, "the effect file to write (default: standard output)");
    cmd->add_option("--placement", o->placement,
                    "stage placement: exact (vertex only where interpolation is exact) or thesis "
                    "(vertex unless it reads a fragment value)")
        ->check(CLI::IsMember({"exact", "thesis"}));
    cmd->add_option("--preview", o->preview, "compile this node's subgraph instead (its preview)");
    cmd->add_flag("--source-map", o->sourceMap,
                  "print 'line node' pairs of the source map to standard error");
    // The parent as the user would type it: from the current folder when it lies below it.
    auto asTyped = [](const std::string& file) {
        std::error_code ec;
        std::filesystem::path here = std::filesystem::current_path(ec);
        std::filesystem::path relative = std::filesystem::path(file).lexically_relative(here);
        bool below = !ec && !relative.empty() && *relative.begin() != "..";
        return below ? relative.generic_string() : file;
    };
    return [o, asTyped] {
        // An instance has no graph: its effect, and so its compile, is the parent's.
        if (std::optional<InstanceChain> instance = instanceChain(o->file)) {
            std::cerr << o->file << ": error: an " << instance->text
                      << " compiles nothing of its own; "
                      << (instance->rootIsGraph
                              ? "compile its parent: loom compile " + asTyped(instance->root)
                              : std::string("its parent has no graph to compile"))
                      << '\n';
            return 1;
        }
        sg::Diagnostics problems;
        sg::CompilerOptions options;
        options.placement = o->placement == "thesis" ? sg::Placement::Thesis : sg::Placement::Exact;
        options.preview = o->preview;
        plugin::GraphMaterial material = plugin::compileMaterialFile(o->file, problems, options);
        for (const auto& p : problems) std::cerr << o->file << ": " << p.format() << '\n';
        if (!material.effect.ok()) return 1;
        if (o->sourceMap) {
            const auto& lines = material.effect.sourceMap.lines;
            for (size_t i = 0; i < lines.size(); ++i)
                if (lines[i] != sg::kNoNode) std::cerr << i + 1 << ' ' << lines[i] << '\n';
        }
        if (o->out.empty()) {
            std::cout << material.effect.text;
            return 0;
        }
        std::ofstream out(o->out, std::ios::binary);
        out << material.effect.text;
        if (!out) {
            std::cerr << o->out << ": cannot write\n";
            return 1;
        }
        return 0;
    };
}

}  // namespace loom::tools
