// Geometry, cameras, transforms and the scene graph: everything in scene.h but the glTF loader.
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "engine/scene.h"

namespace loom {

// [SECTION] Bounds and meshes
Bounds Bounds::transformed(const glm::mat4& m) const {
    Bounds out{glm::vec3(std::numeric_limits<float>::max()),
               glm::vec3(std::numeric_limits<float>::lowest())};
    for (int corner = 0; corner < 8; ++corner) {
        glm::vec3 p((corner & 1) ? max.x : min.x, (corner & 2) ? max.y : min.y,
                    (corner & 4) ? max.z : min.z);
        glm::vec3 moved = glm::vec3(m * glm::vec4(p, 1.0f));
        out.min = glm::min(out.min, moved);
        out.max = glm::max(out.max, moved);
    }
    return out;
}

void Mesh::computeBounds() {
    if (vertices.empty()) {
        bounds = Bounds{};
        return;
    }
    bounds = Bounds{vertices[0].position, vertices[0].position};
    for (const Vertex& v : vertices) {
        bounds.min = glm::min(bounds.min, v.position);
        bounds.max = glm::max(bounds.max, v.position);
    }
}

namespace {

// Calls f(a, b, c) for every triangle whose three indices are in range.
template <typename F>
void forEachTriangle(const Mesh& mesh, F&& f) {
    const size_t n = mesh.vertices.size();
    for (size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
        uint32_t a = mesh.indices[i], b = mesh.indices[i + 1], c = mesh.indices[i + 2];
        if (a < n && b < n && c < n) f(a, b, c);
    }
}

// Some unit vector perpendicular to n.
glm::vec3 anyPerpendicular(glm::vec3 n) {
    glm::vec3 axis = std::abs(n.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
    return glm::normalize(glm::cross(glm::cross(n, axis), n));
}

}  // namespace

void Mesh::generateNormals() {
    std::vector<glm::vec3> sums(vertices.size(), glm::vec3(0.0f));
    forEachTriangle(*this, [&](uint32_t a, uint32_t b, uint32_t c) {
        // The unnormalised cross product is twice the area: larger faces weigh more.
        glm::vec3 p0 = vertices[a].position;
        glm::vec3 n = glm::cross(vertices[b].position - p0, vertices[c].position - p0);
        sums[a] += n;
        sums[b] += n;
        sums[c] += n;
    });
    for (size_t i = 0; i < vertices.size(); ++i) {
        float length = glm::length(sums[i]);
        vertices[i].normal = length > 1e-20f ? sums[i] / length : glm::vec3(0, 0, 1);
    }
    ++revision;
}

void Mesh::generateTangents() {
    std::vector<glm::vec3> uDirs(vertices.size(), glm::vec3(0.0f));
    std::vector<glm::vec3> vDirs(vertices.size(), glm::vec3(0.0f));
    forEachTriangle(*this, [&](uint32_t a, uint32_t b, uint32_t c) {
        // Lengyel, "Computing Tangent Space Basis Vectors for an Arbitrary Mesh".
        glm::vec3 e1 = vertices[b].position - vertices[a].position;
        glm::vec3 e2 = vertices[c].position - vertices[a].position;
        glm::vec2 d1 = vertices[b].uv0 - vertices[a].uv0;
        glm::vec2 d2 = vertices[c].uv0 - vertices[a].uv0;
        float det = d1.x * d2.y - d2.x * d1.y;
        if (std::abs(det) < 1e-12f) return;
        glm::vec3 sdir = (e1 * d2.y - e2 * d1.y) / det;
        glm::vec3 tdir = (e2 * d1.x - e1 * d2.x) / det;
        for (uint32_t i : {a, b, c}) {
            uDirs[i] += sdir;
            vDirs[i] += tdir;
        }
    });
    for (size_t i = 0; i < vertices.size(); ++i) {
        glm::vec3 n = vertices[i].normal;
        glm::vec3 t = uDirs[i] - n * glm::dot(n, uDirs[i]);
        float length = glm::length(t);
        t = length > 1e-12f ? t / length : anyPerpendicular(n);
        // glTF's V runs down the image, while its bitangent cross(N, T) * w points up it (the
        // normal map's +Y), so the handedness is measured against -dP/dV.
        float w = glm::dot(glm::cross(n, t), -vDirs[i]) < 0.0f ? -1.0f : 1.0f;
        vertices[i].tangent = glm::vec4(t, w);
    }
    ++revision;
}

// [SECTION] Camera and transform
glm::mat4 Camera::projection(float viewportAspect) const {
    // The image's shape wins over the authored aspectRatio (as in Unity, Godot and Blender's
    // viewport): a 16:9 camera rendered into a square image is not stretched.
    float aspect = viewportAspect;
    if (!(aspect > 0.0f)) aspect = 1.0f;
    if (!perspective) {
        float farPlane = zfar > znear ? zfar : znear + 1000.0f;
        return glm::ortho(-xmag, xmag, -ymag, ymag, znear, farPlane);
    }
    float nearPlane = znear > 0.0f ? znear : 0.05f;
    if (zfar <= 0.0f) return glm::infinitePerspective(yfov, aspect, nearPlane);
    return glm::perspective(yfov, aspect, nearPlane, zfar);
}

glm::mat4 Transform::matrix() const {
    glm::mat4 m = glm::translate(glm::mat4(1.0f), translation) * glm::mat4_cast(rotation);
    return glm::scale(m, scale);
}

// [SECTION] Scene
size_t shadowMapBytes(const Light& light) {
    size_t side = size_t(std::clamp(light.shadowResolution, 16, 8192));
    return side * side * 2 * (light.type == LightType::Point ? 6 : 1);
}

NodeId Scene::add(Node node, NodeId parent) {
    assert(parent == kNoNode || parent < nodes.size());
    if (parent != kNoNode && parent >= nodes.size()) parent = kNoNode;
    const NodeId id = NodeId(nodes.size());
    node.parent = parent;
    node.children.clear();
    nodes.push_back(std::move(node));
    if (parent == kNoNode)
        roots.push_back(id);
    else
        nodes[parent].children.push_back(id);
    return id;
}

NodeId Scene::find(std::string_view name) const {
    for (size_t i = 0; i < nodes.size(); ++i)
        if (nodes[i].name == name) return NodeId(i);
    return kNoNode;
}

glm::mat4 Scene::worldMatrix(NodeId id) const {
    glm::mat4 world(1.0f);
    // The step limit guards against a parent cycle made by hand-edited nodes.
    for (size_t steps = 0; id < nodes.size() && steps <= nodes.size(); ++steps) {
        world = nodes[id].local.matrix() * world;
        id = nodes[id].parent;
    }
    return world;
}

NodeId Scene::firstCamera() const {
    for (size_t i = 0; i < nodes.size(); ++i)
        if (nodes[i].camera) return NodeId(i);
    return kNoNode;
}

std::shared_ptr<Mesh> makeSphere(float radius, int rings, int segments) {
    auto mesh = std::make_shared<Mesh>();
    mesh->name = "sphere";
    const float pi = 3.14159265358979f;
    for (int r = 0; r <= rings; ++r)
        for (int s = 0; s <= segments; ++s) {
            float theta = pi * float(r) / float(rings),
                  phi = 2.0f * pi * float(s) / float(segments);
            glm::vec3 n(std::sin(theta) * std::cos(phi), std::cos(theta),
                        std::sin(theta) * std::sin(phi));
            Vertex v;
            v.position = radius * n;
            v.normal = n;
            v.tangent = glm::vec4(-std::sin(phi), 0.0f, std::cos(phi), 1.0f);
            v.uv0 = {float(s) / float(segments), float(r) / float(rings)};
            mesh->vertices.push_back(v);
        }
    for (int r = 0; r < rings; ++r)
        for (int s = 0; s < segments; ++s) {
            uint32_t a = uint32_t(r * (segments + 1) + s), b = a + uint32_t(segments) + 1;
            mesh->indices.insert(mesh->indices.end(), {a, a + 1, b, a + 1, b + 1, b});
        }
    mesh->computeBounds();
    return mesh;
}

namespace {

// A quad of two triangles facing `normal`, its corners `origin`, +u, +u+v, +v (counter-
// clockwise seen from the front), UVs 0..1 along u and v.
void addQuad(Mesh& mesh, glm::vec3 origin, glm::vec3 u, glm::vec3 v) {
    glm::vec3 normal = glm::normalize(glm::cross(u, v));
    glm::vec4 tangent(glm::normalize(u), 1.0f);
    const uint32_t first = uint32_t(mesh.vertices.size());
    const glm::vec2 uvs[] = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
    const glm::vec3 corners[] = {origin, origin + u, origin + u + v, origin + v};
    for (int i = 0; i < 4; ++i) {
        Vertex vertex;
        vertex.position = corners[i];
        vertex.normal = normal;
        vertex.tangent = tangent;
        vertex.uv0 = uvs[i];
        mesh.vertices.push_back(vertex);
    }
    mesh.indices.insert(mesh.indices.end(),
                        {first, first + 1, first + 2, first, first + 2, first + 3});
}

}  // namespace

std::shared_ptr<Mesh> makeCube(float size) {
    auto mesh = std::make_shared<Mesh>();
    mesh->name = "cube";
    const float h = size * 0.5f;
    const glm::vec3 x(size, 0, 0), y(0, size, 0), z(0, 0, size);
    addQuad(*mesh, {-h, -h, h}, x, y);   // +Z
    addQuad(*mesh, {h, -h, -h}, -x, y);  // -Z
    addQuad(*mesh, {h, -h, h}, -z, y);   // +X
    addQuad(*mesh, {-h, -h, -h}, z, y);  // -X
    addQuad(*mesh, {-h, h, h}, x, -z);   // +Y
    addQuad(*mesh, {-h, -h, -h}, x, z);  // -Y
    mesh->computeBounds();
    return mesh;
}

std::shared_ptr<Mesh> makePlane(float size) {
    auto mesh = std::make_shared<Mesh>();
    mesh->name = "plane";
    const float h = size * 0.5f;
    addQuad(*mesh, {-h, 0, h}, {size, 0, 0}, {0, 0, -size});
    mesh->computeBounds();
    return mesh;
}

}  // namespace loom
