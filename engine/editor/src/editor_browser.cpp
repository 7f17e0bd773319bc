// The asset browser (editor_browser.h). Takes the editor's state and the project's files;
// gives the panel, material drags, and file operations (their messages in the log).
#include "editor_browser.h"

#include <imgui.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <set>
#include <sstream>

#include "editor_internal.h"
#include "engine/content_file.h"
#include "engine/project.h"

namespace loom::editor {
namespace fs = std::filesystem;

// [SECTION] The project's files
namespace {

constexpr float kTile = 80.0f;  // a thumbnail's size on screen

std::string lowered(std::string text) {
    for (char& c : text) c = char(std::tolower(static_cast<unsigned char>(c)));
    return text;
}

// The browser leaves out what no user edits: hidden files (the thumbnail cache in .loom),
// glTF buffers, the project marker.
bool listed(const fs::path& path) {
    std::string name = path.filename().string();
    return !name.empty() && name[0] != '.' && path.extension() != ".bin" && name != kProjectMarker;
}

}  // namespace

bool isScene(const std::string& item) {
    std::string ext = lowered(fs::path(item).extension().string());
    return ext == ".gltf" || ext == ".glb";
}

std::string itemPath(const fs::path& path, const fs::path& root) {
    return path.lexically_relative(root).generic_string();
}

std::string folderOf(const std::string& item) {
    size_t slash = item.rfind('/');
    return slash == std::string::npos ? std::string() : item.substr(0, slash);
}

std::string nameOf(const std::string& item) {
    return fs::path(item).filename().string();
}

std::optional<std::string> readText(const fs::path& file) {
    std::error_code ec;
    if (fs::file_size(file, ec) > (size_t(16) << 20) || ec) return std::nullopt;
    std::ifstream in(file, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

namespace {

// Where `text` (of a file in `folder`) has quoted strings that resolve to `target`: the
// offset and length of each string's contents.
std::vector<std::pair<size_t, size_t>> namings(const std::string& text, const fs::path& folder,
                                               const fs::path& target) {
    std::vector<std::pair<size_t, size_t>> found;
    std::string name = target.filename().string();
    if (name.empty()) return found;
    for (size_t at = text.find(name); at != std::string::npos; at = text.find(name, at + 1)) {
        size_t open = text.rfind('"', at), close = text.find('"', at);
        if (open == std::string::npos || close == std::string::npos) continue;
        std::string written = text.substr(open + 1, close - open - 1);
        if (written.find('\n') != std::string::npos) continue;
        if ((folder / written).lexically_normal() != target) continue;
        if (found.empty() || found.back().first != open + 1)
            found.push_back({open + 1, close - open - 1});
    }
    return found;
}

bool names(const std::string& text, const fs::path& folder, const fs::path& target) {
    return !namings(text, folder, target).empty();
}

}  // namespace

std::string Referrers::describe(const std::string& scene) const {
    std::string text;
    for (const std::string& n : nodes) text += (text.empty() ? "" : ", ") + n;
    if (!nodes.empty()) text += " in " + scene;
    for (const std::string& f : files) text += (text.empty() ? "" : "; ") + f;
    return text;
}

std::vector<std::string> filesReferring(const fs::path& root, const fs::path& file,
                                        const fs::path& except) {
    std::vector<std::string> found;
    fs::path target = file.lexically_normal();
    std::error_code ec;
    fs::recursive_directory_iterator it(root, fs::directory_options::skip_permission_denied, ec);
    for (; !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
        const fs::path& path = it->path();
        if (!mayHoldReferences(path)) continue;
        if (path == target || path.lexically_normal() == except.lexically_normal()) continue;
        if (!insideRoot(path, root)) continue;
        std::optional<std::string> text = readText(path);
        if (text && names(*text, path.parent_path(), target)) found.push_back(itemPath(path, root));
    }
    std::sort(found.begin(), found.end());
    return found;
}

bool mayHoldReferences(const fs::path& file) {
    std::string ext = file.extension().string();
    return ext == ".gltf" || ext == ".mat" || ext == ".shader" || ext == ".glsl" || ext == ".json";
}

std::string withReferenceMoved(const std::string& text, const fs::path& folder,
                               const fs::path& from, const fs::path& to) {
    std::string moved = text;
    std::string written =
        to.lexically_normal().lexically_relative(folder.lexically_normal()).generic_string();
    auto found = namings(text, folder.lexically_normal(), from.lexically_normal());
    for (auto it = found.rbegin(); it != found.rend(); ++it)  // from the end: offsets hold
        moved.replace(it->first, it->second, written);
    return moved;
}

// A quoted string that may be a relative reference: one line, no scheme, not absolute.
static bool mayBeReference(const std::string& written) {
    return !written.empty() && written.size() < 4096 && written.find('\n') == std::string::npos &&
           written.find(':') == std::string::npos && written[0] != '/' && written[0] != '#';
}

std::string withOwnReferencesMoved(const std::string& text, const fs::path& from,
                                   const fs::path& to, const fs::path& root) {
    return withTreeMoved(text, from, to, fs::path(), fs::path(), root);  // no folder moves along
}

std::string withTreeMoved(const std::string& text, const fs::path& from, const fs::path& to,
                          const fs::path& treeFrom, const fs::path& treeTo, const fs::path& root) {
    std::string moved;
    size_t copied = 0;
    std::error_code ec;
    const fs::path tree = treeFrom.lexically_normal();
    for (size_t open = text.find('"'); open != std::string::npos;) {
        size_t close = text.find('"', open + 1);
        while (close != std::string::npos && text[close - 1] == '\\')
            close = text.find('"', close + 1);
        if (close == std::string::npos) break;
        std::string written = text.substr(open + 1, close - open - 1);
        fs::path target = (from / written).lexically_normal();
        if (mayBeReference(written) && fs::is_regular_file(target, ec) &&
            insideRoot(target, root)) {
            fs::path within = target.lexically_relative(tree);
            bool inTree = !tree.empty() && !within.empty() && *within.begin() != "..";
            fs::path now = inTree ? (treeTo / within).lexically_normal() : target;
            std::string rewritten = now.lexically_relative(to.lexically_normal()).generic_string();
            if (rewritten != written) {
                moved += text.substr(copied, open + 1 - copied);
                moved += rewritten;
                copied = close;
            }
        }
        open = text.find('"', close + 1);
    }
    return moved + text.substr(copied);
}

fs::path copyName(const fs::path& file) {
    std::error_code ec;
    for (int n = 2;; ++n) {
        fs::path copy = file.parent_path() / (file.stem().string() + "-" + std::to_string(n) +
                                              file.extension().string());
        if (!fs::exists(copy, ec)) return copy;
    }
}

ProjectListing listProject(const fs::path& root) {
    ProjectListing listing;
    std::error_code ec;
    fs::recursive_directory_iterator it(root, fs::directory_options::skip_permission_denied, ec);
    for (; !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
        const fs::path& path = it->path();
        if (!listed(path)) {
            if (it->is_directory(ec)) it.disable_recursion_pending();
            continue;
        }
        // Only a symlink can lead out (the walk does not follow them into folders).
        if (it->is_symlink(ec) && !insideRoot(path, root)) continue;
        if (it->is_directory(ec))
            listing.folders.push_back(itemPath(path, root));
        else if (it->is_regular_file(ec))
            listing.files.push_back(itemPath(path, root));
    }
    std::sort(listing.folders.begin(), listing.folders.end());
    std::sort(listing.files.begin(), listing.files.end());
    listing.made = std::chrono::steady_clock::now();
    return listing;
}

// [SECTION] Drawing
namespace {

// A file dragged from the browser and dropped on the last item drawn (a folder): moved into
// `folder`. A dragged material or texture is a file like any other here.
void acceptMove(EditorState& s, const std::string& folder) {
    if (!ImGui::BeginDragDropTarget()) return;
    for (const char* kind : {kMaterialPayload, kTexturePayload, kFilePayload})
        if (const ImGuiPayload* payload = ImGui::AcceptDragDropPayload(kind)) {
            std::string item =
                itemPath(fs::path(static_cast<const char*>(payload->Data)), s.browser.root);
            s.afterUi.push_back([&s, item, folder] { moveInto(s, item, folder); });
        }
    ImGui::EndDragDropTarget();
}

void drawFolders(EditorState& s) {
    BrowserState& b = s.browser;
    auto folder = [&](const std::string& path, const char* label) {
        bool chosen = b.folder == path && b.search[0] == '\0';
        if (ImGui::Selectable(label, chosen)) {
            b.folder = path;
            b.search[0] = '\0';
        }
        remembered(s, ("folder:" + path).c_str(), false);
        acceptMove(s, path);
    };
    folder("", "(project)");
    for (const std::string& f : b.listing.folders) {
        int depth = int(std::count(f.begin(), f.end(), '/'));
        ImGui::Indent(8.0f * float(depth + 1));
        folder(f, (nameOf(f) + "##" + f).c_str());
        ImGui::Unindent(8.0f * float(depth + 1));
    }
}

// The items shown: the folder's subfolders and files, or every file matching the search.
std::vector<std::string> shownItems(const BrowserState& b) {
    std::vector<std::string> items;
    std::string search = lowered(b.search);
    if (!search.empty()) {
        for (const std::string& f : b.listing.files)
            if (lowered(nameOf(f)).find(search) != std::string::npos) items.push_back(f);
        return items;
    }
    for (const std::string& f : b.listing.folders)
        if (folderOf(f) == b.folder) items.push_back(f);
    for (const std::string& f : b.listing.files)
        if (folderOf(f) == b.folder) items.push_back(f);
    return items;
}

// `name` cut to `width` pixels with ".." (the whole name is in the tile's tooltip).
std::string fitted(std::string name, float width) {
    if (ImGui::CalcTextSize(name.c_str()).x <= width) return name;
    while (name.size() > 1 && ImGui::CalcTextSize((name + "..").c_str()).x > width) name.pop_back();
    return name + "..";
}

// A tile without a thumbnail: its kind in a coloured square.
void drawKindTile(ImDrawList* draw, ImVec2 at, const std::string& item, bool folder) {
    std::string ext = fs::path(item).extension().string();
    const char* label = folder                            ? "folder"
                        : ext == ".shader"                ? "effect"
                        : ext == ".gltf" || ext == ".glb" ? "scene"
                        : ext == ".json"                  ? "nodes"
                        : ext == ".glsl"                  ? "GLSL"
                        : ext == ".mat"                   ? "..."
                                                          : "file";
    ImU32 color = folder             ? IM_COL32(120, 100, 50, 255)
                  : ext == ".shader" ? IM_COL32(60, 80, 130, 255)
                  : ext == ".gltf"   ? IM_COL32(60, 110, 70, 255)
                                     : IM_COL32(70, 70, 75, 255);
    ImVec2 end(at.x + kTile, at.y + kTile);
    draw->AddRectFilled(at, end, color, 4.0f);
    ImVec2 size = ImGui::CalcTextSize(label);
    draw->AddText(ImVec2(at.x + (kTile - size.x) * 0.5f, at.y + (kTile - size.y) * 0.5f),
                  IM_COL32(230, 230, 230, 255), label);
}

void drawItemMenu(EditorState& s, const std::string& item) {
    BrowserState& b = s.browser;
    if (!ImGui::BeginPopupContextItem("item")) return;
    b.selected = item;
    if (isScene(item) && remembered(s, "Open scene", ImGui::MenuItem("Open")))
        requestScene(s, absoluteOf(s, item).string());
    if (fs::path(item).extension() == ".mat" &&
        remembered(s, "Create Material Instance", ImGui::MenuItem("Create Material Instance")))
        s.afterUi.push_back([&s, item] { createInstance(s, item); });
    if (remembered(s, "Duplicate asset", ImGui::MenuItem("Duplicate")))
        s.afterUi.push_back([&s, item] { duplicate(s, item); });
    if (remembered(s, "Rename asset", ImGui::MenuItem("Rename"))) {
        b.renaming = item;
        b.startRename = true;
        std::snprintf(b.renameText, sizeof b.renameText, "%s", nameOf(item).c_str());
    }
    if (remembered(s, "Delete asset", ImGui::MenuItem("Delete"))) b.confirmDelete = item;
    ImGui::EndPopup();
}

// A material or a texture drags as its path (kMaterialPayload, kTexturePayload) with its
// thumbnail under the mouse.
void dragAsset(const char* payload, const std::string& file, unsigned texture) {
    if (!ImGui::BeginDragDropSource()) return;
    ImGui::SetDragDropPayload(payload, file.c_str(), file.size() + 1);
    if (texture) ImGui::Image(reinterpret_cast<ImTextureID>(uintptr_t(texture)), ImVec2(48, 48));
    ImGui::TextUnformatted(nameOf(file).c_str());
    ImGui::EndDragDropSource();
}

void open(EditorState& s, const std::string& item, bool folder) {
    if (folder) {
        s.browser.folder = item;
        s.browser.search[0] = '\0';
        return;
    }
    std::string file = absoluteOf(s, item).string();
    if (isScene(item)) return requestScene(s, file);
    for (auto& p : s.plugins)
        if (p->openAsset(*s.context, file)) return;
    s.context->message("no editor opens " + item +
                       " (scenes open in the editor, graph materials in the graph panel)");
}

void drawRenameField(EditorState& s, const std::string& item) {
    BrowserState& b = s.browser;
    if (b.startRename) ImGui::SetKeyboardFocusHere();
    b.startRename = false;
    ImGui::SetNextItemWidth(kTile + 30.0f);
    bool done =
        ImGui::InputText("##rename", b.renameText, sizeof b.renameText,
                         ImGuiInputTextFlags_EnterReturnsTrue | ImGuiInputTextFlags_AutoSelectAll);
    remembered(s, "rename field", false);
    if (done) {
        std::string name = b.renameText;
        s.afterUi.push_back([&s, item, name] { rename(s, item, name); });
        b.renaming.clear();
    } else if (ImGui::IsItemDeactivated() ||
               ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape))) {
        b.renaming.clear();
    }
}

// One tile: thumbnail (or its kind), name; click selects, double-click opens, drag a material.
void drawItem(EditorState& s, const std::string& item, bool folder, EditorContext::Browser& view) {
    BrowserState& b = s.browser;
    ImGui::PushID(item.c_str());
    ImGui::BeginGroup();
    ImVec2 at = ImGui::GetCursorScreenPos();
    float height = kTile + ImGui::GetTextLineHeightWithSpacing();
    bool visible = ImGui::IsRectVisible(at, ImVec2(at.x + kTile, at.y + height));
    ThumbnailKind kind;
    unsigned texture = 0;
    std::string file = b.root.string() + "/" + item;
    if (!folder && hasThumbnail(item, &kind)) {
        ++view.thumbnailsWanted;
        b.wantThumbnails = true;
        if (b.thumbnails) {
            texture = b.thumbnails->texture(file, visible);  // on screen: ahead of the others
            view.thumbnailsShown += texture != 0;
            view.thumbnailTexture[item] = texture;
            view.thumbnailRevision[item] = b.thumbnails->revision(file);
        }
    }
    if (!visible) {  // scrolled away: its place only
        ImGui::Dummy(ImVec2(kTile, height));
        ImGui::EndGroup();
        ImGui::PopID();
        return;
    }
    if (ImGui::Selectable("##tile", b.selected == item, ImGuiSelectableFlags_AllowDoubleClick,
                          ImVec2(kTile, kTile))) {
        b.selected = item;
        if (ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) open(s, item, folder);
    }
    remembered(s, ("asset:" + item).c_str(), false);
    if (ImGui::IsItemHovered() && !ImGui::IsMouseDragging(ImGuiMouseButton_Left))
        ImGui::SetTooltip("%s", item.c_str());
    if (folder) {
        dragAsset(kFilePayload, file, 0);  // a folder drags onto another folder too
        acceptMove(s, item);
    } else if (hasThumbnail(item, &kind))
        dragAsset(kind == ThumbnailKind::Material ? kMaterialPayload : kTexturePayload, file,
                  texture);
    else
        dragAsset(kFilePayload, file, 0);
    drawItemMenu(s, item);
    ImDrawList* draw = ImGui::GetWindowDrawList();
    if (texture)
        draw->AddImage(reinterpret_cast<ImTextureID>(uintptr_t(texture)), at,
                       ImVec2(at.x + kTile, at.y + kTile));
    else
        drawKindTile(draw, at, item, folder);
    if (b.renaming == item) {
        drawRenameField(s, item);
    } else {
        ImGui::TextUnformatted(fitted(nameOf(item), kTile).c_str());
    }
    ImGui::EndGroup();
    ImGui::PopID();
}

void drawDeletePrompt(EditorState& s) {
    BrowserState& b = s.browser;
    if (!b.confirmDelete.empty() && !ImGui::IsPopupOpen("Delete asset?"))
        ImGui::OpenPopup("Delete asset?");
    if (!ImGui::BeginPopupModal("Delete asset?", nullptr, ImGuiWindowFlags_AlwaysAutoResize))
        return;
    ImGui::Text("Delete %s? This cannot be undone.", b.confirmDelete.c_str());
    if (remembered(s, "Delete asset now", ImGui::Button("Delete"))) {
        s.afterUi.push_back([&s, item = b.confirmDelete] { remove(s, item); });
        b.confirmDelete.clear();
        ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (remembered(s, "Keep asset", ImGui::Button("Cancel"))) {
        b.confirmDelete.clear();
        ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
}

void drawCreateAssetMenu(EditorState& s) {
    if (!ImGui::BeginPopupContextWindow(
            "browser", ImGuiPopupFlags_MouseButtonRight | ImGuiPopupFlags_NoOpenOverItems))
        return;
    for (auto& p : s.plugins)
        for (const std::string& kind : p->assetKinds())
            if (remembered(s, ("New " + kind).c_str(), ImGui::MenuItem(("New " + kind).c_str())))
                s.afterUi.push_back([&s, plugin = p.get(), kind] { create(s, plugin, kind); });
    if (remembered(s, "New Folder", ImGui::MenuItem("New Folder")))
        s.afterUi.push_back([&s] { create(s, nullptr, ""); });
    ImGui::EndPopup();
}

}  // namespace

void drawBrowser(EditorState& s) {
    auto start = std::chrono::steady_clock::now();
    BrowserState& b = s.browser;
    if (b.root.empty()) b.root = projectRootOf(s.scene->path);
    // The files are listed afresh every second (a checkout, a text editor, a plugin's save).
    if (start - b.listing.made > std::chrono::seconds(1)) refresh(b);
    // The worker (a hidden window, a thread) starts the frame after the first thumbnail was
    // wanted: the first paint of a folder, placeholders, does not wait for it; nor does the
    // scene: while its programs build (a fast start), the worker waits.
    if (b.wantThumbnails && !b.thumbnails && s.context->sceneStats.pending == 0)
        b.thumbnails = std::make_unique<Thumbnails>(b.root);
    if (b.thumbnails) b.thumbnails->update();
    EditorContext::Browser view;
    view.folder = b.folder;
    ImGui::SetNextItemWidth(std::min(260.0f, ImGui::GetContentRegionAvail().x));
    ImGui::InputTextWithHint("##asset search", "search assets", b.search, sizeof b.search);
    remembered(s, "asset search", false);
    ImGui::BeginChild("folders", ImVec2(150, 0), true);
    drawFolders(s);
    ImGui::EndChild();
    ImGui::SameLine();
    ImGui::BeginChild("items", ImVec2(0, 0), true);
    std::set<std::string> folders(b.listing.folders.begin(), b.listing.folders.end());
    float right = ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x;
    for (const std::string& item : shownItems(b)) {
        drawItem(s, item, folders.count(item) > 0, view);
        view.items.push_back(item);
        float next = ImGui::GetItemRectMax().x + ImGui::GetStyle().ItemSpacing.x + kTile;
        if (next < right) ImGui::SameLine();
    }
    drawCreateAssetMenu(s);
    ImGui::EndChild();
    drawDeletePrompt(s);
    if (b.thumbnails) {
        Thumbnails::Stats t = b.thumbnails->stats();
        view.thumbnailsBusy = t.busy;
        view.drawnFromCache = t.fromCache;
        view.drawnAfresh = t.drawn;
    }
    view.panelMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    s.context->browser = std::move(view);
}

}  // namespace loom::editor
