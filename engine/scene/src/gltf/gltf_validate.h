#pragma once
// glTF validation in the Khronos glTF validator's classes (docs/gltf.md), for `loom check`
// and every load: what tinygltf skips without a word — values of the wrong JSON type, missing
// required properties, invalid enums, dangling indices — and what is wrong in the accessor
// data (NaN and infinity, min/max, normals and tangents of other than unit length). Each
// problem names where it is by JSON pointer, as the Khronos validator does:
//
//     /meshes/0/primitives/0/attributes/NORMAL: 3 of 3 normals are not unit length [gltf.non_unit]
#include <nlohmann/json_fwd.hpp>

#include <set>
#include <string>
#include <vector>

#include "engine/diagnostics.h"

namespace tinygltf {
class Model;
}

namespace loom {

// Appends the problems of `document` (the file's JSON; a .glb's JSON chunk). A document that
// is not a JSON object is left alone: the loader says why it cannot be read. `model` is
// tinygltf's reading of the same file, or nullptr if tinygltf refused it; with it the
// accessor data is checked too, and what the loader reports itself on the parts it reads is
// left to the loader, so nothing is told twice. Errors are what Loom would draw wrong or not
// at all; warnings what it tolerates or never reads (samplers, skins, animations, ...).
// Never throws. `lossy`: accessors whose data was decoded lossily (Draco): their min and max
// are not compared with the data.
void validateGltf(const std::string& path, const nlohmann::json& document,
                  const tinygltf::Model* model, std::vector<Diagnostic>& problems,
                  const std::set<int>& lossy = {});

// The extensions Loom reads, and so the ones a file may require (docs/gltf.md, "Extensions").
const std::set<std::string>& supportedGltfExtensions();

// Whether `document` requires an extension Loom does not read. Such a file is not handed to
// tinygltf at all (glTF 2.0 §3.12: a loader must refuse it): the validator's gltf.unsupported
// is its one error, with no parse error before it.
bool requiresUnsupportedExtension(const nlohmann::json& document);

}  // namespace loom
