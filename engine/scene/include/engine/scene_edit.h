#pragma once
// Editing a scene as the editor does, without GL or UI (docs/editor.md): creating,
// duplicating and deleting nodes, and the scene's undo history.
//
//     loom::SceneHistory history(scene);          // the scene as opened counts as saved
//     loom::NodeId copy = loom::duplicateNode(scene, cube);
//     history.record(scene, "Duplicate");         // one undo step
//     history.undo(scene);                        // the copy is gone again
//
// The history keeps whole states of the scene's nodes (a copy shares meshes and materials),
// as Godot's and Unity's editors keep snapshots of what an edit touched: whatever changed the
// scene — the inspector, a gizmo, a plugin assigning a material — is undone the same way.
#include <functional>
#include <string>
#include <vector>

#include "engine/assets.h"
#include "engine/scene.h"

namespace loom {

// [SECTION] Creating, duplicating, deleting
enum class CreateKind { PointLight, SpotLight, DirectionalLight, Cube, Sphere, Plane, Empty };
const char* createKindName(CreateKind kind);  // "Point Light", "Cube", ...

// A new root node of `kind` at `position`, named after its kind (made unique: "Cube 2").
// Lights point down (a directional one slanted, as a sun); a cube (1 m), a sphere (1 m
// across) or a plane (10 x 10 m, facing up, as Unity's) draws with the built-in Default
// effect until a material is assigned. Returns its id.
NodeId createNode(Scene& scene, AssetCache& assets, CreateKind kind, glm::vec3 position);

// A copy of `node` and everything below it, beside it under the same parent, named as Unity
// names copies ("Cube (1)"). The copies are new nodes (sourceIndex -1) that keep their
// meshes, materials and lights. Returns the copy of `node`, kNoNode for an unknown node.
NodeId duplicateNode(Scene& scene, NodeId node);

// Removes `node` and everything below it. The ids of the nodes after it move down: ids held
// elsewhere are stale afterwards (the editor clears its selection).
void deleteNode(Scene& scene, NodeId node);

// Moves `node` (and what is below it) under `parent`, last of its children, or to the roots
// with kNoNode, keeping where it is in the world (its local transform becomes the old world
// transform seen from the new parent, as Unity's and Godot's hierarchies do; a parent with
// non-uniform scale and a rotated child loses the shear). False, and nothing changes, when
// `parent` is the node itself or below it, or an unknown node.
bool reparentNode(Scene& scene, NodeId node, NodeId parent);

// `base`, or `base 2`, `base 3`, ... : the first name no node has.
std::string uniqueName(const Scene& scene, const std::string& base);

// [SECTION] The preview scene
// What a material is shown on (the asset browser's thumbnails, the graph's node previews): a
// sphere 1 m in radius lit from the upper left by a directional light without shadows, a
// faint ambient, a camera 3.2 m in front. `ball`'s renderer takes the material.
struct PreviewScene {
    Scene scene;
    NodeId ball = kNoNode, camera = kNoNode;
};
PreviewScene makePreviewScene();

// [SECTION] Undo history
// What an edit of the scene can change.
struct SceneState {
    std::vector<Node> nodes;
    std::vector<NodeId> roots;
    glm::vec3 ambient{0.0f};

    static SceneState of(const Scene& scene);
    void applyTo(Scene& scene) const;
    bool matches(const Scene& scene) const;
};

class SceneHistory {
public:
    explicit SceneHistory(const Scene& scene);

    // Called when no edit is in progress (nothing is being dragged): when the scene differs
    // from the state last recorded, the difference becomes one undo step called `what`, and
    // what could be redone is dropped. False when nothing changed.
    bool record(const Scene& scene, const std::string& what = "Edit");
    // An edit outside the scene's nodes, already done (a material instance's file written):
    // one undo step called `what` that calls `undo` and `redo`. It leaves the scene as saved
    // or unsaved as it was. A scene change not recorded yet becomes a step of its own first.
    void recordOutside(const Scene& scene, const std::string& what, std::function<void()> undo,
                       std::function<void()> redo);
    // Forgets changes made since the last record() without a step (after Play / Stop).
    void resync(const Scene& scene) { mCurrent = SceneState::of(scene); }

    bool canUndo() const { return !mUndo.empty(); }
    bool canRedo() const { return !mRedo.empty(); }
    // The name of the step undo() would undo, or redo() redo ("" for none).
    std::string undoName() const { return mUndo.empty() ? "" : mUndo.back().what; }
    std::string redoName() const { return mRedo.empty() ? "" : mRedo.back().what; }
    bool undo(Scene& scene);  // false when there is nothing to undo
    bool redo(Scene& scene);

    // The scene was saved as it is now; unsaved() tells whether it has changed since, by
    // steps (an undo back to the saved state is saved again).
    void markSaved() { mSavedStep = topStep(); }
    bool unsaved() const { return topStep() != mSavedStep; }
    // Something the steps do not hold changed what saving writes (a material file renamed):
    // unsaved until the next save, whatever is undone.
    void markUnsaved() { mSavedStep = ~0u; }

    static constexpr size_t kMaxSteps = 200;

private:
    struct Step {
        std::string what;
        SceneState before, after;
        unsigned serial = 0;
        std::function<void()> undoOutside, redoOutside;  // a step outside the nodes
    };
    // The serial of the newest scene step that could be undone (0: none): steps outside the
    // nodes do not count towards unsaved().
    unsigned topStep() const;

    SceneState mCurrent;
    std::vector<Step> mUndo, mRedo;
    unsigned mNextSerial = 1, mSavedStep = 0;
};

}  // namespace loom
