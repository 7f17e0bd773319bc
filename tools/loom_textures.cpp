#include "commands.h"

namespace loom::tools {

Run addTextures(CLI::App& app) {
    auto* cmd = app.add_subcommand("textures", "Generate the content's procedural textures.");
    (void)cmd;
    return [] { return 2; };
}

}  // namespace loom::tools
