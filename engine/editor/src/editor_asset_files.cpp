// The asset browser's file operations (editor_internal.h, "Asset files"): what refers to a
// file, and renaming, moving, duplicating, deleting and creating files, each rename and move
// one undo step. Takes the editor's state and the project's files; gives files changed on
// disk, the asset cache and plugins told, and messages in the log.
#include <imgui.h>

#include <algorithm>
#include <cstdio>

#include "editor_internal.h"
#include "engine/content_file.h"
#include "engine/project.h"

namespace loom::editor {
namespace fs = std::filesystem;

// [SECTION] What refers to a file
fs::path absoluteOf(const EditorState& s, const std::string& item) {
    return (s.browser.root / item).lexically_normal();
}

void refresh(BrowserState& b) {
    b.listing = listProject(b.root);
}

namespace {

bool sameFile(const std::string& a, const fs::path& b) {
    return fs::path(a).lexically_normal() == b.lexically_normal();
}

Referrers referrersOf(EditorState& s, const std::string& item) {
    Referrers r;
    fs::path file = absoluteOf(s, item);
    for (const Node& node : s.scene->nodes)
        for (const MeshRenderer& renderer : node.renderers)
            if (renderer.material && sameFile(renderer.material->path, file)) {
                r.nodes.push_back(node.name);
                break;
            }
    r.files = filesReferring(s.browser.root, file, fs::absolute(s.scene->path));
    return r;
}

// For a folder, what refers to any file in it (a reference into it breaks as well when it
// goes); for a file, what refers to it.
Referrers referrersOfTree(EditorState& s, const std::string& item) {
    Referrers all = referrersOf(s, item);
    for (const std::string& f : s.browser.listing.files) {
        if (f.rfind(item + "/", 0) != 0) continue;
        Referrers r = referrersOf(s, f);
        all.nodes.insert(all.nodes.end(), r.nodes.begin(), r.nodes.end());
        for (const std::string& by : r.files)
            if (by.rfind(item + "/", 0) != 0) all.files.push_back(by);  // from outside it
    }
    std::sort(all.nodes.begin(), all.nodes.end());
    all.nodes.erase(std::unique(all.nodes.begin(), all.nodes.end()), all.nodes.end());
    std::sort(all.files.begin(), all.files.end());
    all.files.erase(std::unique(all.files.begin(), all.files.end()), all.files.end());
    return all;
}

// The open scene's own file, or a folder holding it: the editor writes it on Ctrl+S.
bool holdsOpenScene(const EditorState& s, const std::string& item) {
    fs::path scene = fs::absolute(s.scene->path).lexically_normal();
    fs::path path = absoluteOf(s, item);
    auto [end, _] = std::mismatch(path.begin(), path.end(), scene.begin(), scene.end());
    return end == path.end();
}

void tellPlugins(EditorState& s, const fs::path& from, const fs::path& to) {
    for (auto& p : s.plugins) p->onAssetMoved(*s.context, from.string(), to.string());
}

// [SECTION] Renaming and moving
// A file renamed or moved into another folder, and what was written for it: what its undo
// step puts back and its redo does again.
struct Move {
    fs::path from, to;
    struct Rewrite {
        fs::path file;
        std::string before, after;
    };
    std::vector<Rewrite> rewritten;  // the files that name it
    // The moved file's own text before and after its references were made to lead where they
    // did (a move into another folder), or nothing.
    std::optional<std::pair<std::string, std::string>> own;
    bool sceneUsesIt = false;  // objects of the open scene draw with it
};

// The file went from `from` to `to` (a move, its undo or redo): the asset cache and the
// plugins follow it, the browser shows it.
void moved(EditorState& s, const fs::path& from, const fs::path& to, bool sceneUsesIt) {
    // The open scene's objects keep their material, which now lives in the moved file; the
    // scene's own file still names the old place.
    if (s.assets.renamed(from.string(), to.string()) && sceneUsesIt) {
        s.history->markUnsaved();
        s.context->sceneUnsaved = true;
    }
    s.browser.selected = itemPath(to, s.browser.root);
    refresh(s.browser);
}

// Undo (`forward` false) and redo of a move: the texts written as they were (or again), the
// file moved back (or again). False, with a message, when its old place is taken since.
bool replay(EditorState& s, const Move& m, bool forward) {
    const fs::path& from = forward ? m.from : m.to;
    const fs::path& to = forward ? m.to : m.from;
    std::error_code ec;
    if (fs::exists(to, ec) || !fs::exists(from, ec)) {
        s.context->message("cannot move " + itemPath(from, s.browser.root) +
                           " back: " + itemPath(to, s.browser.root) + " exists, or it is gone");
        return false;
    }
    tellPlugins(s, from, to);
    fs::rename(from, to, ec);
    if (ec) {
        s.context->message("cannot move " + itemPath(from, s.browser.root) + ": " + ec.message());
        return false;
    }
    for (const Move::Rewrite& r : m.rewritten)
        writeFileAtomically(r.file, forward ? r.after : r.before);
    if (m.own) writeFileAtomically(to, forward ? m.own->second : m.own->first);
    moved(s, from, to, m.sceneUsesIt);
    return true;
}

// [SECTION] Renaming and moving folders
// A folder renamed or moved, with every file in it: what was written for it (the files outside
// that name files in it, and the files in it whose references changed, written where they are
// after the move), for its undo and redo.
struct FolderMove {
    fs::path from, to;
    struct Rewrite {
        fs::path before, after;  // where the file is before and after the move
        std::string was, is;
    };
    std::vector<Rewrite> rewritten;
    std::vector<fs::path> files;  // in the folder, relative to it
    bool sceneUsesIt = false;
};

// The folder went from `from` to `to`: the asset cache and the browser follow each of its files.
void movedTree(EditorState& s, const FolderMove& m, const fs::path& from, const fs::path& to) {
    bool followed = false;
    for (const fs::path& f : m.files)
        followed = s.assets.renamed((from / f).string(), (to / f).string()) || followed;
    if (followed && m.sceneUsesIt) {
        s.history->markUnsaved();
        s.context->sceneUnsaved = true;
    }
    s.browser.selected = itemPath(to, s.browser.root);
    // The browser showing the folder, or a folder in it, shows it where it is now.
    const std::string was = itemPath(from, s.browser.root);
    std::string& shown = s.browser.folder;
    if (shown == was || shown.rfind(was + "/", 0) == 0)
        shown = s.browser.selected + shown.substr(was.size());
    refresh(s.browser);
}

bool replayFolder(EditorState& s, const FolderMove& m, bool forward) {
    const fs::path& from = forward ? m.from : m.to;
    const fs::path& to = forward ? m.to : m.from;
    std::error_code ec;
    if (fs::exists(to, ec) || !fs::is_directory(from, ec)) {
        s.context->message("cannot move " + itemPath(from, s.browser.root) +
                           " back: " + itemPath(to, s.browser.root) + " exists, or it is gone");
        return false;
    }
    for (const fs::path& f : m.files) tellPlugins(s, from / f, to / f);
    fs::rename(from, to, ec);
    if (ec) {
        s.context->message("cannot move " + itemPath(from, s.browser.root) + ": " + ec.message());
        return false;
    }
    for (const FolderMove::Rewrite& r : m.rewritten)
        writeFileAtomically(forward ? r.after : r.before, forward ? r.is : r.was);
    movedTree(s, m, from, to);
    return true;
}

// Renames or moves the folder `item` to `to`, as Unity and Godot do: the files outside it that
// name files in it are rewritten to name their new places, and the files in it name what they
// named from where they are now (their references to each other stay as they were written). All
// put back if a write or the move fails. One undo step.
void carryOutFolder(EditorState& s, const std::string& item, const fs::path& from,
                    const fs::path& to, const std::string& verb) {
    BrowserState& b = s.browser;
    fs::path within = to.lexically_relative(from);
    if (!within.empty() && *within.begin() != "..") {
        s.context->message(item + " is not " + verb + ": not into itself");
        return;
    }
    Referrers r = referrersOfTree(s, item);
    FolderMove m{from, to, {}, {}, !r.nodes.empty()};
    std::error_code ec;
    for (fs::recursive_directory_iterator it(from, ec), end; !ec && it != end; it.increment(ec))
        if (it->is_regular_file(ec)) m.files.push_back(it->path().lexically_relative(from));
    for (const fs::path& f : m.files) tellPlugins(s, from / f, to / f);  // held files saved
    auto undoWrites = [&] {
        for (const FolderMove::Rewrite& w : m.rewritten)
            if (w.before == w.after) writeFileAtomically(w.before, w.was);
    };
    for (const std::string& by : r.files) {
        fs::path file = absoluteOf(s, by);
        std::optional<std::string> text = readText(file);
        std::string after =
            text ? withTreeMoved(*text, file.parent_path(), file.parent_path(), from, to, b.root)
                 : std::string();
        if (!text || !writeFileAtomically(file, after)) {
            undoWrites();
            s.context->message(item + " is not " + verb + ": " + by + " could not be rewritten");
            return;
        }
        m.rewritten.push_back({file, file, *text, after});
    }
    std::vector<FolderMove::Rewrite> inside;  // written after the move, where they are then
    for (const fs::path& f : m.files) {
        if (!mayHoldReferences(f)) continue;
        std::optional<std::string> text = readText(from / f);
        if (!text) continue;
        std::string after = withTreeMoved(*text, (from / f).parent_path(), (to / f).parent_path(),
                                          from, to, b.root);
        if (after != *text) inside.push_back({from / f, to / f, *text, after});
    }
    fs::rename(from, to, ec);
    bool written = !ec;
    for (const FolderMove::Rewrite& w : inside)
        written = written && writeFileAtomically(w.after, w.is);
    if (!written) {
        if (!ec) {
            for (const FolderMove::Rewrite& w : inside) writeFileAtomically(w.after, w.was);
            fs::rename(to, from, ec);
        }
        undoWrites();
        s.context->message(item + " could not be " + verb +
                           (ec ? ": " + ec.message()
                               : std::string(": a file in it could not be "
                                             "rewritten")));
        return;
    }
    m.rewritten.insert(m.rewritten.end(), inside.begin(), inside.end());
    movedTree(s, m, from, to);
    recordStep(s, s.stepName);
    std::string step = (verb == "renamed" ? "Rename " : "Move ") + nameOf(item);
    s.history->recordOutside(
        *s.scene, step, [&s, m] { replayFolder(s, m, false); },
        [&s, m] { replayFolder(s, m, true); });
    std::string also;
    for (const std::string& by : r.files) also += (also.empty() ? "; " : ", ") + by;
    s.context->message(verb + " " + item + " to " + b.selected +
                       (also.empty() ? "" : also + " name files in it now"));
}

// Moves `item` to `to` (a new name, or another folder): every file that names it is rewritten
// to name the new place, as in Unity and Godot, and a file that leaves its folder has its own
// references rewritten; all put back if one write or the move fails. One undo step.
void carryOut(EditorState& s, const std::string& item, const fs::path& to,
              const std::string& verb) {
    BrowserState& b = s.browser;
    fs::path from = absoluteOf(s, item);
    std::error_code ec;
    if (to == from) return;
    if (fs::exists(to, ec)) {
        s.context->message(itemPath(to, b.root) + " exists already: " + item + " is not " + verb);
        return;
    }
    if (holdsOpenScene(s, item)) {
        s.context->message(item + " is not " + verb + ": it holds the open scene");
        return;
    }
    bool folder = fs::is_directory(from, ec);
    if (folder) {
        carryOutFolder(s, item, from, to, verb);
        return;
    }
    Referrers r = referrersOfTree(s, item);
    Move m{from, to, {}, std::nullopt, !r.nodes.empty()};
    tellPlugins(s, from, to);  // a plugin holding the file saves it first
    for (const std::string& by : r.files) {
        fs::path file = absoluteOf(s, by);
        std::optional<std::string> text = readText(file);
        std::string after =
            text ? withReferenceMoved(*text, file.parent_path(), from, to) : std::string();
        if (!text || !writeFileAtomically(file, after)) {
            for (const Move::Rewrite& w : m.rewritten) writeFileAtomically(w.file, w.before);
            s.context->message(item + " is not " + verb + ": " + by + " could not be rewritten");
            return;
        }
        m.rewritten.push_back({file, *text, after});
    }
    if (!folder && from.parent_path() != to.parent_path())
        if (std::optional<std::string> text = readText(from)) {
            std::string after =
                withOwnReferencesMoved(*text, from.parent_path(), to.parent_path(), b.root);
            if (after != *text) m.own = std::make_pair(*text, after);
        }
    fs::rename(from, to, ec);
    if (!ec && m.own && !writeFileAtomically(to, m.own->second)) {
        fs::rename(to, from, ec);
        ec = std::make_error_code(std::errc::io_error);
    }
    if (ec) {
        for (const Move::Rewrite& w : m.rewritten) writeFileAtomically(w.file, w.before);
        s.context->message(item + " could not be " + verb + ": " + ec.message());
        return;
    }
    moved(s, from, to, m.sceneUsesIt);
    recordStep(s, s.stepName);
    std::string step = (verb == "renamed" ? "Rename " : "Move ") + nameOf(item);
    s.history->recordOutside(
        *s.scene, step, [&s, m] { replay(s, m, false); }, [&s, m] { replay(s, m, true); });
    std::string also;
    for (const std::string& by : r.files) also += (also.empty() ? "; " : ", ") + by;
    if (m.own) also += (also.empty() ? "; " : ", ") + b.selected;
    s.context->message(verb + " " + item + " to " + b.selected +
                       (also.empty() ? "" : also + " name it now"));
}

}  // namespace

// A rename keeps the extension; the new name may not climb out of the folder.
void rename(EditorState& s, const std::string& item, std::string name) {
    fs::path from = absoluteOf(s, item);
    if (fs::path(name).extension().empty()) name += from.extension().string();
    if (name.empty() || name.find('/') != std::string::npos || name[0] == '.') {
        s.context->message("'" + name + "' is no file name: " + item + " keeps its name");
        return;
    }
    carryOut(s, item, from.parent_path() / name, "renamed");
}

void moveInto(EditorState& s, const std::string& item, const std::string& folder) {
    fs::path from = absoluteOf(s, item);
    fs::path to = (s.browser.root / folder / from.filename()).lexically_normal();
    if (to.parent_path() == from.parent_path() || to == from) return;
    carryOut(s, item, to, "moved");
}

void duplicate(EditorState& s, const std::string& item) {
    fs::path from = absoluteOf(s, item), to = copyName(from);
    std::error_code ec;
    fs::copy(from, to, fs::copy_options::recursive, ec);
    if (ec) {
        s.context->message(item + " could not be copied: " + ec.message());
        return;
    }
    s.browser.selected = itemPath(to, s.browser.root);
    refresh(s.browser);
    s.context->message("copied " + item + " to " + s.browser.selected);
}

void remove(EditorState& s, const std::string& item) {
    if (holdsOpenScene(s, item)) {
        s.context->message(item + " is not deleted: it holds the open scene");
        return;
    }
    Referrers r = referrersOfTree(s, item);
    if (r.any()) {
        s.context->message(item + " is not deleted: " + r.describe(s.scene->path) +
                           (r.nodes.size() + r.files.size() > 1 ? " refer" : " refers") + " to it");
        return;
    }
    fs::path file = absoluteOf(s, item);
    tellPlugins(s, file, fs::path());
    std::error_code ec;
    fs::remove_all(file, ec);
    if (ec) {
        s.context->message(item + " could not be deleted: " + ec.message());
        return;
    }
    s.browser.selected.clear();
    refresh(s.browser);
    s.context->message("deleted " + item);
}

// A new file's name is edited at once, as Unity's are.
static void startRenaming(BrowserState& b, const fs::path& made) {
    refresh(b);
    b.selected = itemPath(made.lexically_normal(), b.root);
    b.renaming = b.selected;
    b.startRename = true;
    std::snprintf(b.renameText, sizeof b.renameText, "%s", nameOf(b.selected).c_str());
}

void createInstance(EditorState& s, const std::string& item) {
    fs::path made = createInstanceOf(s, absoluteOf(s, item));
    if (made.empty()) return;
    startRenaming(s.browser, made);
    s.context->message("created " + s.browser.selected + ", an instance of " + item);
}

void create(EditorState& s, EditorPlugin* plugin, const std::string& kind) {
    BrowserState& b = s.browser;
    fs::path folder = b.root / b.folder;
    std::string made;
    if (plugin) {
        made = plugin->createAsset(*s.context, kind, folder.string());
    } else {
        fs::path dir = folder / "New Folder";
        std::error_code ec;
        for (int n = 2; fs::exists(dir, ec); ++n)
            dir = folder / ("New Folder " + std::to_string(n));
        if (fs::create_directory(dir, ec)) made = dir.string();
    }
    if (!made.empty()) startRenaming(b, made);
}

}  // namespace loom::editor
