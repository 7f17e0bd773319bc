#pragma once
// The engine's scene: a node hierarchy with meshes, lights, cameras and behaviours.
// Loaded from glTF 2.0 (`loadGltfScene`) or built in code.
//
//     loom::AssetCache assets;
//     std::vector<loom::Diagnostic> problems;
//     auto scene = loom::loadGltfScene("content/scenes/lights.gltf", assets, problems);
//     loom::NodeId sun = scene->find("Sun");
//     scene->node(sun).light->intensity = 3.0f;
#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/diagnostics.h"
#include "engine/material.h"

namespace loom {

class AssetCache;

// [SECTION] Geometry
struct Vertex {
    glm::vec3 position{0.0f};
    glm::vec3 normal{0.0f, 0.0f, 1.0f};
    glm::vec4 tangent{1.0f, 0.0f, 0.0f, 1.0f};  // xyz tangent, w bitangent sign (glTF)
    glm::vec2 uv0{0.0f};
    glm::vec2 uv1{0.0f};
};

struct Bounds {
    glm::vec3 min{0.0f};
    glm::vec3 max{0.0f};
    glm::vec3 center() const { return (min + max) * 0.5f; }
    Bounds transformed(const glm::mat4& m) const;  // the AABB of the 8 moved corners
};

// Indexed triangles. `revision` grows when the vertices change, for GPU copies.
struct Mesh {
    std::string name;
    std::vector<Vertex> vertices;
    std::vector<uint32_t> indices;  // triangle list
    Bounds bounds;
    uint64_t revision = 0;

    void computeBounds();
    void generateNormals();   // smooth, area-weighted
    void generateTangents();  // per-vertex from UV0 (Lengyel), orthogonalised to the normal
};

// A UV sphere of `rings` x `segments` quads, with normals, tangents (along +U) and UVs
// (U around, V from the top): for previews and tests.
std::shared_ptr<Mesh> makeSphere(float radius, int rings, int segments);
// A cube of `size` (six faces, each with its own normals and UVs 0..1), and a square plane of
// `size` facing up (+Y): the editor's Create menu and the graph's preview meshes.
std::shared_ptr<Mesh> makeCube(float size);
std::shared_ptr<Mesh> makePlane(float size);

// [SECTION] Components
enum class LightType { Directional, Point, Spot };

// As glTF KHR_lights_punctual: intensity in candela (point, spot) or lux (directional);
// the light shines down its node's -Z axis.
struct Light {
    LightType type = LightType::Point;
    glm::vec3 color{1.0f};
    float intensity = 1.0f;
    float range = 0.0f;           // 0: infinite
    float innerConeAngle = 0.0f;  // radians, spot only
    float outerConeAngle = 0.7853982f;
    bool castShadows = true;
    int shadowResolution = 1024;
    float shadowBias = 1.0f;  // scale on the engine's default bias

    bool operator==(const Light&) const = default;
};

// The shadow map's memory (16-bit depth; a point light's is a cube of six faces): what
// limits::kShadowMapBytes budgets per scene.
size_t shadowMapBytes(const Light& light);

struct Camera {
    bool perspective = true;
    float yfov = 0.8f;         // radians
    float aspectRatio = 0.0f;  // as authored (0: none); projection() uses the viewport's
    float znear = 0.05f;
    float zfar = 0.0f;               // 0: infinite
    float xmag = 1.0f, ymag = 1.0f;  // orthographic half extents
    glm::mat4 projection(float viewportAspect) const;
    bool operator==(const Camera&) const = default;
};

// One glTF primitive drawn with one material.
struct MeshRenderer {
    std::shared_ptr<Mesh> mesh;
    std::shared_ptr<Material> material;
    bool castShadows = true;
    bool receiveShadows = true;
    int sourcePrimitive = -1;  // the glTF primitive it was loaded from (for saving)

    bool operator==(const MeshRenderer&) const = default;  // the same mesh and material objects
};

// A behaviour named in a node's `extras.behaviours`: {"type": "...", ...parameters}.
struct BehaviourSpec {
    std::string type;
    nlohmann::json parameters;

    bool operator==(const BehaviourSpec&) const = default;
};

// [SECTION] Nodes and scene
using NodeId = uint32_t;
constexpr NodeId kNoNode = 0xffffffffu;

struct Transform {
    glm::vec3 translation{0.0f};
    glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
    glm::vec3 scale{1.0f};
    glm::mat4 matrix() const;
    bool operator==(const Transform&) const = default;
};

struct Node {
    std::string name;
    int sourceIndex = -1;  // the glTF node it was loaded from (for saving); -1: made in code
    // The glTF mesh it was loaded with (for saving); -1: none, or its meshes were made in code.
    // A duplicate keeps it and gets sourceIndex -1: it is saved as a new node drawing that mesh.
    int sourceMesh = -1;
    Transform local;
    NodeId parent = kNoNode;
    std::vector<NodeId> children;
    std::vector<MeshRenderer> renderers;
    std::optional<Light> light;
    std::optional<Camera> camera;
    std::vector<BehaviourSpec> behaviours;

    // Every field equal (an undo step is a change of any); meshes and materials by object.
    bool operator==(const Node&) const = default;
};

class Scene {
public:
    std::string path;
    std::vector<Node> nodes;
    std::vector<NodeId> roots;
    glm::vec3 ambient{0.03f};  // scene `extras.ambient`, added in every Base pass

    NodeId add(Node node, NodeId parent = kNoNode);
    Node& node(NodeId id) { return nodes.at(id); }
    const Node& node(NodeId id) const { return nodes.at(id); }
    NodeId find(std::string_view name) const;  // kNoNode when absent
    glm::mat4 worldMatrix(NodeId id) const;
    NodeId firstCamera() const;  // kNoNode when the scene has none
};

// Loads `.gltf` or `.glb`. Problems are appended; returns nullptr only when nothing usable
// could be read. Meshes without normals get smooth normals, without tangents generated ones.
std::unique_ptr<Scene> loadGltfScene(const std::string& path, AssetCache& assets,
                                     std::vector<Diagnostic>& problems);

// Writes the scene back as glTF (`.gltf` with its buffers referenced, not copied), in the
// canonical layout (docs/scene-files.md): the file it was loaded from, with its key order
// and every number the scene did not change as the file wrote it, so an unchanged scene saves
// to the same bytes and an edit changes only its own lines. Loaded nodes keep their glTF node
// (name, transform, light, camera, behaviours, shadow flags and the `.mat` of their primitives
// as they are now); a source node no scene node comes from any more is deleted and every node
// index renumbered; a node with sourceIndex -1 is added (its mesh: sourceMesh, or a copy of it when
// it draws other `.mat`s, or its geometry made in code in `<stem>.editor.bin`; its light,
// camera, behaviours and children too). Atomic: written beside, then renamed, so a crash
// leaves the old or the new file. Returns false (with problems) when it cannot.
bool saveGltfScene(const Scene& scene, const std::string& path, std::vector<Diagnostic>& problems);

// The first node whose triangles the ray hits (world space), kNoNode when none; and which of
// its renderers (primitives) it hit.
struct PickHit {
    NodeId node = kNoNode;
    int primitive = -1;
};
PickHit pickPrimitive(const Scene& scene, glm::vec3 origin, glm::vec3 direction);
NodeId pickNode(const Scene& scene, glm::vec3 origin, glm::vec3 direction);

}  // namespace loom
