// The transform and light gizmos of the scene view (editor_gizmos.h).
#include "editor_gizmos.h"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtx/norm.hpp>

#include <algorithm>
#include <cmath>

namespace loom::gizmo {

namespace {

const ImU32 kAxisColors[3] = {IM_COL32(230, 70, 60, 255), IM_COL32(110, 200, 60, 255),
                              IM_COL32(60, 120, 240, 255)};
const ImU32 kActive = IM_COL32(255, 220, 60, 255);
const ImU32 kLightColor = IM_COL32(255, 235, 150, 220);
constexpr float kGrab = 7.0f;  // pixels from a handle that still grab it

ImVec2 im(glm::vec2 p) {
    return {p.x, p.y};
}

float distanceToSegment(glm::vec2 p, glm::vec2 a, glm::vec2 b) {
    glm::vec2 ab = b - a;
    float t = glm::length2(ab) > 0.0f
                  ? glm::clamp(glm::dot(p - a, ab) / glm::length2(ab), 0.0f, 1.0f)
                  : 0.0f;
    return glm::length(p - (a + ab * t));
}

// The node's world position and the world directions of its gizmo's axes.
struct Frame {
    glm::vec3 position{0.0f};
    glm::vec3 axes[3];
    float length = 1.0f;  // world length of an axis: a constant size on screen
};

Frame frameOf(const Scene& scene, NodeId node, const ViewPlace& place, bool local) {
    glm::mat4 world = scene.worldMatrix(node);
    Frame f;
    f.position = glm::vec3(world[3]);
    for (int i = 0; i < 3; ++i) {
        glm::vec3 axis(0.0f);
        axis[i] = 1.0f;
        glm::vec3 turned = glm::vec3(world * glm::vec4(axis, 0.0f));
        f.axes[i] = local && glm::length(turned) > 1e-8f ? glm::normalize(turned) : axis;
    }
    float distance = glm::length(f.position - place.view.position);
    float tanHalfFov = 1.0f / std::max(place.view.projection[1][1], 1e-4f);
    f.length = std::max(distance, 0.01f) * tanHalfFov * 0.3f;
    return f;
}

// The ring of axis i: `count` world points around the position.
std::vector<glm::vec3> ring(const Frame& f, int i, float radius, int count) {
    const glm::vec3& u = f.axes[(i + 1) % 3];
    const glm::vec3& v = f.axes[(i + 2) % 3];
    std::vector<glm::vec3> points;
    for (int k = 0; k <= count; ++k) {
        float a = 6.2831853f * float(k) / float(count);
        points.push_back(f.position + (u * std::cos(a) + v * std::sin(a)) * radius);
    }
    return points;
}

void drawPolyline(ImDrawList* draw, const ViewPlace& place, const std::vector<glm::vec3>& points,
                  ImU32 color, float thickness) {
    glm::vec2 a, b;
    for (size_t k = 0; k + 1 < points.size(); ++k)
        if (place.toScreen(points[k], a) && place.toScreen(points[k + 1], b))
            draw->AddLine(im(a), im(b), color, thickness);
}

// The point of the ring of axis i nearest to the mouse, and how far it is, in pixels.
float ringDistance(const ViewPlace& place, const Frame& f, int i, glm::vec2 mouse) {
    std::vector<glm::vec3> points = ring(f, i, f.length, 48);
    float best = 1e30f;
    glm::vec2 a, b;
    for (size_t k = 0; k + 1 < points.size(); ++k)
        if (place.toScreen(points[k], a) && place.toScreen(points[k + 1], b))
            best = std::min(best, distanceToSegment(mouse, a, b));
    return best;
}

float snapped(float value, float step, bool snap) {
    return snap ? std::round(value / step) * step : value;
}

}  // namespace

bool ViewPlace::toScreen(glm::vec3 p, glm::vec2& screen) const {
    glm::vec4 clip = view.projection * view.view * glm::vec4(p, 1.0f);
    if (clip.w <= 1e-5f) return false;
    glm::vec2 ndc = glm::vec2(clip) / clip.w;
    screen = origin + glm::vec2(ndc.x * 0.5f + 0.5f, 0.5f - ndc.y * 0.5f) * size;
    return true;
}

GizmoHandles handlesOf(const Scene& scene, NodeId node, const ViewPlace& place, GizmoMode mode,
                       bool local) {
    GizmoHandles h;
    if (node >= scene.nodes.size()) return h;
    Frame f = frameOf(scene, node, place, local);
    h.visible = place.toScreen(f.position, h.center);
    for (int i = 0; i < 3; ++i) {
        // A ring is grabbed halfway between the two axes in its plane (a point no other ring
        // passes through); an axis at its end.
        glm::vec3 between = (f.axes[(i + 1) % 3] + f.axes[(i + 2) % 3]) * 0.70710678f;
        glm::vec3 at = mode == GizmoMode::Rotate ? f.position + between * f.length
                                                 : f.position + f.axes[i] * f.length;
        h.visible = place.toScreen(at, h.axis[i]) && h.visible;
    }
    return h;
}

bool TransformGizmo::update(Scene& scene, NodeId node, const ViewPlace& place, GizmoMode mode,
                            bool local, bool snap, bool grabbable, ImDrawList* draw) {
    if (node >= scene.nodes.size()) {
        mAxis = -1;
        return false;
    }
    if (node != mNode) mAxis = -1, mNode = node;
    ImGuiIO& io = ImGui::GetIO();
    glm::vec2 mouse(io.MousePos.x, io.MousePos.y);
    Frame f = frameOf(scene, node, place, local);
    GizmoHandles h = handlesOf(scene, node, place, mode, local);
    if (!h.visible) return false;

    // Which handle is under the mouse.
    int hover = -1;
    float nearest = kGrab;
    for (int i = 0; i < 3 && grabbable && mAxis < 0; ++i) {
        float d = mode == GizmoMode::Rotate ? ringDistance(place, f, i, mouse)
                                            : distanceToSegment(mouse, h.center, h.axis[i]);
        if (d < nearest) nearest = d, hover = i;
    }
    if (grabbable && mAxis < 0 && mode == GizmoMode::Scale && glm::length(mouse - h.center) < kGrab)
        hover = 3;

    Node& n = scene.node(node);
    if (mAxis < 0 && hover >= 0 && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
        mAxis = hover;
        mMouseStart = mouse;
        mStart = n.local;
    }
    if (mAxis >= 0 && !ImGui::IsMouseDown(ImGuiMouseButton_Left)) mAxis = -1;
    if (mAxis >= 0) {
        glm::vec2 moved = mouse - mMouseStart;
        if (mode == GizmoMode::Translate) {
            glm::vec2 d = h.axis[mAxis] - h.center;
            float along = glm::length2(d) > 1.0f ? glm::dot(moved, d) / glm::length2(d) : 0.0f;
            float metres = snapped(along * f.length, kMoveSnap, snap);
            glm::vec3 world = f.axes[mAxis] * metres;
            // Into the parent's space: the node's translation is local to its parent.
            glm::mat4 parent = n.parent == kNoNode ? glm::mat4(1.0f) : scene.worldMatrix(n.parent);
            n.local.translation =
                mStart.translation + glm::vec3(glm::inverse(parent) * glm::vec4(world, 0.0f));
        } else if (mode == GizmoMode::Rotate) {
            glm::vec2 a = mMouseStart - h.center, b = mouse - h.center;
            float turn = std::atan2(a.x * b.y - a.y * b.x, glm::dot(a, b));
            // Screen y points down: a clockwise drag on screen turns clockwise as seen.
            glm::vec3 toCamera = place.view.position - f.position;
            if (glm::dot(toCamera, f.axes[mAxis]) > 0.0f) turn = -turn;
            float degrees = snapped(glm::degrees(turn), kRotateSnapDegrees, snap);
            glm::vec3 axis = local ? glm::vec3(0.0f) : f.axes[mAxis];
            if (local) axis[mAxis] = 1.0f;
            glm::quat by = glm::angleAxis(glm::radians(degrees), axis);
            // A world axis turns a child in its parent's space: the parent's turn undone
            // around it (the parent's scale left out).
            glm::quat parent(1.0f, 0.0f, 0.0f, 0.0f);
            if (n.parent != kNoNode) {
                glm::mat3 m(scene.worldMatrix(n.parent));
                for (int c = 0; c < 3; ++c)
                    if (glm::length(m[c]) > 1e-8f) m[c] = glm::normalize(m[c]);
                parent = glm::normalize(glm::quat_cast(m));
            }
            n.local.rotation =
                local ? mStart.rotation * by : glm::inverse(parent) * by * parent * mStart.rotation;
        } else {
            int axis = mAxis == 3 ? 0 : mAxis;
            glm::vec2 d = mAxis == 3 ? glm::vec2(1.0f, -1.0f) * glm::length(h.axis[0] - h.center)
                                     : h.axis[axis] - h.center;
            float along = glm::length2(d) > 1.0f ? glm::dot(moved, d) / glm::length2(d) : 0.0f;
            float factor = std::max(0.01f, snapped(1.0f + along, kScaleSnap, snap));
            n.local.scale = mStart.scale;
            if (mAxis == 3)
                n.local.scale = mStart.scale * factor;
            else
                n.local.scale[axis] = mStart.scale[axis] * factor;
        }
    }

    // Drawing, the active or hovered handle highlighted.
    int lit = mAxis >= 0 ? mAxis : hover;
    for (int i = 0; i < 3; ++i) {
        ImU32 color = lit == i ? kActive : kAxisColors[i];
        if (mode == GizmoMode::Rotate) {
            drawPolyline(draw, place, ring(f, i, f.length, 48), color, 2.5f);
            continue;
        }
        draw->AddLine(im(h.center), im(h.axis[i]), color, 3.0f);
        if (mode == GizmoMode::Translate) {
            glm::vec2 d = h.axis[i] - h.center;
            glm::vec2 side = glm::length(d) > 1e-3f ? glm::vec2(-d.y, d.x) / glm::length(d) : d;
            glm::vec2 tip = h.axis[i] + (glm::length(d) > 1e-3f ? d / glm::length(d) : d) * 12.0f;
            draw->AddTriangleFilled(im(tip), im(h.axis[i] + side * 5.0f),
                                    im(h.axis[i] - side * 5.0f), color);
        } else {
            draw->AddRectFilled(im(h.axis[i] - glm::vec2(5.0f)), im(h.axis[i] + glm::vec2(5.0f)),
                                color);
        }
    }
    if (mode == GizmoMode::Scale)
        draw->AddRectFilled(im(h.center - glm::vec2(6.0f)), im(h.center + glm::vec2(6.0f)),
                            lit == 3 ? kActive : IM_COL32(220, 220, 220, 255));
    return mAxis >= 0 || hover >= 0;
}

void drawLight(const Scene& scene, NodeId node, const ViewPlace& place, ImDrawList* draw) {
    if (node >= scene.nodes.size() || !scene.node(node).light) return;
    const Light& light = *scene.node(node).light;
    glm::mat4 world = scene.worldMatrix(node);
    glm::vec3 position(world[3]);
    glm::vec3 forward = glm::normalize(glm::vec3(world * glm::vec4(0, 0, -1, 0)));
    glm::vec3 up = glm::normalize(glm::vec3(world * glm::vec4(0, 1, 0, 0)));
    glm::vec3 right = glm::normalize(glm::cross(forward, up));
    Frame f;
    f.position = position;
    f.axes[0] = right, f.axes[1] = up, f.axes[2] = -forward;
    if (light.type == LightType::Point) {
        float range = light.range > 0.0f ? light.range : 10.0f;  // infinite: a 10 m hint
        for (int i = 0; i < 3; ++i)
            drawPolyline(draw, place, ring(f, i, range, 64), kLightColor, 1.5f);
        return;
    }
    if (light.type == LightType::Spot) {
        float range = light.range > 0.0f ? light.range : 10.0f;
        float radius = range * std::tan(light.outerConeAngle);
        Frame base = f;
        base.position = position + forward * range;
        std::vector<glm::vec3> circle = ring(base, 2, radius, 48);
        drawPolyline(draw, place, circle, kLightColor, 1.5f);
        for (int k = 0; k < 4; ++k)
            drawPolyline(draw, place, {position, circle[size_t(k * 12)]}, kLightColor, 1.5f);
        return;
    }
    // Directional: an arrow along the light's direction, its length constant on screen.
    Frame sized = frameOf(scene, node, place, true);
    float length = sized.length * 1.5f;
    glm::vec3 tip = position + forward * length;
    drawPolyline(draw, place, {position, tip}, kLightColor, 2.5f);
    for (glm::vec3 side : {right, -right, up, -up})
        drawPolyline(draw, place, {tip, tip - forward * length * 0.2f + side * length * 0.08f},
                     kLightColor, 2.5f);
}

}  // namespace loom::gizmo
