#pragma once
// Reading a content file whole, within a size limit, and checking JSON nesting before a
// parser sees it: the first steps of every loader (docs/project.md, "Limits").
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/diagnostics.h"

namespace loom {

// The whole file, or nullopt with file.not_found, file.unreadable or limit.file_size
// appended (`what` names the kind of file: "effect file").
std::optional<std::string> readContentFile(const std::filesystem::path& path, size_t maxBytes,
                                           std::string_view what,
                                           std::vector<Diagnostic>& problems);

// Writes `text` beside `path` (a name unique to this process and call), then renames it over
// `path`: a reader never sees half a file, a crash leaves the old one. False when it cannot.
bool writeFileAtomically(const std::filesystem::path& path, std::string_view text);

// The 1-based line and column of the first place where `text` (JSON) nests arrays and
// objects deeper than `maxDepth`, or nullopt. Strings are skipped, escapes and all.
struct TextPosition {
    int line = 1, column = 1;
};
std::optional<TextPosition> jsonTooDeep(std::string_view text, int maxDepth);

}  // namespace loom
