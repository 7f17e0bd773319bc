#pragma once
// Material instances in the editor (docs/editor.md, "Material instances"): the inspector's
// section for an object drawn with one — its parents, each property inherited or overridden,
// Revert to Parent, Open Parent — and the asset browser's Create Material Instance. Edits
// are written to the instance's own file at once (never to a parent), read back by the asset
// cache with its instances, and each drag or revert is one scene undo step.
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "engine/material.h"
#include "engine/material_instance.h"

namespace loom::editor {

struct EditorState;

// What the inspector holds of the instances it shows: each file as last read (read again only
// when its material changed, not every frame), and an edit under way (one undo step once
// nothing is dragged).
struct InstanceEdit {
    struct Read {
        uint64_t revision = 0;  // the material's when `file` was read
        std::optional<InstanceFile> file;
    };
    std::map<std::string, Read> files;  // by the instance's file (the asset cache's key)
    std::string path;                   // the instance being drawn
    std::string pendingPath;            // the instance of the edit under way
    std::string pendingStep;    // a property being dragged ("Set Main Color"), empty for none
    std::string pendingBefore;  // the file's text before the drag
};

// The inspector's part for a renderer drawn with `material`, when it is an instance.
void drawInstanceInspector(EditorState& s, const std::shared_ptr<Material>& material);

// Open Parent: the parent's file selected in the asset browser, and opened by the plugin that
// takes it (a graph in the graph panel).
void openParent(EditorState& s, const std::string& parent);

// Writes a new instance of the material file `parent` beside it, named after it
// ("silver-instance.mat", then "silver-instance-2.mat"); returns its path, empty (with a
// message) when it cannot.
std::filesystem::path createInstanceOf(EditorState& s, const std::filesystem::path& parent);

}  // namespace loom::editor
