// The inspector's material picker (editor_materials.h).
#include "editor_materials.h"

#include <algorithm>
#include <cctype>

#include "engine/project.h"

namespace loom::editor {

namespace fs = std::filesystem;

std::vector<std::string> projectMaterials(const fs::path& root) {
    std::vector<std::string> found;
    std::error_code ec;
    fs::recursive_directory_iterator it(root, fs::directory_options::skip_permission_denied, ec);
    for (; !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
        const fs::path& path = it->path();
        if (path.extension() != ".mat" || !it->is_regular_file(ec)) continue;
        if (!insideRoot(path, root)) continue;
        found.push_back(path.lexically_relative(root).generic_string());
    }
    std::sort(found.begin(), found.end());
    return found;
}

static std::string lowered(std::string text) {
    for (char& c : text) c = char(std::tolower(static_cast<unsigned char>(c)));
    return text;
}

void MaterialPicker::open(const fs::path& root) {
    mRoot = root;
    mMaterials = projectMaterials(root);
    mSearch[0] = '\0';
}

std::string MaterialPicker::draw(std::map<std::string, glm::vec2>& widgets) {
    if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
    ImGui::SetNextItemWidth(280.0f);
    ImGui::InputTextWithHint("##search", "search materials", mSearch, sizeof(mSearch));
    std::string search = lowered(mSearch);
    std::string chosen;
    int shown = 0;
    for (const std::string& material : mMaterials) {
        if (!search.empty() && lowered(material).find(search) == std::string::npos) continue;
        ++shown;
        if (ImGui::Selectable(material.c_str())) chosen = material;
        ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
        widgets[material] = {(a.x + b.x) * 0.5f, (a.y + b.y) * 0.5f};
    }
    if (shown == 0) ImGui::TextDisabled("no material matches");
    return chosen;
}

}  // namespace loom::editor
