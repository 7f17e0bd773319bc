#pragma once
// What a graph editor edits: one graph material's document, with undo and redo
// (docs/graph-editor.md).
// No ImGui, no GL: the session is tested headless, and the graph editor widget (graph_editor.h)
// only turns input into operations applied here, so every edit undoes.
//
//     loom::plugin::GraphSession session(library, std::move(asset), "content/materials/x.mat");
//     session.apply(sg::op::Connect{{uv, "UV"}, {texture, "UV"}});
//     if (session.revision() != compiledRevision) {
//         if (session.lastChange() == GraphSession::Change::PublishedValue) setUniforms();
//         else if (session.lastChange() == GraphSession::Change::Structure) recompile();
//     }
//     session.undo();
//
// The clipboard (copyNodes / pasteNodes) is JSON text, so it works between graphs and between
// editor sessions: {"loom": "graph-clipboard", "file": ..., "scope": ..., "graph": {...}} with
// the copied nodes and the wires between them in the `.mat` "graph" format.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <shadergraph/library.h>
#include <shadergraph/material_file.h>
#include <shadergraph/model.h>
#include <shadergraph/operations.h>

namespace loom::plugin {

class GraphSession {
public:
    // What the last change (apply, undo or redo) touched, so the host knows what to redo:
    //   Structure       recompile the graph;
    //   PublishedValue  only set the changed material properties (a SetValue on a published
    //                   top-level input: lastValueSlots() names them);
    //   Layout          nothing to compile: positions, window modes, names, hidden transforms;
    //   None            nothing changed yet (or the last step was an empty batch).
    // A batch is the largest change of its steps (Layout < PublishedValue < Structure).
    enum class Change { None, Layout, PublishedValue, Structure };

    GraphSession(const sg::NodeLibrary& library, sg::MaterialAsset asset,
                 std::filesystem::path file = {});

    // Applies `operation`; when it applied, pushes its inverse on the undo stack and clears
    // the redo stack. A refused operation changes nothing (result.diagnostics say why).
    // `coalesce`: a non-empty key equal to the last apply's key continues that step instead
    // of pushing a new one — a value slider dragged over many frames is one undo step.
    sg::EditResult apply(const sg::Operation& operation, const std::string& coalesce = {});
    bool undo();  // false when there is nothing to undo
    bool redo();
    bool canUndo() const { return !mUndo.empty(); }
    bool canRedo() const { return !mRedo.empty(); }
    std::string undoText() const;  // "Connect 3.Out -> 5.A" (sg::describe), "" when none
    std::string redoText() const;

    // Pastes clipboard text (copyNodes()) into group `scope` (kNoNode: the top level) as one
    // undo step; `at` places the pasted nodes' top-left corner (none: beside the originals).
    // result.created lists the pasted nodes. Text that is no clipboard is refused
    // (json.syntax / json.shape).
    sg::EditResult paste(std::string_view clipboard, sg::NodeId scope,
                         std::optional<sg::Vec2> at = std::nullopt);

    // Replaces the whole asset (the file changed on disk): history is cleared.
    void reset(sg::MaterialAsset asset);

    const sg::Document& document() const { return mAsset.document; }
    const sg::MaterialAsset& asset() const { return mAsset; }
    const sg::NodeLibrary& library() const { return *mLibrary; }
    const std::filesystem::path& file() const { return mFile; }

    std::uint64_t revision() const { return mRevision; }  // grows on every change
    Change lastChange() const { return mLastChange; }
    const std::vector<sg::SlotRef>& lastValueSlots() const { return mLastValueSlots; }
    // Saving: the host saves asset() and marks the revision it wrote.
    void markSaved() { mSavedRevision = mRevision; }
    bool modified() const { return mSavedRevision != mRevision; }

private:
    struct Step {
        sg::Operation operation;  // what undo (or redo) applies
        std::string description;  // of the edit it undoes (or redoes)
    };
    void changed(const sg::Operation& operation);

    const sg::NodeLibrary* mLibrary;
    sg::MaterialAsset mAsset;
    std::filesystem::path mFile;
    std::vector<Step> mUndo, mRedo;
    bool replay(std::vector<Step>& from, std::vector<Step>& to);
    std::string mCoalesce;  // the key of the last apply, while it is the top of the undo stack
    std::uint64_t mRevision = 0, mSavedRevision = 0;
    Change mLastChange = Change::None;
    std::vector<sg::SlotRef> mLastValueSlots;
};

// How `operation`, applied to `document` (after the fact), is classified (see Change).
GraphSession::Change classifyChange(const sg::Document& document, const sg::Operation& operation,
                                    std::vector<sg::SlotRef>* valueSlots = nullptr);

// [SECTION] The clipboard
// Nodes of one scope, the wires between them (and the inserted Transforms sitting on those
// wires) as clipboard text. `file` is the material the nodes come from, so relative texture
// paths still name the same files when pasted into a material elsewhere.
std::string copyNodes(const sg::Document& document, const std::vector<sg::NodeId>& nodes,
                      const std::filesystem::path& file = {});

// The one Batch that pastes `clipboard` into `scope` of `document`: fresh ids from the
// graph's allocator (given explicitly so the wires between the pasted nodes come along),
// texture paths rebased from the clipboard's file to `file`, top-level slots unpublished
// unless they stay material properties under a free name. Empty (and `problems` says why)
// when the text is no clipboard or holds no nodes.
std::optional<sg::op::Batch> pasteOperation(const sg::Document& document,
                                            const sg::NodeLibrary& library,
                                            std::string_view clipboard, sg::NodeId scope,
                                            std::optional<sg::Vec2> at,
                                            const std::filesystem::path& file,
                                            sg::Diagnostics& problems);

}  // namespace loom::plugin
