// Saving graph materials: the open one after every edit (atomically, through
// sg::saveMaterialFile; at most every 100 ms while a value is dragged), noticing that someone
// else wrote it, and a new one from the template. Takes the session and the editor's context;
// gives files on disk, and their problems in the log.
#include <cctype>

#include <shadergraph/material_file.h>

#include "graph_plugin_internal.h"
#include "plugin/graph_materials.h"

namespace loom::plugin {
namespace fs = std::filesystem;

namespace {

constexpr std::chrono::milliseconds kSaveInterval{100};
constexpr std::chrono::milliseconds kFileCheckInterval{250};  // the asset cache's polling

bool saveAsset(EditorContext& e, const fs::path& file, const sg::MaterialAsset& asset) {
    sg::Diagnostics problems;
    if (sg::saveMaterialFile(file, asset, problems)) return true;
    for (const auto& p : problems) e.log.push_back(toEngineDiagnostic(p, file.string()));
    return false;
}

// The template: a published color into Blinn-Phong into the Output.
sg::Document templateDocument(const sg::NodeLibrary& library) {
    sg::Document doc;
    auto add = [&](const char* type, sg::Vec2 at) {
        return sg::apply(doc, library, sg::makeAddNode(library, type, sg::kNoNode, at))
            .created.front();
    };
    sg::NodeId color = add("Color", {0, 0}), blinn = add("Blinn-Phong", {240, 0}),
               output = add("Output", {480, 0});
    sg::apply(doc, library, sg::op::Connect{{color, "Out"}, {blinn, "Diffuse"}});
    sg::apply(doc, library, sg::op::Connect{{blinn, "Color"}, {output, "Color"}});
    sg::apply(doc, library, sg::op::SetValue{{color, "Color"}, std::vector<double>{0.8, 0.8, 0.8}});
    sg::apply(doc, library, sg::op::Publish{{color, "Color"}, "Main Color", std::nullopt});
    return doc;
}

// "steel-wall.mat" in `folder` for "Steel Wall" (then "steel-wall-2.mat", ...).
fs::path freeMaterialPath(const fs::path& folder, const std::string& nodeName) {
    std::string base;
    for (char c : nodeName) {
        auto u = static_cast<unsigned char>(c);
        base += std::isalnum(u) ? static_cast<char>(std::tolower(u)) : '-';
    }
    if (base.empty()) base = "graph";
    fs::path file = folder / (base + ".mat");
    for (int n = 2; fs::exists(file); ++n)
        file = folder / (base + "-" + std::to_string(n) + ".mat");
    return file;
}

// "materials/steel-wall.mat" for "Steel Wall" (then "steel-wall-2.mat", ...): in the
// materials folder beside the scene's folder, or else the scene's folder.
fs::path newMaterialPath(const fs::path& sceneFile, const std::string& nodeName) {
    fs::path folder = sceneFile.parent_path();
    if (fs::is_directory(folder.parent_path() / "materials"))
        folder = folder.parent_path() / "materials";
    return freeMaterialPath(folder, nodeName);
}

}  // namespace

// [SECTION] The open graph material
void MaterialFile::save(EditorContext& e, GraphSession& session) {
    if (!saveAsset(e, session.file(), session.asset())) return;
    session.markSaved();
    mLastSave = std::chrono::steady_clock::now();
    std::error_code ec;
    mStamp = fs::last_write_time(session.file(), ec);
    e.assets.wrote(session.file().string());  // already in memory: no reload of our own write
}

void MaterialFile::saveIfDue(EditorContext& e, GraphSession& session) {
    if (std::chrono::steady_clock::now() - mLastSave >= kSaveInterval) save(e, session);
}

bool MaterialFile::changedOnDisk(const fs::path& path) {
    auto now = std::chrono::steady_clock::now();
    if (now - mLastCheck < kFileCheckInterval) return false;
    mLastCheck = now;
    std::error_code ec;
    return fs::last_write_time(path, ec) != mStamp && !ec;
}

// [SECTION] A new one
fs::path writeTemplateMaterial(EditorContext& e, NodeId node) {
    fs::path scene = fs::path(e.scene.path).parent_path();
    sg::MaterialAsset asset;
    asset.document = templateDocument(libraryFor(scene));
    fs::path file = newMaterialPath(e.scene.path, e.scene.node(node).name);
    return saveAsset(e, file, asset) ? file : fs::path();
}

fs::path writeTemplateMaterialIn(EditorContext& e, const fs::path& folder) {
    sg::MaterialAsset asset;
    asset.document = templateDocument(libraryFor(folder));
    fs::path file = freeMaterialPath(folder, "New Graph Material");
    return saveAsset(e, file, asset) ? file : fs::path();
}

}  // namespace loom::plugin
