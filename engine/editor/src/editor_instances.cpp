// Material instances in the inspector and the asset browser (editor_instances.h). Takes the
// editor's state and the instance's file; gives the file rewritten, the asset cache told, and
// undo steps.
#include "editor_instances.h"

#include <imgui.h>

#include <algorithm>

#include "editor_internal.h"
#include "engine/content_file.h"
#include "engine/limits.h"
#include "engine/project.h"

namespace loom::editor {
namespace fs = std::filesystem;
namespace {

using Json = InstanceFile::Json;

const ImVec4 kOverridden(0.35f, 0.65f, 1.0f, 1.0f);  // Unity marks overrides with a blue bar

// The instance's file as last read, read again when its material changed since.
InstanceFile* fileOf(EditorState& s, const Material& material) {
    s.instance.path = material.path;
    InstanceEdit::Read& read = s.instance.files[material.path];
    if (read.file && read.revision == material.revision) return &*read.file;
    read.revision = material.revision;
    std::vector<Diagnostic> unread;  // the asset cache reports the file's problems
    std::optional<std::string> text =
        readContentFile(material.path, limits::kTextFileBytes, "material file", unread);
    read.file = text ? InstanceFile::parse(*text) : std::nullopt;
    return read.file ? &*read.file : nullptr;
}

// Writes `text` as the instance's file; the cache reads it, and its own instances, now.
void writeInstance(EditorState& s, const std::string& path, const std::string& text) {
    if (!writeFileAtomically(path, text)) {
        s.context->message("could not write " + projectName(s, path) + ": the edit is not saved");
        return;
    }
    s.assets.reloadNow(path);
}

// The edit of `path` from `before` to `after` as one undo step (none while playing: Play
// changes no scene, and an asset edit made then stays, as the graph's do).
void recordInstanceStep(EditorState& s, const std::string& path, const std::string& what,
                        const std::string& before, const std::string& after) {
    if (s.context->playing || before == after) return;
    recordStep(s, s.stepName);  // a scene change not recorded yet is a step of its own
    s.history->recordOutside(
        *s.scene, what, [&s, path, before] { writeInstance(s, path, before); },
        [&s, path, after] { writeInstance(s, path, after); });
}

// A drag of one property is one step: it ends when nothing is dragged any more, or when
// another property starts changing.
void endPendingStep(EditorState& s) {
    InstanceEdit& e = s.instance;
    if (e.pendingStep.empty()) return;
    auto read = e.files.find(e.pendingPath);
    bool known = read != e.files.end() && read->second.file;
    std::string after = known ? read->second.file->text() : e.pendingBefore;
    recordInstanceStep(s, e.pendingPath, e.pendingStep, e.pendingBefore, after);
    e.pendingStep.clear();
}

void change(EditorState& s, InstanceFile& file, const Property& p, Json value, bool byDisplay) {
    InstanceEdit& e = s.instance;
    std::string what = "Set " + (p.displayName.empty() ? p.name : p.displayName);
    if (e.pendingStep != what || e.pendingPath != e.path) {
        endPendingStep(s);
        e.pendingPath = e.path;
        e.pendingStep = what;
        e.pendingBefore = file.text();
    }
    file.setOverride(p, std::move(value), byDisplay);
    writeInstance(s, e.path, file.text());
}

void revert(EditorState& s, InstanceFile& file, const Property& p) {
    endPendingStep(s);
    std::string before = file.text();
    if (!file.revert(p)) return;
    std::string path = s.instance.path, after = file.text();
    writeInstance(s, path, after);
    recordInstanceStep(s, path, "Revert " + (p.displayName.empty() ? p.name : p.displayName),
                       before, after);
}

// What `p` draws with in `m`: its value, else the effect's default.
glm::vec4 numbersOf(const Material& m, const Property& p) {
    auto it = m.values.find(p.name);
    if (it == m.values.end()) return p.value;
    if (const float* f = std::get_if<float>(&it->second)) return glm::vec4(*f, 0.0f, 0.0f, 0.0f);
    if (const glm::vec4* v = std::get_if<glm::vec4>(&it->second)) return *v;
    return p.value;
}

std::string textureName(EditorState& s, const Material& m, const Property& p) {
    auto it = m.values.find(p.name);
    const auto* texture =
        it == m.values.end() ? nullptr : std::get_if<std::shared_ptr<Texture>>(&it->second);
    if (!texture || !*texture || (*texture)->path.empty()) return "(" + p.texture + ")";
    return projectName(s, (*texture)->path);
}

// A texture file dropped from the asset browser onto the property: its path relative to the
// instance, linear where the parent reads it so (normal maps).
std::optional<Json> droppedTexture(const Material& m, const Property& p) {
    if (!ImGui::BeginDragDropTarget()) return std::nullopt;
    std::optional<Json> value;
    if (const ImGuiPayload* payload = ImGui::AcceptDragDropPayload(kTexturePayload)) {
        fs::path file(static_cast<const char*>(payload->Data));
        std::string relative =
            file.lexically_relative(fs::path(m.path).parent_path()).generic_string();
        auto it = m.values.find(p.name);
        const auto* old =
            it == m.values.end() ? nullptr : std::get_if<std::shared_ptr<Texture>>(&it->second);
        bool linear = old && *old ? (*old)->colorSpace == ColorSpace::Linear : p.texture == "bump";
        value = linear ? Json{{"path", relative}, {"linear", true}} : Json(relative);
    }
    ImGui::EndDragDropTarget();
    return value;
}

// One property's widget; the new value, as the file writes it, when the user changed it.
std::optional<Json> drawValue(EditorState& s, const Material& m, const Property& p) {
    glm::vec4 v = numbersOf(m, p);
    std::string label = (p.displayName.empty() ? p.name : p.displayName) + "##" + p.name;
    switch (p.type) {
        case PropertyType::Float:
            if (ImGui::DragFloat(label.c_str(), &v.x, 0.01f)) return jsonNumber(v.x);
            break;
        case PropertyType::Range:
            if (ImGui::SliderFloat(label.c_str(), &v.x, p.rangeMin, p.rangeMax))
                return jsonNumber(v.x);
            break;
        case PropertyType::Color:
            if (v.w == 1.0f && ImGui::ColorEdit3(label.c_str(), &v.x))
                return numberArray({v.x, v.y, v.z});
            if (v.w != 1.0f && ImGui::ColorEdit4(label.c_str(), &v.x))
                return numberArray({v.x, v.y, v.z, v.w});
            break;
        case PropertyType::Vector:
            if (ImGui::DragFloat4(label.c_str(), &v.x, 0.01f))
                return numberArray({v.x, v.y, v.z, v.w});
            break;
        case PropertyType::Texture2D:
        case PropertyType::Cube:
            ImGui::LabelText(label.c_str(), "%s", textureName(s, m, p).c_str());
            if (p.type == PropertyType::Texture2D) return droppedTexture(m, p);
            break;
    }
    return std::nullopt;
}

// The keywords a material may switch: every `multi_compile` keyword of the effect's passes but
// the light types, which the engine picks per light (docs/keywords.md), and `_`.
std::vector<std::string> switchableKeywords(const Effect& effect) {
    std::vector<std::string> keywords;
    for (const SubShader& sub : effect.subShaders)
        for (const Pass& pass : sub.passes)
            for (const KeywordSet& set : pass.keywordSets)
                for (const std::string& k : set.keywords) {
                    bool light = k == "POINT" || k == "SPOT" || k == "DIRECTIONAL";
                    if (k != "_" && !light &&
                        std::find(keywords.begin(), keywords.end(), k) == keywords.end())
                        keywords.push_back(k);
                }
    return keywords;
}

// Each keyword as the instance sets it: inherited (what the parent switches, if anything),
// on or off; a choice is written at once, one undo step.
void drawKeywords(EditorState& s, InstanceFile& file, const Material& m, const Effect& effect) {
    std::vector<std::string> keywords = switchableKeywords(effect);
    if (keywords.empty()) return;
    ImGui::TextDisabled("Keywords");
    for (const std::string& k : keywords) {
        std::optional<bool> own = file.keyword(k);
        auto drawn = m.keywords.find(k);
        std::string inherited = "inherit";
        if (!own && drawn != m.keywords.end()) inherited += drawn->second ? " (on)" : " (off)";
        const char* shown = !own ? inherited.c_str() : *own ? "on" : "off";
        ImGui::PushID(k.c_str());
        if (ImGui::BeginCombo(k.c_str(), shown)) {
            const char* choices[] = {"inherit", "on", "off"};
            for (int i = 0; i < 3; ++i) {
                bool chosen = ImGui::Selectable(i == 0 ? inherited.c_str() : choices[i]);
                if (!remembered(s, ("keyword:" + k + ":" + choices[i]).c_str(), chosen)) continue;
                std::string before = file.text();
                if (i == 0)
                    file.clearKeyword(k);
                else
                    file.setKeyword(k, i == 1);
                std::string path = s.instance.path, after = file.text();
                endPendingStep(s);
                writeInstance(s, path, after);
                recordInstanceStep(s, path, "Keyword " + k, before, after);
            }
            ImGui::EndCombo();
        }
        remembered(s, ("keyword:" + k).c_str(), false);
        ImGui::PopID();
    }
}

// The parent's name, and its own parents', with a button that opens the nearest.
void drawParents(EditorState& s, const Material& material) {
    std::vector<std::shared_ptr<Material>> chain = s.assets.parentChain(material);
    std::string names;
    for (const auto& parent : chain)
        names += (names.empty() ? "" : " < ") + projectName(s, parent->path);
    if (chain.empty()) names = projectName(s, material.parent) + " (not loaded)";
    ImGui::TextWrapped("Instance of %s", names.c_str());
    if (!remembered(s, "Open Parent", ImGui::SmallButton("Open Parent"))) return;
    std::string parent = material.parent;
    s.afterUi.push_back([&s, parent] { openParent(s, parent); });
}

}  // namespace

void openParent(EditorState& s, const std::string& parent) {
    BrowserState& b = s.browser;
    std::string item = fs::path(parent).lexically_relative(b.root).generic_string();
    b.selected = item;  // shown in the asset browser, as Unity pings it in the Project window
    b.folder = fs::path(item).parent_path().generic_string();
    b.search[0] = '\0';
    for (auto& p : s.plugins)
        if (p->openAsset(*s.context, parent)) return;  // a graph opens in its panel
    s.context->message("selected " + item + " in the asset browser");
}

void drawInstanceInspector(EditorState& s, const std::shared_ptr<Material>& material) {
    if (!material || material->parent.empty()) return;
    ImGui::PushID("instance");
    drawParents(s, *material);
    InstanceFile* file = fileOf(s, *material);
    const Effect* effect =
        material->effect && material->effect->effect ? &*material->effect->effect : nullptr;
    if (!file || !effect) {
        ImGui::TextDisabled("not editable until it loads (see Problems)");
        ImGui::PopID();
        return;
    }
    // A graph's instances name its properties as the graph publishes them ("Main Color").
    bool byDisplayName = !material->effect->text.empty();
    for (const Property& p : effect->properties) {
        ImGui::PushID(p.name.c_str());
        bool overridden = file->overrideOf(p) != nullptr;
        ImVec2 at = ImGui::GetCursorScreenPos();
        std::optional<Json> value = drawValue(s, *material, p);
        std::string label = p.displayName.empty() ? p.name : p.displayName;
        remembered(s, ("instance:" + label).c_str(), false);
        if (overridden) {
            ImVec2 end = ImGui::GetItemRectMax();
            ImGui::GetWindowDrawList()->AddRectFilled(ImVec2(at.x - 5.0f, at.y),
                                                      ImVec2(at.x - 2.0f, end.y),
                                                      ImGui::GetColorU32(kOverridden));
        }
        if (ImGui::IsItemHovered())
            ImGui::SetTooltip(overridden ? "%s: overridden (right-click: Revert to Parent)"
                                         : "%s: inherited from the parent",
                              label.c_str());
        if (ImGui::BeginPopupContextItem("property")) {
            ImGui::BeginDisabled(!overridden);
            if (remembered(s, "Revert to Parent", ImGui::MenuItem("Revert to Parent")))
                revert(s, *file, p);
            ImGui::EndDisabled();
            ImGui::EndPopup();
        }
        if (value) change(s, *file, p, std::move(*value), byDisplayName);
        ImGui::PopID();
        file = fileOf(s, *material);  // read again after a write (the material changed)
        if (!file) break;
    }
    for (const auto& [name, text] : material->unknownOverrides)
        ImGui::TextDisabled("%s: kept, the parent has no such property", name.c_str());
    if (file) drawKeywords(s, *file, *material, *effect);
    if (!ImGui::IsAnyItemActive()) endPendingStep(s);
    ImGui::PopID();
}

fs::path createInstanceOf(EditorState& s, const fs::path& parent) {
    fs::path folder = parent.parent_path();
    std::string base = parent.stem().string() + "-instance";
    fs::path file = folder / (base + ".mat");
    std::error_code ec;
    for (int n = 2; fs::exists(file, ec); ++n)
        file = folder / (base + "-" + std::to_string(n) + ".mat");
    if (!writeFileAtomically(file, InstanceFile::of(parent.filename().string()).text())) {
        s.context->message("could not write " + projectName(s, file.string()));
        return {};
    }
    return file;
}

}  // namespace loom::editor
