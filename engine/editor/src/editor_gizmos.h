#pragma once
// The scene view's gizmos (docs/editor.md), drawn with ImGui over the rendered image: the
// transform gizmo of the selection (move, rotate, scale; world or local axes; Ctrl snaps) and
// the light gizmos (a point light's range sphere, a spot light's cone to its range, a
// directional light's arrow). Screen positions are window pixels.
#include <imgui.h>

#include "engine/editor.h"

namespace loom::gizmo {

// The scene view as last drawn: its camera and where the image sits in the window.
struct ViewPlace {
    View view;
    glm::vec2 origin{0.0f}, size{1.0f};

    // Window pixels of world point `p`; false when it is behind the camera.
    bool toScreen(glm::vec3 p, glm::vec2& screen) const;
};

// Snapping steps with Ctrl held, as Unity's defaults: 0.25 m, 15 degrees, 0.1 of scale.
constexpr float kMoveSnap = 0.25f, kRotateSnapDegrees = 15.0f, kScaleSnap = 0.1f;

class TransformGizmo {
public:
    // Draws the gizmo of `node` and, when `grabbable` (the mouse is over the view), lets the
    // left mouse button drag its handles: a drag of an axis moves, turns or scales the node
    // along it (the centre of the scale gizmo scales all three alike). Returns true while the
    // mouse is over a handle or drags one, so a click there does not select what lies behind.
    bool update(Scene& scene, NodeId node, const ViewPlace& place, GizmoMode mode, bool local,
                bool snap, bool grabbable, ImDrawList* draw);
    bool dragging() const { return mAxis >= 0; }

private:
    int mAxis = -1;  // 0-2: x, y, z; 3: the scale gizmo's centre; -1: not dragging
    NodeId mNode = kNoNode;
    glm::vec2 mMouseStart{0.0f};
    Transform mStart;
};

// Where `node`'s transform gizmo draws its handles (the ends of its axes and its centre).
GizmoHandles handlesOf(const Scene& scene, NodeId node, const ViewPlace& place, GizmoMode mode,
                       bool local);

// The gizmo of `node`'s light, when it has one.
void drawLight(const Scene& scene, NodeId node, const ViewPlace& place, ImDrawList* draw);

}  // namespace loom::gizmo
