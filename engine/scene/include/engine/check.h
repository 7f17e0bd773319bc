#pragma once
// Validation of content files, as `loom check` runs it: effect files (parsed, and every
// variant's stages compiled with glslang), materials (and the effect and textures they
// name), glTF scenes (and every material and texture they reach).
//
//     for (const loom::Diagnostic& d : loom::checkFile("content/scenes/lights.gltf"))
//         std::cerr << d.format() << '\n';
#include <string>
#include <vector>

#include "engine/diagnostics.h"

namespace loom {

std::vector<Diagnostic> checkFile(const std::string& path);

}  // namespace loom
