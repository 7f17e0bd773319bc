// Node previews (plugin/graph_preview.h): a node's subgraph compiled and validated on any
// thread; drawn on a preview mesh, framed on where the graph's vertex stage puts the mesh
// (Renderer::drawnVertices runs the real vertex stage on the GPU), on the GL context's thread.
#include "plugin/graph_preview.h"

#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>
#include <utility>

#include "graph_compiler.h"

namespace loom::plugin {

namespace {

constexpr float kFov = 0.8f;    // radians, as the thumbnails' camera
constexpr float kFill = 0.86f;  // of the field's half width the farthest vertex may reach
// Where nothing is drawn: a dark grey, so that a node that outputs black still shows its shape.
constexpr glm::vec3 kBackground{0.03f, 0.03f, 0.035f};

// Where the camera is, seen from what it looks at.
glm::vec3 lookFrom(PreviewMesh kind) {
    switch (kind) {
        case PreviewMesh::Sphere: return {0.0f, 0.0f, 1.0f};
        case PreviewMesh::Plane: return glm::normalize(glm::vec3(0.0f, 1.3f, 1.0f));
        case PreviewMesh::Cube:
        case PreviewMesh::Object: return glm::normalize(glm::vec3(0.8f, 0.65f, 1.0f));
    }
    return {0.0f, 0.0f, 1.0f};
}

}  // namespace

// [SECTION] Preview meshes
const char* previewMeshName(PreviewMesh mesh) {
    switch (mesh) {
        case PreviewMesh::Sphere: return "sphere";
        case PreviewMesh::Cube: return "cube";
        case PreviewMesh::Plane: return "plane";
        case PreviewMesh::Object: return "object";
    }
    return "sphere";
}

std::optional<PreviewMesh> previewMeshFromName(std::string_view name) {
    for (PreviewMesh mesh : kPreviewMeshes)
        if (name == previewMeshName(mesh)) return mesh;
    return std::nullopt;
}

std::shared_ptr<Mesh> objectPreviewMesh(const Scene& scene, NodeId node) {
    if (node == kNoNode || node >= static_cast<NodeId>(scene.nodes.size())) return nullptr;
    glm::mat4 world = scene.worldMatrix(node);
    world[3] = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);  // its shape and size, not where it is
    glm::mat3 linear(world), normals = glm::inverseTranspose(linear);
    auto mesh = std::make_shared<Mesh>();
    mesh->name = scene.node(node).name;
    for (const MeshRenderer& r : scene.node(node).renderers) {
        if (!r.mesh) continue;
        auto first = static_cast<uint32_t>(mesh->vertices.size());
        for (Vertex v : r.mesh->vertices) {
            v.position = linear * v.position;
            v.normal = glm::normalize(normals * v.normal);
            v.tangent = glm::vec4(glm::normalize(linear * glm::vec3(v.tangent)), v.tangent.w);
            mesh->vertices.push_back(v);
        }
        for (uint32_t i : r.mesh->indices) mesh->indices.push_back(first + i);
    }
    if (mesh->vertices.empty()) return nullptr;
    mesh->computeBounds();
    return mesh;
}

// [SECTION] Building
bool PreviewBuild::ok() const {
    return effect.ok() && parsed && compiled && !hasErrors(problems);
}

PreviewBuild buildPreview(const sg::Graph& graph, const sg::NodeLibrary& library,
                          const PreviewRequest& request, const std::string& key, unsigned threads) {
    PreviewBuild built;
    built.request = request;
    sg::CompilerOptions options;
    options.name = "preview";
    options.preview = request.node;
    options.previewOutput = request.output;
    options.previewLit = request.lit;
    built.effect = sg::compileGraph(graph, library, options);
    if (!built.effect.ok()) return built;
    ValidatedEffect validated = validateEffect(built.effect, key, threads);
    built.compiled = std::move(validated.compiled);
    built.parsed = std::move(validated.parsed);
    built.problems = std::move(validated.problems);
    return built;
}

// [SECTION] Drawing
PreviewStage::PreviewStage()
    : mSphere(makeSphere(1.0f, 24, 32)), mCube(makeCube(1.6f)), mPlane(makePlane(2.0f)) {
    mScene.ambient = glm::vec3(0.08f);
    Node object;
    object.name = "Preview";
    object.renderers.push_back({mSphere, nullptr, false, false});
    mObject = mScene.add(std::move(object));
    Node light;
    light.name = "Light";
    Light sun;
    sun.type = LightType::Directional;
    sun.intensity = 3.0f;
    sun.castShadows = false;
    light.light = sun;
    mLight = mScene.add(std::move(light));
}

void PreviewStage::setMesh(PreviewMesh kind, std::shared_ptr<Mesh> object) {
    mKind = kind == PreviewMesh::Object && !object ? PreviewMesh::Sphere : kind;
    std::shared_ptr<Mesh> mesh = mKind == PreviewMesh::Cube     ? mCube
                                 : mKind == PreviewMesh::Plane  ? mPlane
                                 : mKind == PreviewMesh::Object ? std::move(object)
                                                                : mSphere;
    mScene.node(mObject).renderers[0].mesh = std::move(mesh);
}

const std::shared_ptr<Mesh>& PreviewStage::drawnMesh() const {
    return mScene.node(mObject).renderers[0].mesh;
}

void PreviewStage::apply(AssetCache& assets, const PreviewBuild& build, const std::string& key,
                         const std::filesystem::path& materialFile, Material& material,
                         std::vector<Diagnostic>& problems) {
    material.effect =
        assets.generatedEffect(key, build.effect.text, {}, build.compiled, build.parsed);
    // The `.mat` "properties" format, read as the asset cache reads a material file.
    setMaterialValues(material, build.effect.textures, materialFile.string(), assets, problems);
}

View PreviewStage::frame(Renderer& renderer, const Material& material) const {
    const Mesh& mesh = *drawnMesh();
    std::vector<glm::vec3> points = renderer.drawnVertices(mesh, material, glm::mat4(1.0f));
    if (points.empty())
        for (const Vertex& v : mesh.vertices) points.push_back(v.position);
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (const glm::vec3& p : points) lo = glm::min(lo, p), hi = glm::max(hi, p);
    glm::vec3 center = points.empty() ? glm::vec3(0.0f) : (lo + hi) * 0.5f;
    glm::vec3 back = lookFrom(mKind);
    glm::vec3 right = glm::normalize(glm::cross(glm::vec3(0, 1, 0), back));
    glm::vec3 up = glm::cross(back, right);
    // A vertex at (x, y) across the view and z towards the camera is inside the field when
    // max(|x|, |y|) <= t (d - z), with the camera at distance d: the nearest d that holds
    // them all.
    float t = std::tan(kFov * 0.5f) * kFill, distance = 1e-3f;
    for (const glm::vec3& p : points) {
        glm::vec3 q = p - center;
        float across = std::max(std::abs(glm::dot(q, right)), std::abs(glm::dot(q, up)));
        distance = std::max(distance, across / t + glm::dot(q, back));
    }
    float nearest = distance, farthest = 0.0f;
    for (const glm::vec3& p : points) {
        float depth = distance - glm::dot(p - center, back);
        nearest = std::min(nearest, depth);
        farthest = std::max(farthest, depth);
    }
    View view;
    view.position = center + back * distance;
    view.view = glm::lookAt(view.position, center, up);
    view.projection = glm::perspective(kFov, 1.0f, std::max(nearest * 0.5f, distance * 1e-4f),
                                       farthest * 1.5f + 1e-3f);
    return view;
}

FrameStats PreviewStage::draw(Renderer& renderer, const std::shared_ptr<Material>& material,
                              const View& view, RenderTarget& target) {
    // The light comes from the upper left of the view, towards its centre and away from it.
    glm::mat3 camera(glm::inverse(view.view));
    glm::vec3 shines = glm::normalize(camera * glm::vec3(2.0f, -3.0f, -3.0f));
    mScene.node(mLight).local.rotation = glm::quatLookAt(shines, camera[1]);
    mScene.node(mObject).renderers[0].material = material;
    glm::vec3 clear = std::exchange(renderer.clearColor, kBackground);
    FrameStats stats = renderer.render(mScene, view, target);
    renderer.clearColor = clear;
    return stats;
}

}  // namespace loom::plugin
