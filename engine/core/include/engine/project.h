#pragma once
// The project's boundary, as Godot's `res://` and Unity's `Assets/` (docs/project.md): every
// reference from one file to another — scene -> material -> effect -> #include -> texture,
// glTF buffers and images, graph texture paths, the project's node files — must resolve
// inside the project root after following symlinks. An absolute path, a path that climbs
// out of the root, or a symlink that leads out of it is refused, and the target is never
// opened: a level downloaded from the internet cannot read the user's other files.
//
// The root is the folder holding a `loom.project` file, found upward from the file that
// refers; without one, the referring file's own folder. `loom --root DIR` (setProjectRoot)
// overrides it for a whole process.
//
//     loom::ResolvedReference r = loom::resolveReference("../textures/brick.png", "m/wall.mat");
//     if (r.refused) report(*r.refused, r.why);   // path.outside_project, path.absolute
//     else open(r.path);
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/diagnostics.h"

namespace loom {

// The file that marks a project's root folder. Its contents are not read yet.
inline constexpr std::string_view kProjectMarker = "loom.project";

// Every file's root from now on (`--root DIR`); an empty path goes back to finding each
// file's root from its marker. Call it before loading, from the thread that starts the rest.
void setProjectRoot(const std::filesystem::path& root);

// The project root that `file`'s references must stay in: the one set with setProjectRoot,
// else the nearest folder at or above `file`'s folder holding loom.project, else `file`'s
// folder. Absolute, with symlinks resolved.
std::filesystem::path projectRootOf(const std::filesystem::path& file);

// Whether `path` lies inside `root` once symlinks are followed (`root` as projectRootOf gives).
bool insideRoot(const std::filesystem::path& path, const std::filesystem::path& root);

// How the editor names a file to the user: its path from its project root with forward slashes
// ("materials/silver.mat"), or only its file name when it lies outside its root.
std::string pathInProject(const std::filesystem::path& file);

struct ResolvedReference {
    std::string path;  // referrer's folder / target, lexically normal; empty when refused
    std::optional<DiagnosticCode> refused;  // PathAbsolute or PathOutsideProject
    std::string why;  // names the reference and the root, never the target's bytes
};

// Resolves `target` as written in `referrer` (relative to the referrer's folder) against
// the referrer's project root.
ResolvedReference resolveReference(std::string_view target, const std::filesystem::path& referrer);

// The same for a file the user opened (a command's argument, the editor's scene): a symlink
// inside the project that leads out of it is refused. Appends a diagnostic when refused.
bool checkOpenedFile(const std::string& path, std::vector<Diagnostic>& problems);

// Where the first `"text"` (a JSON string) is in `document`: 1-based line and column of the
// text inside the quotes; {0, 0} when not found.
struct TextSpot {
    int line = 0, column = 0;
};
TextSpot findString(std::string_view document, std::string_view text);

}  // namespace loom
