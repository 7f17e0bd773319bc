#pragma once
// The inspector's material picker (docs/editor.md): every `.mat` file of the project, with a
// search field, as Unity's object picker lists a project's materials.
#include <imgui.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <glm/vec2.hpp>

namespace loom::editor {

// The material files (.mat) below `root`, as paths relative to it ('/'-separated), sorted.
// Symlinks that lead out of the root are left out, as every reference is (docs/project.md).
std::vector<std::string> projectMaterials(const std::filesystem::path& root);

class MaterialPicker {
public:
    // Called when the picker opens: lists the project's materials afresh, search cleared.
    void open(const std::filesystem::path& root);
    // Draws the search field and the matching materials inside the current popup; returns
    // the one clicked (relative to the root), empty until then. Every item's centre goes into
    // `widgets` under its path, for scripts.
    std::string draw(std::map<std::string, glm::vec2>& widgets);
    const std::filesystem::path& root() const { return mRoot; }  // as given to open()

private:
    std::filesystem::path mRoot;
    std::vector<std::string> mMaterials;
    char mSearch[128] = {};
};

}  // namespace loom::editor
