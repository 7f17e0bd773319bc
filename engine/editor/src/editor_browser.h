#pragma once
// The asset browser (docs/editor.md), as Unity's Project window and Godot's FileSystem dock:
// the project's folders on the left; the files of the one chosen on the right, materials and
// textures as thumbnails (thumbnails.h), effects, scenes and node files as named tiles; a
// search field over the whole project. A material drags onto an object in the scene view or
// a hierarchy row; a double-click opens it in the plugin that takes it (the graph); the
// context menu creates (a plugin's kinds, a folder), duplicates, renames and deletes —
// refused while anything refers to the file, naming who.
#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "thumbnails.h"

namespace loom::editor {

// What refers to a file: nodes of the open scene (by name), other files of the project.
struct Referrers {
    std::vector<std::string> nodes;  // of the open scene
    std::vector<std::string> files;  // relative to the root
    bool any() const { return !nodes.empty() || !files.empty(); }
    std::string describe(const std::string& scene) const;  // "Pedestal in scenes/a.gltf; b.mat"
};

// The files of the project (relative to `root`, '/'-separated) whose text names `file`
// (relative to the referring file's folder, as every reference is), but for `except`.
std::vector<std::string> filesReferring(const std::filesystem::path& root,
                                        const std::filesystem::path& file,
                                        const std::filesystem::path& except);

// `text`, of a file in `folder`, with every quoted string that names `from` (as filesReferring
// reads them) naming `to` instead, relative to `folder` with '/' (how references are written).
std::string withReferenceMoved(const std::string& text, const std::filesystem::path& folder,
                               const std::filesystem::path& from, const std::filesystem::path& to);

// `text`, of a file moved from the folder `from` to the folder `to`, with each quoted string
// that named a file of the project relative to `from` naming it relative to `to`: the moved
// file's own references (a material's textures, a scene's buffers) still lead where they did.
std::string withOwnReferencesMoved(const std::string& text, const std::filesystem::path& from,
                                   const std::filesystem::path& to,
                                   const std::filesystem::path& root);

// `text`, of a file that was in the folder `from` and is now in `to` (the same folder for one
// that stays), when the folder `treeFrom` moved to `treeTo`: each quoted string that named a file
// of the project names it relative to `to`, where it is now (under `treeTo` when it was under
// `treeFrom`). The references of the files in a moved folder, and those into it.
std::string withTreeMoved(const std::string& text, const std::filesystem::path& from,
                          const std::filesystem::path& to, const std::filesystem::path& treeFrom,
                          const std::filesystem::path& treeTo, const std::filesystem::path& root);

// Whether a file of this name may name other files (and so is read for references): effect,
// material, scene and data files.
bool mayHoldReferences(const std::filesystem::path& file);

// A project file's name as the browser shows it: relative to `root`, '/'-separated.
std::string itemPath(const std::filesystem::path& path, const std::filesystem::path& root);
std::string folderOf(const std::string& item);  // "materials" for "materials/silver.mat"
std::string nameOf(const std::string& item);    // "silver.mat"
bool isScene(const std::string& item);          // .gltf, .glb
// A text file's contents (at most 16 MiB), nullopt when it cannot be read.
std::optional<std::string> readText(const std::filesystem::path& file);

// The first free name for a copy of `file` in its folder: "silver-2.mat", "silver-3.mat".
std::filesystem::path copyName(const std::filesystem::path& file);

// The project's files as the browser lists them: folders, and files of one folder.
struct ProjectListing {
    std::vector<std::string> folders;  // every folder below the root, sorted
    std::vector<std::string> files;    // every listed file below the root, sorted
    std::chrono::steady_clock::time_point made{};
};
ProjectListing listProject(const std::filesystem::path& root);

struct BrowserState {
    std::filesystem::path root;  // the project's
    std::string folder;          // shown, relative to the root
    char search[128] = {};
    std::string selected;  // an item, relative to the root
    ProjectListing listing;
    std::unique_ptr<Thumbnails> thumbnails;  // made when the first thumbnail is wanted
    bool wantThumbnails = false;
    // The item being renamed (its text field's contents), the one asked to be deleted.
    std::string renaming, confirmDelete;
    char renameText[256] = {};
    bool startRename = false;
};

}  // namespace loom::editor
