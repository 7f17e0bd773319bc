// Meshes, cameras, the scene graph and the glTF loader (engine/scene/src: mesh.cpp, gltf/).
#include <gtest/gtest.h>

#include <unistd.h>
#include "test_files.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include "engine/assets.h"
#include "engine/scene.h"

namespace fs = std::filesystem;
using Json = nlohmann::json;
using namespace loom;

namespace {

// [SECTION] Helpers
using loom::test::testDir;

std::string base64(const std::vector<uint8_t>& bytes) {
    static const char* kDigits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (size_t i = 0; i < bytes.size(); i += 3) {
        uint32_t n = uint32_t(bytes[i]) << 16;
        if (i + 1 < bytes.size()) n |= uint32_t(bytes[i + 1]) << 8;
        if (i + 2 < bytes.size()) n |= bytes[i + 2];
        out += kDigits[(n >> 18) & 63];
        out += kDigits[(n >> 12) & 63];
        out += i + 1 < bytes.size() ? kDigits[(n >> 6) & 63] : '=';
        out += i + 2 < bytes.size() ? kDigits[n & 63] : '=';
    }
    return out;
}

using loom::test::codeMultiset;
using loom::test::describe;

bool near(glm::vec3 a, glm::vec3 b, float eps = 1e-4f) {
    return glm::length(a - b) < eps;
}

// A glTF document under construction, with one binary buffer.
class TestGltf {
public:
    Json doc = {{"asset", {{"version", "2.0"}}},
                {"scene", 0},
                {"scenes", Json::array({Json{{"nodes", Json::array()}}})},
                {"nodes", Json::array()},
                {"meshes", Json::array()},
                {"accessors", Json::array()},
                {"bufferViews", Json::array()}};
    std::vector<uint8_t> bin;

    int view(const void* data, size_t size, size_t stride = 0) {
        while (bin.size() % 4) bin.push_back(0);
        Json v = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", size}};
        if (stride) v["byteStride"] = stride;
        bin.insert(bin.end(), static_cast<const uint8_t*>(data),
                   static_cast<const uint8_t*>(data) + size);
        return push("bufferViews", v);
    }
    int accessor(int bufferView, int componentType, const std::string& type, size_t count,
                 size_t byteOffset = 0, bool normalized = false) {
        Json a = {{"bufferView", bufferView},
                  {"componentType", componentType},
                  {"type", type},
                  {"count", count},
                  {"byteOffset", byteOffset}};
        if (normalized) a["normalized"] = true;
        return push("accessors", a);
    }
    // With min and max, as a valid glTF has them (for POSITION it must: gltf.bounds).
    int floats(const std::vector<float>& v, const std::string& type, int width) {
        int index = accessor(view(v.data(), v.size() * 4), 5126, type, v.size() / width);
        Json& a = doc["accessors"][size_t(index)];
        for (size_t c = 0; c < size_t(width); ++c) {
            float lo = v[c], hi = v[c];
            for (size_t i = c; i < v.size(); i += size_t(width))
                lo = std::min(lo, v[i]), hi = std::max(hi, v[i]);
            a["min"].push_back(lo);
            a["max"].push_back(hi);
        }
        return index;
    }
    int indices(const std::vector<uint16_t>& v) {
        return accessor(view(v.data(), v.size() * 2), 5123, "SCALAR", v.size());
    }
    int mesh(Json primitive) { return push("meshes", {{"primitives", Json::array({primitive})}}); }
    int node(Json n, bool root = true) {
        int index = push("nodes", n);
        if (root) doc["scenes"][0]["nodes"].push_back(index);
        return index;
    }
    int push(const std::string& key, Json value) {
        doc[key].push_back(std::move(value));
        return int(doc[key].size()) - 1;
    }
    // The document without its empty lists (glTF allows none: gltf.required).
    Json withoutEmptyLists() const {
        Json d = doc;
        for (const char* key : {"nodes", "meshes", "accessors", "bufferViews"})
            if (d[key].empty()) d.erase(key);
        return d;
    }
    Json finished() const {
        Json d = withoutEmptyLists();
        if (bin.empty()) return d;
        d["buffers"] =
            Json::array({{{"byteLength", bin.size()},
                          {"uri", "data:application/octet-stream;base64," + base64(bin)}}});
        return d;
    }
    std::string write(const std::string& name) const {
        fs::path path = testDir() / name;
        std::ofstream(path) << finished().dump(1);
        return path.string();
    }
    std::string writeGlb(const std::string& name) const {
        Json d = withoutEmptyLists();
        d["buffers"] = Json::array({{{"byteLength", bin.size()}}});
        std::string json = d.dump();
        while (json.size() % 4) json += ' ';
        std::vector<uint8_t> body = bin;
        while (body.size() % 4) body.push_back(0);
        std::vector<uint8_t> glb;
        auto u32 = [&glb](uint32_t v) {
            for (int i = 0; i < 4; ++i) glb.push_back(uint8_t(v >> (8 * i)));
        };
        glb.insert(glb.end(), {'g', 'l', 'T', 'F'});
        u32(2);
        u32(uint32_t(12 + 8 + json.size() + 8 + body.size()));
        u32(uint32_t(json.size()));
        glb.insert(glb.end(), {'J', 'S', 'O', 'N'});
        glb.insert(glb.end(), json.begin(), json.end());
        u32(uint32_t(body.size()));
        glb.insert(glb.end(), {'B', 'I', 'N', 0});
        glb.insert(glb.end(), body.begin(), body.end());
        fs::path path = testDir() / name;
        std::ofstream(path, std::ios::binary)
            .write(reinterpret_cast<const char*>(glb.data()), std::streamsize(glb.size()));
        return path.string();
    }
};

// A unit quad in the XY plane facing +Z, UVs glTF-style (v = 0 at the top, +Y).
const std::vector<float> kQuadPositions = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
const std::vector<float> kQuadUvs = {0, 1, 1, 1, 1, 0, 0, 0};
const std::vector<uint16_t> kQuadIndices = {0, 1, 2, 0, 2, 3};

struct Loaded {
    std::unique_ptr<Scene> scene;
    std::vector<Diagnostic> problems;
};

Loaded load(const std::string& path, AssetCache& assets) {
    Loaded out;
    out.scene = loadGltfScene(path, assets, out.problems);
    return out;
}

const Mesh& onlyMesh(const Scene& scene, const std::string& node) {
    NodeId id = scene.find(node);
    EXPECT_NE(id, kNoNode) << node;
    EXPECT_EQ(scene.node(id).renderers.size(), 1u) << node;
    return *scene.node(id).renderers.at(0).mesh;
}

}  // namespace

// [SECTION] Meshes, cameras, transforms
TEST(MeshTest, TransformedBoundsContainEveryMovedCorner) {
    Bounds b{{-1, -2, -3}, {1, 2, 3}};
    glm::mat4 m = glm::rotate(glm::translate(glm::mat4(1), {10, 0, 0}), glm::radians(90.0f),
                              glm::vec3(0, 0, 1));
    Bounds t = b.transformed(m);
    EXPECT_TRUE(near(t.min, {8, -1, -3})) << t.min.x << " " << t.min.y << " " << t.min.z;
    EXPECT_TRUE(near(t.max, {12, 1, 3}));
    EXPECT_TRUE(near(t.center(), {10, 0, 0}));
}

TEST(MeshTest, ComputeBoundsCoversAllVertices) {
    Mesh mesh;
    for (glm::vec3 p : {glm::vec3(1, 5, -2), glm::vec3(-3, 0, 4), glm::vec3(0, -1, 0)})
        mesh.vertices.push_back(Vertex{p});
    mesh.computeBounds();
    EXPECT_TRUE(near(mesh.bounds.min, {-3, -1, -2}));
    EXPECT_TRUE(near(mesh.bounds.max, {1, 5, 4}));
}

TEST(MeshTest, GeneratedNormalsAreAreaWeighted) {
    // Vertex 0 is shared by a large triangle facing +Z and a small one facing +X.
    Mesh mesh;
    for (glm::vec3 p : {glm::vec3(0, 0, 0), glm::vec3(4, 0, 0), glm::vec3(0, 4, 0),
                        glm::vec3(0, 1, 0), glm::vec3(0, 0, -1)})
        mesh.vertices.push_back(Vertex{p});
    mesh.indices = {0, 1, 2, 0, 4, 3};
    mesh.generateNormals();
    glm::vec3 n = mesh.vertices[0].normal;
    EXPECT_NEAR(glm::length(n), 1.0f, 1e-5f);
    EXPECT_NEAR(n.z / n.x, 16.0f, 1e-3f);  // areas 8 and 0.5
    EXPECT_TRUE(near(mesh.vertices[1].normal, {0, 0, 1}));
    EXPECT_TRUE(near(mesh.vertices[4].normal, {1, 0, 0}));
}

TEST(MeshTest, TangentFollowsPlusUAndIsPerpendicularToTheNormal) {
    Mesh mesh;
    for (size_t i = 0; i < 4; ++i) {
        Vertex v;
        v.position = glm::vec3(kQuadPositions[i * 3], kQuadPositions[i * 3 + 1], 0);
        v.normal = glm::normalize(glm::vec3(0.2f, 0, 1));  // not quite the face normal
        v.uv0 = glm::vec2(kQuadUvs[i * 2], kQuadUvs[i * 2 + 1]);
        mesh.vertices.push_back(v);
    }
    mesh.indices.assign(kQuadIndices.begin(), kQuadIndices.end());
    mesh.generateTangents();
    for (const Vertex& v : mesh.vertices) {
        glm::vec3 t(v.tangent);
        EXPECT_NEAR(glm::dot(t, v.normal), 0.0f, 1e-5f);
        EXPECT_NEAR(glm::length(t), 1.0f, 1e-5f);
        EXPECT_GT(glm::dot(t, glm::vec3(1, 0, 0)), 0.97f);
        // glTF: bitangent = cross(N, T) * w points up the image (-V), here +Y.
        EXPECT_GT(glm::dot(glm::cross(v.normal, t) * v.tangent.w, glm::vec3(0, 1, 0)), 0.9f);
    }
}

TEST(MeshTest, MirroredUvsFlipTheHandedness) {
    Mesh mesh;
    for (size_t i = 0; i < 4; ++i) {
        Vertex v;
        v.position = glm::vec3(kQuadPositions[i * 3], kQuadPositions[i * 3 + 1], 0);
        v.uv0 = glm::vec2(kQuadUvs[i * 2], 1.0f - kQuadUvs[i * 2 + 1]);  // V flipped
        mesh.vertices.push_back(v);
    }
    mesh.indices.assign(kQuadIndices.begin(), kQuadIndices.end());
    mesh.generateTangents();
    EXPECT_EQ(mesh.vertices[0].tangent.w, -1.0f);
    EXPECT_GT(mesh.vertices[0].tangent.x, 0.99f);
}

TEST(MeshTest, DegenerateUvsGiveSomePerpendicularTangent) {
    Mesh mesh;
    for (glm::vec3 p : {glm::vec3(0, 0, 0), glm::vec3(1, 0, 0), glm::vec3(0, 1, 0)}) {
        Vertex v{p};
        v.normal = glm::vec3(0, 0, 1);
        mesh.vertices.push_back(v);  // every UV is (0, 0)
    }
    mesh.indices = {0, 1, 2};
    mesh.generateTangents();
    for (const Vertex& v : mesh.vertices) {
        EXPECT_NEAR(glm::length(glm::vec3(v.tangent)), 1.0f, 1e-5f);
        EXPECT_NEAR(glm::dot(glm::vec3(v.tangent), v.normal), 0.0f, 1e-5f);
    }
}

TEST(MeshTest, OutOfRangeIndicesAreIgnoredByGenerators) {
    Mesh mesh;
    mesh.vertices.resize(3);
    mesh.indices = {0, 1, 7};
    mesh.generateNormals();
    mesh.generateTangents();
    EXPECT_TRUE(near(mesh.vertices[0].normal, {0, 0, 1}));
}

TEST(CameraTest, PerspectiveWithAndWithoutFarPlane) {
    Camera camera;
    camera.yfov = glm::radians(90.0f);
    camera.znear = 0.5f;
    glm::mat4 infinite = camera.projection(2.0f);
    EXPECT_NEAR(infinite[0][0], 0.5f, 1e-5f);  // 1 / (aspect * tan(fov / 2))
    EXPECT_NEAR(infinite[1][1], 1.0f, 1e-5f);
    EXPECT_NEAR(infinite[2][2], -1.0f, 1e-5f);
    // The near plane maps to -1 in OpenGL clip space.
    glm::vec4 p = infinite * glm::vec4(0, 0, -0.5f, 1);
    EXPECT_NEAR(p.z / p.w, -1.0f, 1e-5f);
    camera.zfar = 10.0f;
    camera.aspectRatio = 1.0f;  // the glTF's authored shape: the viewport's shape wins
    glm::mat4 finite = camera.projection(2.0f);
    EXPECT_NEAR(finite[0][0], 0.5f, 1e-5f);
    glm::vec4 f = finite * glm::vec4(0, 0, -10.0f, 1);
    EXPECT_NEAR(f.z / f.w, 1.0f, 1e-5f);
}

TEST(CameraTest, Orthographic) {
    Camera camera;
    camera.perspective = false;
    camera.xmag = 4;
    camera.ymag = 2;
    camera.znear = 1;
    camera.zfar = 11;
    glm::vec4 p = camera.projection(1.0f) * glm::vec4(4, -2, -11, 1);
    EXPECT_TRUE(near(glm::vec3(p), {1, -1, 1}));
}

TEST(TransformTest, MatrixScalesThenRotatesThenTranslates) {
    Transform t;
    t.translation = {1, 2, 3};
    t.rotation = glm::angleAxis(glm::radians(90.0f), glm::vec3(0, 0, 1));
    t.scale = {2, 2, 2};
    glm::vec3 p = glm::vec3(t.matrix() * glm::vec4(1, 0, 0, 1));
    EXPECT_TRUE(near(p, {1, 4, 3}));
}

TEST(SceneTest, AddFindWorldMatrixAndFirstCamera) {
    Scene scene;
    Node root;
    root.name = "Root";
    root.local.translation = {0, 5, 0};
    NodeId r = scene.add(root);
    Node child;
    child.name = "Child";
    child.local.translation = {1, 0, 0};
    child.camera = Camera{};
    NodeId c = scene.add(child, r);
    EXPECT_EQ(scene.roots, std::vector<NodeId>{r});
    EXPECT_EQ(scene.node(r).children, std::vector<NodeId>{c});
    EXPECT_EQ(scene.node(c).parent, r);
    EXPECT_EQ(scene.find("Child"), c);
    EXPECT_EQ(scene.find("Nobody"), kNoNode);
    EXPECT_EQ(scene.firstCamera(), c);
    EXPECT_TRUE(near(glm::vec3(scene.worldMatrix(c)[3]), {1, 5, 0}));
    EXPECT_EQ(Scene{}.firstCamera(), kNoNode);
}

// [SECTION] glTF: geometry
TEST(GltfTest, HierarchyTransformsCompose) {
    TestGltf g;
    int mesh = g.mesh({{"attributes", {{"POSITION", g.floats(kQuadPositions, "VEC3", 3)}}},
                       {"indices", g.indices(kQuadIndices)}});
    // Parent: translate (10, 0, 0), rotate 90 degrees about +Z. Child: a matrix scaling by 2
    // and moving (1, 0, 0). Grandchild: TRS scale 3.
    float s = std::sqrt(0.5f);
    int grandchild = g.node({{"name", "Grandchild"}, {"scale", {3, 3, 3}}, {"mesh", mesh}}, false);
    int child = g.node(
        {{"matrix", {2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 1, 0, 0, 1}}, {"children", {grandchild}}},
        false);
    g.node({{"name", "Parent"},
            {"translation", {10, 0, 0}},
            {"rotation", {0, 0, s, s}},
            {"children", {child}}});
    AssetCache assets;
    auto [scene, problems] = load(g.write("hierarchy.gltf"), assets);
    ASSERT_TRUE(scene) << describe(problems);
    EXPECT_TRUE(problems.empty()) << describe(problems);
    ASSERT_EQ(scene->nodes.size(), 3u);
    NodeId c = scene->find("Node 1");  // unnamed: "Node <glTF index>"
    ASSERT_NE(c, kNoNode);
    EXPECT_TRUE(near(scene->node(c).local.scale, {2, 2, 2}));
    NodeId gc = scene->find("Grandchild");
    EXPECT_EQ(scene->node(gc).parent, c);
    EXPECT_EQ(scene->node(c).parent, scene->find("Parent"));
    glm::vec3 p = glm::vec3(scene->worldMatrix(gc) * glm::vec4(1, 0, 0, 1));
    // (1,0,0) *3 -> (3,0,0) *2 +(1,0,0) -> (7,0,0) rotated -> (0,7,0) + (10,0,0).
    EXPECT_TRUE(near(p, {10, 7, 0})) << p.x << " " << p.y << " " << p.z;
}

TEST(GltfTest, InterleavedStridesAndNormalizedComponents) {
    // Per vertex, 20 bytes: position as 3 shorts (not normalized) + pad, UV as 2 normalized
    // unsigned bytes + pad, normal as 3 normalized bytes + 5 spare bytes.
    struct Packed {
        int16_t position[3];
        int16_t pad0;
        uint8_t uv[2];
        uint8_t pad1[2];
        int8_t normal[3];
        int8_t pad2[5];
    };
    static_assert(sizeof(Packed) == 20);
    std::vector<Packed> v(3);
    int16_t pos[3][3] = {{0, 0, 0}, {4, 0, 0}, {0, 2, 0}};
    for (int i = 0; i < 3; ++i) {
        std::memcpy(v[i].position, pos[i], sizeof(pos[i]));
        v[i].uv[0] = uint8_t(i * 127);
        v[i].uv[1] = 255;
        v[i].normal[0] = 0;
        v[i].normal[1] = -127;  // -1: normalized signed bytes
        v[i].normal[2] = 0;
    }
    TestGltf g;
    int view = g.view(v.data(), v.size() * sizeof(Packed), sizeof(Packed));
    Json attributes = {{"POSITION", g.accessor(view, 5122, "VEC3", 3, 0)},
                       {"TEXCOORD_0", g.accessor(view, 5121, "VEC2", 3, 8, true)},
                       {"NORMAL", g.accessor(view, 5120, "VEC3", 3, 12, true)}};
    g.doc["accessors"][0]["min"] = {0, 0, 0};  // POSITION: stored shorts
    g.doc["accessors"][0]["max"] = {4, 2, 0};
    g.node({{"name", "Packed"}, {"mesh", g.mesh({{"attributes", attributes}})}});
    AssetCache assets;
    auto [scene, problems] = load(g.write("interleaved.gltf"), assets);
    ASSERT_TRUE(scene) << describe(problems);
    EXPECT_TRUE(problems.empty()) << describe(problems);
    const Mesh& mesh = onlyMesh(*scene, "Packed");
    ASSERT_EQ(mesh.vertices.size(), 3u);
    EXPECT_TRUE(near(mesh.vertices[1].position, {4, 0, 0}));
    EXPECT_TRUE(near(mesh.vertices[2].position, {0, 2, 0}));
    EXPECT_NEAR(mesh.vertices[1].uv0.x, 127.0f / 255.0f, 1e-5f);
    EXPECT_NEAR(mesh.vertices[2].uv0.y, 1.0f, 1e-5f);
    EXPECT_TRUE(near(mesh.vertices[0].normal, {0, -1, 0}));
    EXPECT_EQ(mesh.indices, (std::vector<uint32_t>{0, 1, 2}));  // generated
    EXPECT_TRUE(near(mesh.bounds.max, {4, 2, 0}));
}

TEST(GltfTest, MissingNormalsAndTangentsAreGenerated) {
    TestGltf g;
    Json attributes = {{"POSITION", g.floats(kQuadPositions, "VEC3", 3)},
                       {"TEXCOORD_0", g.floats(kQuadUvs, "VEC2", 2)}};
    g.node({{"name", "Plane"},
            {"mesh", g.mesh({{"attributes", attributes}, {"indices", g.indices(kQuadIndices)}})}});
    AssetCache assets;
    auto [scene, problems] = load(g.write("plane.gltf"), assets);
    ASSERT_TRUE(scene) << describe(problems);
    EXPECT_TRUE(problems.empty()) << describe(problems);
    for (const Vertex& v : onlyMesh(*scene, "Plane").vertices) {
        EXPECT_TRUE(near(v.normal, {0, 0, 1}));
        glm::vec3 t(v.tangent);
        EXPECT_NEAR(glm::dot(t, v.normal), 0.0f, 1e-5f);
        EXPECT_TRUE(near(t, {1, 0, 0}));  // +U
        EXPECT_EQ(v.tangent.w, 1.0f);
    }
}

TEST(GltfTest, GivenTangentsAreKept) {
    TestGltf g;
    std::vector<float> normals = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
    std::vector<float> tangents = {0, 1, 0, -1, 0, 1, 0, -1, 0, 1, 0, -1, 0, 1, 0, -1};
    Json attributes = {{"POSITION", g.floats(kQuadPositions, "VEC3", 3)},
                       {"NORMAL", g.floats(normals, "VEC3", 3)},
                       {"TANGENT", g.floats(tangents, "VEC4", 4)},
                       {"TEXCOORD_0", g.floats(kQuadUvs, "VEC2", 2)},
                       {"TEXCOORD_1", g.floats(kQuadUvs, "VEC2", 2)}};
    g.node({{"name", "Plane"},
            {"mesh", g.mesh({{"attributes", attributes}, {"indices", g.indices(kQuadIndices)}})}});
    AssetCache assets;
    auto [scene, problems] = load(g.write("plane.gltf"), assets);
    ASSERT_TRUE(scene) << describe(problems);
    const Vertex& v = onlyMesh(*scene, "Plane").vertices[2];
    EXPECT_EQ(v.tangent, glm::vec4(0, 1, 0, -1));
    EXPECT_EQ(v.uv1, glm::vec2(1, 0));
}

TEST(GltfTest, StripsAndFansBecomeTriangleLists) {
    TestGltf g;
    // Four vertices in a strip: triangles (0 1 2) and (1 3 2), both facing +Z.
    std::vector<float> strip = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};
    int positions = g.floats(strip, "VEC3", 3);
    g.node({{"name", "Strip"},
            {"mesh", g.mesh({{"attributes", {{"POSITION", positions}}}, {"mode", 5}})}});
    g.node({{"name", "Fan"},
            {"mesh", g.mesh({{"attributes", {{"POSITION", g.floats(kQuadPositions, "VEC3", 3)}}},
                             {"mode", 6}})}});
    g.node({{"name", "Points"},
            {"mesh", g.mesh({{"attributes", {{"POSITION", positions}}}, {"mode", 0}})}});
    AssetCache assets;
    auto [scene, problems] = load(g.write("strips.gltf"), assets);
    ASSERT_TRUE(scene) << describe(problems);
    EXPECT_EQ(codeMultiset(problems), std::multiset<std::string>{"gltf.unsupported"})
        << describe(problems);
    EXPECT_EQ(problems.at(0).severity, Severity::Warning);
    const Mesh& s = onlyMesh(*scene, "Strip");
    EXPECT_EQ(s.indices, (std::vector<uint32_t>{0, 1, 2, 1, 3, 2}));
    for (const Vertex& v : s.vertices) EXPECT_TRUE(near(v.normal, {0, 0, 1}));
    const Mesh& f = onlyMesh(*scene, "Fan");
    EXPECT_EQ(f.indices, (std::vector<uint32_t>{1, 2, 0, 2, 3, 0}));
    EXPECT_TRUE(scene->node(scene->find("Points")).renderers.empty());
}

TEST(GltfTest, NodesUsingOneMeshShareIt) {
    TestGltf g;
    int mesh = g.mesh({{"attributes", {{"POSITION", g.floats(kQuadPositions, "VEC3", 3)}}},
                       {"indices", g.indices(kQuadIndices)}});
    g.node({{"name", "A"}, {"mesh", mesh}});
    g.node({{"name", "B"}, {"mesh", mesh}, {"extras", {{"castShadows", false}}}});
    AssetCache assets;
    auto [scene, problems] = load(g.write("shared.gltf"), assets);
    ASSERT_TRUE(scene) << describe(problems);
    const auto& a = scene->node(scene->find("A")).renderers.at(0);
    const auto& b = scene->node(scene->find("B")).renderers.at(0);
    EXPECT_EQ(a.mesh, b.mesh);
    EXPECT_EQ(a.material, b.material);
    EXPECT_TRUE(a.castShadows);
    EXPECT_FALSE(b.castShadows);
}

TEST(GltfTest, SparseAccessorOverridesItsBase) {
    TestGltf g;
    int base = g.floats(kQuadPositions, "VEC3", 3);
    std::vector<uint16_t> which = {2};
    std::vector<float> values = {5, 5, 0};
    int indexView = g.view(which.data(), 2);
    int valueView = g.view(values.data(), 12);
    g.doc["accessors"][base]["sparse"] = {
        {"count", 1},
        {"indices", {{"bufferView", indexView}, {"componentType", 5123}}},
        {"values", {{"bufferView", valueView}}}};
    g.doc["accessors"][base]["max"] = {5, 5, 0};  // with the override
    g.node({{"name", "Sparse"},
            {"mesh", g.mesh({{"attributes", {{"POSITION", base}}},
                             {"indices", g.indices(kQuadIndices)}})}});
    AssetCache assets;
    auto [scene, problems] = load(g.write("sparse.gltf"), assets);
    ASSERT_TRUE(scene) << describe(problems);
    EXPECT_TRUE(problems.empty()) << describe(problems);
    EXPECT_TRUE(near(onlyMesh(*scene, "Sparse").vertices[2].position, {5, 5, 0}));
}

TEST(GltfTest, AccessorPastItsBufferIsRefusedNotRead) {
    TestGltf g;
    int positions = g.floats(kQuadPositions, "VEC3", 3);
    g.doc["accessors"][positions]["count"] = 1000000;  // 12 MB from a 48-byte view
    g.node({{"name", "Huge"}, {"mesh", g.mesh({{"attributes", {{"POSITION", positions}}}})}});
    AssetCache assets;
    auto [scene, problems] = load(g.write("huge.gltf"), assets);
    ASSERT_TRUE(scene) << describe(problems);
    EXPECT_EQ(codeMultiset(problems).count("gltf.bad_accessor"), 1u) << describe(problems);
    EXPECT_TRUE(scene->node(scene->find("Huge")).renderers.empty());
}

// [SECTION] glTF: lights, cameras, extras
TEST(GltfTest, LightsOfEveryTypeWithExtras) {
    TestGltf g;
    g.doc["extensionsUsed"] = {"KHR_lights_punctual"};
    g.doc["extensions"]["KHR_lights_punctual"]["lights"] = {
        {{"type", "point"}, {"color", {1, 0.5, 0.25}}, {"intensity", 30}, {"range", 8}},
        {{"type", "spot"},
         {"intensity", 60},
         {"spot", {{"innerConeAngle", 0.35}, {"outerConeAngle", 0.5}}},
         {"extras", {{"castShadows", false}, {"shadowResolution", 512}, {"shadowBias", 2.5}}}},
        {{"type", "directional"}, {"intensity", 0.4}}};
    for (int i = 0; i < 3; ++i)
        g.node({{"name", "L" + std::to_string(i)},
                {"extensions", {{"KHR_lights_punctual", {{"light", i}}}}}});
    AssetCache assets;
    auto [scene, problems] = load(g.write("lights.gltf"), assets);
    ASSERT_TRUE(scene) << describe(problems);
    EXPECT_TRUE(problems.empty()) << describe(problems);
    const Light& point = *scene->node(scene->find("L0")).light;
    EXPECT_EQ(point.type, LightType::Point);
    EXPECT_TRUE(near(point.color, {1, 0.5, 0.25}));
    EXPECT_EQ(point.intensity, 30.0f);
    EXPECT_EQ(point.range, 8.0f);
    EXPECT_TRUE(point.castShadows);
    const Light& spot = *scene->node(scene->find("L1")).light;
    EXPECT_EQ(spot.type, LightType::Spot);
    EXPECT_NEAR(spot.innerConeAngle, 0.35f, 1e-6f);
    EXPECT_NEAR(spot.outerConeAngle, 0.5f, 1e-6f);
    EXPECT_FALSE(spot.castShadows);
    EXPECT_EQ(spot.shadowResolution, 512);
    EXPECT_EQ(spot.shadowBias, 2.5f);
    EXPECT_EQ(scene->node(scene->find("L2")).light->type, LightType::Directional);
}

TEST(GltfTest, InvalidLightsAreReportedAndRepaired) {
    TestGltf g;
    g.doc["extensions"]["KHR_lights_punctual"]["lights"] = {
        {{"type", "point"}, {"intensity", -1}, {"range", -2}},
        {{"type", "spot"}, {"spot", {{"innerConeAngle", 0.6}, {"outerConeAngle", 0.3}}}},
        {{"type", "point"}, {"extras", {{"castShadows", "no"}, {"shadowResolution", 0.5}}}}};
    for (int i = 0; i < 3; ++i)
        g.node({{"name", "L" + std::to_string(i)},
                {"extensions", {{"KHR_lights_punctual", {{"light", i}}}}}});
    AssetCache assets;
    auto [scene, problems] = load(g.write("bad_lights.gltf"), assets);
    ASSERT_TRUE(scene) << describe(problems);
    auto found = codeMultiset(problems);
    EXPECT_EQ(found.count("gltf.bad_light"), 3u) << describe(problems);
    EXPECT_EQ(found.count("gltf.bad_extras"), 2u) << describe(problems);
    EXPECT_EQ(scene->node(scene->find("L0")).light->intensity, 0.0f);
    const Light& spot = *scene->node(scene->find("L1")).light;
    EXPECT_LT(spot.innerConeAngle, spot.outerConeAngle);
    EXPECT_TRUE(scene->node(scene->find("L2")).light->castShadows);  // default kept
}

TEST(GltfTest, PerspectiveAndOrthographicCameras) {
    TestGltf g;
    g.doc["cameras"] = {
        {{"type", "perspective"},
         {"perspective", {{"yfov", 0.7}, {"znear", 0.2}, {"aspectRatio", 1.5}}}},
        {{"type", "orthographic"},
         {"orthographic", {{"xmag", 3}, {"ymag", 2}, {"znear", 0.5}, {"zfar", 40}}}}};
    g.node({{"name", "Ortho"}, {"camera", 1}});
    g.node({{"name", "Persp"}, {"camera", 0}});
    AssetCache assets;
    auto [scene, problems] = load(g.write("cameras.gltf"), assets);
    ASSERT_TRUE(scene) << describe(problems);
    EXPECT_TRUE(problems.empty()) << describe(problems);
    const Camera& p = *scene->node(scene->find("Persp")).camera;
    EXPECT_TRUE(p.perspective);
    EXPECT_NEAR(p.yfov, 0.7f, 1e-6f);
    EXPECT_NEAR(p.znear, 0.2f, 1e-6f);
    EXPECT_EQ(p.zfar, 0.0f);  // infinite
    EXPECT_NEAR(p.aspectRatio, 1.5f, 1e-6f);
    const Camera& o = *scene->node(scene->find("Ortho")).camera;
    EXPECT_FALSE(o.perspective);
    EXPECT_EQ(o.xmag, 3.0f);
    EXPECT_EQ(o.ymag, 2.0f);
    EXPECT_EQ(o.zfar, 40.0f);
    EXPECT_EQ(scene->firstCamera(), scene->find("Ortho"));
}

TEST(GltfTest, NodeExtrasBehavioursShadowsAndAmbient) {
    TestGltf g;
    int mesh = g.mesh({{"attributes", {{"POSITION", g.floats(kQuadPositions, "VEC3", 3)}}},
                       {"indices", g.indices(kQuadIndices)}});
    g.doc["scenes"][0]["extras"] = {{"ambient", {0.1, 0.2, 0.3}}};
    Json behaviours = Json::array({{{"type", "Spin"}, {"speed", 2.5}, {"axis", {0, 1, 0}}},
                                   {{"type", "Blink"}},
                                   {{"speed", 1}}});  // no type: reported, skipped
    g.node(
        {{"name", "Spinner"},
         {"mesh", mesh},
         {"extras", {{"receiveShadows", false}, {"castShadows", 3}, {"behaviours", behaviours}}}});
    AssetCache assets;
    auto [scene, problems] = load(g.write("extras.gltf"), assets);
    ASSERT_TRUE(scene) << describe(problems);
    EXPECT_EQ(codeMultiset(problems),
              (std::multiset<std::string>{"gltf.bad_extras", "gltf.bad_extras"}))
        << describe(problems);
    EXPECT_TRUE(near(scene->ambient, {0.1f, 0.2f, 0.3f}));
    const Node& n = scene->node(scene->find("Spinner"));
    EXPECT_FALSE(n.renderers.at(0).receiveShadows);
    EXPECT_TRUE(n.renderers.at(0).castShadows);
    ASSERT_EQ(n.behaviours.size(), 2u);
    EXPECT_EQ(n.behaviours[0].type, "Spin");
    EXPECT_EQ(n.behaviours[0].parameters, (Json{{"speed", 2.5}, {"axis", {0, 1, 0}}}));
    EXPECT_EQ(n.behaviours[1].type, "Blink");
    EXPECT_TRUE(n.behaviours[1].parameters.empty());
}

TEST(GltfTest, AmbientFromTheAssetWhenTheSceneHasNone) {
    TestGltf g;
    g.doc["asset"]["extras"] = {{"ambient", {0.5, 0.5, 0.5}}};
    AssetCache assets;
    auto [scene, problems] = load(g.write("asset_ambient.gltf"), assets);
    ASSERT_TRUE(scene) << describe(problems);
    EXPECT_TRUE(near(scene->ambient, {0.5f, 0.5f, 0.5f}));
}

// [SECTION] glTF: materials and images
namespace {

std::vector<uint8_t> pngBytes(const Image& image) {
    fs::path file = testDir() / "image.png";
    EXPECT_TRUE(writePng(file.string(), image));
    return loom::test::readBytes(file);
}

Image checker() {
    Image image{2, 2, {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 128}};
    return image;
}

Json texturedMaterial() {
    return {{"name", "Painted"},
            {"pbrMetallicRoughness",
             {{"baseColorFactor", {0.5, 0.25, 1, 1}},
              {"baseColorTexture", {{"index", 0}}},
              {"roughnessFactor", 0.25}}},
            {"normalTexture", {{"index", 0}}},
            {"emissiveFactor", {1, 0, 0}}};
}

void expectTexturedMaterial(const Scene& scene) {
    const MeshRenderer& r = scene.node(scene.find("Painted")).renderers.at(0);
    ASSERT_TRUE(r.material);
    EXPECT_EQ(r.material->name, "Painted");
    EXPECT_EQ(std::get<glm::vec4>(r.material->values.at("_Color")), glm::vec4(0.5, 0.25, 1, 1));
    EXPECT_EQ(std::get<glm::vec4>(r.material->values.at("_Emission")), glm::vec4(1, 0, 0, 1));
    EXPECT_EQ(std::get<float>(r.material->values.at("_Roughness")), 0.25f);
    auto base = std::get<std::shared_ptr<Texture>>(r.material->values.at("_MainTex"));
    auto bump = std::get<std::shared_ptr<Texture>>(r.material->values.at("_BumpMap"));
    EXPECT_EQ(base->colorSpace, ColorSpace::Srgb);
    EXPECT_EQ(bump->colorSpace, ColorSpace::Linear);
    ASSERT_EQ(base->faces.size(), 1u);
    EXPECT_EQ(base->faces[0].width, 2);
    EXPECT_EQ(base->faces[0].rgba, checker().rgba);
    EXPECT_EQ(bump->faces[0].rgba, checker().rgba);
}

}  // namespace

TEST(GltfTest, EmbeddedBase64ImageBecomesTextures) {
    TestGltf g;
    g.doc["images"] = {{{"uri", "data:image/png;base64," + base64(pngBytes(checker()))}}};
    g.doc["textures"] = {{{"source", 0}}};
    g.doc["materials"] = {texturedMaterial()};
    Json attributes = {{"POSITION", g.floats(kQuadPositions, "VEC3", 3)},
                       {"TEXCOORD_0", g.floats(kQuadUvs, "VEC2", 2)}};
    g.node({{"name", "Painted"},
            {"mesh", g.mesh({{"attributes", attributes},
                             {"indices", g.indices(kQuadIndices)},
                             {"material", 0}})}});
    AssetCache assets;
    auto [scene, problems] = load(g.write("embedded.gltf"), assets);
    ASSERT_TRUE(scene) << describe(problems);
    EXPECT_TRUE(problems.empty()) << describe(problems);
    expectTexturedMaterial(*scene);
}

TEST(GltfTest, BinaryGlbWithImageInABufferView) {
    TestGltf g;
    std::vector<uint8_t> png = pngBytes(checker());
    int imageView = g.view(png.data(), png.size());
    g.doc["images"] = {{{"bufferView", imageView}, {"mimeType", "image/png"}}};
    g.doc["textures"] = {{{"source", 0}}};
    g.doc["materials"] = {texturedMaterial()};
    Json attributes = {{"POSITION", g.floats(kQuadPositions, "VEC3", 3)},
                       {"TEXCOORD_0", g.floats(kQuadUvs, "VEC2", 2)}};
    g.node({{"name", "Painted"},
            {"mesh", g.mesh({{"attributes", attributes},
                             {"indices", g.indices(kQuadIndices)},
                             {"material", 0}})}});
    // The extension is wrong on purpose: binary files are known by their magic.
    for (const char* name : {"scene.glb", "binary.gltf"}) {
        AssetCache assets;
        auto [scene, problems] = load(g.writeGlb(name), assets);
        ASSERT_TRUE(scene) << name << "\n" << describe(problems);
        EXPECT_TRUE(problems.empty()) << describe(problems);
        expectTexturedMaterial(*scene);
        EXPECT_EQ(onlyMesh(*scene, "Painted").vertices.size(), 4u);
    }
}

TEST(GltfTest, UndecodableImageCostsOnlyItsTexture) {
    TestGltf g;
    g.doc["images"] = {{{"uri", "data:image/png;base64," + base64({1, 2, 3, 4, 5, 6})}}};
    g.doc["textures"] = {{{"source", 0}}};
    g.doc["materials"] = {texturedMaterial()};
    g.node({{"name", "Painted"},
            {"mesh", g.mesh({{"attributes",
                              {{"POSITION", g.floats(kQuadPositions, "VEC3", 3)},
                               {"TEXCOORD_0", g.floats(kQuadUvs, "VEC2", 2)}}},
                             {"indices", g.indices(kQuadIndices)},
                             {"material", 0}})}});
    AssetCache assets;
    auto [scene, problems] = load(g.write("bad_image.gltf"), assets);
    ASSERT_TRUE(scene) << describe(problems);
    EXPECT_EQ(codeMultiset(problems), std::multiset<std::string>{"texture.bad_image"})
        << describe(problems);
    const auto& material = *scene->node(scene->find("Painted")).renderers.at(0).material;
    EXPECT_FALSE(material.values.count("_MainTex"));
    EXPECT_TRUE(material.values.count("_Color"));
}

TEST(GltfTest, PrimitivesWithoutMaterialShareTheDefault) {
    TestGltf g;
    int positions = g.floats(kQuadPositions, "VEC3", 3);
    int indices = g.indices(kQuadIndices);
    for (const char* name : {"A", "B"})
        g.node(
            {{"name", name},
             {"mesh", g.mesh({{"attributes", {{"POSITION", positions}}}, {"indices", indices}})}});
    AssetCache assets;
    auto [scene, problems] = load(g.write("default.gltf"), assets);
    ASSERT_TRUE(scene) << describe(problems);
    auto a = scene->node(scene->find("A")).renderers.at(0).material;
    ASSERT_TRUE(a && a->effect);
    EXPECT_EQ(a, scene->node(scene->find("B")).renderers.at(0).material);
    EXPECT_EQ(a->effect, assets.builtinEffect("Default"));
}

TEST(GltfTest, BlendedMaterialsUseTheTransparentDefault) {
    TestGltf g;
    g.doc["materials"] = {{{"alphaMode", "BLEND"}}, {{"alphaMode", "MASK"}}};
    int positions = g.floats(kQuadPositions, "VEC3", 3);
    int indices = g.indices(kQuadIndices);
    for (int i = 0; i < 2; ++i)
        g.node({{"name", "M" + std::to_string(i)},
                {"mesh", g.mesh({{"attributes", {{"POSITION", positions}}},
                                 {"indices", indices},
                                 {"material", i}})}});
    AssetCache assets;
    auto [scene, problems] = load(g.write("blend.gltf"), assets);
    ASSERT_TRUE(scene) << describe(problems);
    EXPECT_EQ(scene->node(scene->find("M0")).renderers.at(0).material->effect,
              assets.builtinEffect("DefaultTransparent"));
    EXPECT_EQ(scene->node(scene->find("M1")).renderers.at(0).material->effect,
              assets.builtinEffect("Default"));
    EXPECT_EQ(scene->node(scene->find("M1")).renderers.at(0).material->name, "Material 1");
}

TEST(GltfTest, ExtrasMaterialLoadsALoomMaterial) {
    // The material corpus copied beside the scene: references stay inside its folder.
    fs::copy(fs::path(LOOM_TEST_DIR) / "corpus" / "materials", testDir() / "materials",
             fs::copy_options::recursive);
    fs::path corpus = testDir() / "materials" / "valid";
    TestGltf g;
    g.doc["materials"] = {{{"extras", {{"material", "materials/valid/glossy.mat"}}}}};
    g.node({{"name", "Linked"},
            {"mesh", g.mesh({{"attributes", {{"POSITION", g.floats(kQuadPositions, "VEC3", 3)}}},
                             {"indices", g.indices(kQuadIndices)},
                             {"material", 0}})}});
    AssetCache assets;
    auto [scene, problems] = load(g.write("linked.gltf"), assets);
    ASSERT_TRUE(scene) << describe(problems);
    EXPECT_TRUE(problems.empty()) << describe(problems);
    auto material = scene->node(scene->find("Linked")).renderers.at(0).material;
    EXPECT_EQ(material, assets.material((corpus / "glossy.mat").string()));
    EXPECT_EQ(material->name, "glossy");
}

TEST(GltfTest, MissingFileIsReported) {
    AssetCache assets;
    auto [scene, problems] = load((testDir() / "nothing.gltf").string(), assets);
    EXPECT_FALSE(scene);
    EXPECT_EQ(codeMultiset(problems), std::multiset<std::string>{"file.not_found"});
}

// [SECTION] Corpus and content
namespace {

using loom::test::gltfFiles;

const fs::path kGltfCorpus = fs::path(LOOM_TEST_DIR) / "corpus" / "gltf";

}  // namespace

TEST(GltfCorpus, EveryBrokenFileGivesExactlyItsListedCodes) {
    loom::test::expectListedCodes(kGltfCorpus, 8, [](const fs::path& file) {
        AssetCache assets;
        std::vector<Diagnostic> problems;
        loadGltfScene(file.string(), assets, problems);
        return problems;
    });
}

TEST(GltfCorpus, EveryBrokenFileIsListed) {
    loom::test::expectListed(kGltfCorpus, gltfFiles(kGltfCorpus));
}

TEST(GltfCorpus, ValidFilesLoadWithoutProblems) {
    auto files = gltfFiles(kGltfCorpus / "valid");
    ASSERT_FALSE(files.empty());
    for (const fs::path& file : files) {
        AssetCache assets;
        std::vector<Diagnostic> problems;
        auto scene = loadGltfScene(file.string(), assets, problems);
        ASSERT_TRUE(scene) << file;
        EXPECT_TRUE(problems.empty()) << file << ":\n" << describe(problems);
        EXPECT_FALSE(scene->nodes.empty());
    }
}

TEST(ContentTest, LightsSceneHasOneLightOfEachTypeOverAFloor) {
    AssetCache assets;
    std::vector<Diagnostic> problems;
    auto scene = loadGltfScene(std::string(LOOM_SOURCE_DIR) + "/content/scenes/lights.gltf", assets,
                               problems);
    ASSERT_TRUE(scene) << describe(problems);
    EXPECT_TRUE(problems.empty()) << describe(problems);
    std::map<LightType, const Light*> lights;
    for (const Node& n : scene->nodes)
        if (n.light) lights[n.light->type] = &*n.light;
    ASSERT_EQ(lights.size(), 3u);
    EXPECT_EQ(lights[LightType::Point]->range, 8.0f);
    EXPECT_NEAR(lights[LightType::Spot]->outerConeAngle, 0.5f, 1e-6f);
    EXPECT_LT(lights[LightType::Directional]->intensity, 1.0f);
    // The spot light points down at the floor.
    for (size_t i = 0; i < scene->nodes.size(); ++i) {
        const Node& n = scene->nodes[i];
        if (!n.light || n.light->type != LightType::Spot) continue;
        glm::vec3 dir = glm::vec3(scene->worldMatrix(NodeId(i)) * glm::vec4(0, 0, -1, 0));
        EXPECT_TRUE(near(dir, {0, -1, 0}));
    }
    const Mesh& floor = onlyMesh(*scene, "Floor");
    EXPECT_EQ(floor.vertices.size(), 17u * 17u);
    EXPECT_TRUE(near(floor.bounds.max - floor.bounds.min, {12, 0, 12}));
    EXPECT_TRUE(near(onlyMesh(*scene, "Sphere").bounds.max, {1, 1, 1}, 1e-3f));
    NodeId camera = scene->firstCamera();
    ASSERT_NE(camera, kNoNode);
    EXPECT_EQ(scene->node(camera).name, "Main");
    EXPECT_TRUE(near(scene->ambient, {0.03f, 0.03f, 0.03f}));
    std::set<std::shared_ptr<Material>> materials;
    for (const char* name : {"Floor", "Sphere", "Cube"})
        materials.insert(scene->node(scene->find(name)).renderers.at(0).material);
    EXPECT_EQ(materials.size(), 3u);
}

// [SECTION] Saving
TEST(SceneSave, AnEditedSceneSavesAndOpensAgainIdentically) {
    AssetCache assets;
    std::vector<Diagnostic> problems;
    // A copy of the content project: the scene is saved into another folder of it.
    fs::copy(std::string(LOOM_SOURCE_DIR) + "/content", testDir() / "content",
             fs::copy_options::recursive);
    fs::copy(std::string(LOOM_TEST_DIR) + "/corpus/materials", testDir() / "content" / "corpus",
             fs::copy_options::recursive);
    std::string source = (testDir() / "content" / "scenes" / "shadows.gltf").string();
    auto scene = loadGltfScene(source, assets, problems);
    ASSERT_TRUE(scene);
    NodeId sphere = scene->find("Sphere"), spot = scene->find("Spot");
    scene->node(sphere).local.translation += glm::vec3(0.5f, 0.25f, -1.0f);
    scene->node(sphere).local.rotation = glm::angleAxis(0.3f, glm::vec3(0, 1, 0));
    scene->node(sphere).renderers[0].castShadows = false;
    scene->node(sphere).renderers[0].material =
        assets.material((testDir() / "content" / "corpus" / "valid" / "glossy.mat").string());
    Light& light = *scene->node(spot).light;
    light.intensity = 12.5f;
    light.outerConeAngle = 0.7f;
    light.castShadows = false;
    light.shadowResolution = 512;
    scene->ambient = {0.1f, 0.2f, 0.3f};

    fs::path saved = testDir() / "content" / "elsewhere" / "saved.gltf";  // URIs rebase
    fs::create_directories(saved.parent_path());
    ASSERT_TRUE(saveGltfScene(*scene, saved.string(), problems));
    EXPECT_FALSE(fs::exists(saved.string() + ".saving"));

    AssetCache again;
    std::vector<Diagnostic> reloadProblems;
    auto reloaded = loadGltfScene(saved.string(), again, reloadProblems);
    ASSERT_TRUE(reloaded);
    EXPECT_FALSE(hasErrors(reloadProblems)) << reloadProblems.front().format();
    ASSERT_EQ(reloaded->nodes.size(), scene->nodes.size());
    for (NodeId id = 0; id < scene->nodes.size(); ++id) {
        const Node& a = scene->node(id);
        const Node& b = reloaded->node(id);
        EXPECT_EQ(a.name, b.name);
        EXPECT_LT(glm::length(a.local.translation - b.local.translation), 1e-6f) << a.name;
        EXPECT_LT(std::abs(std::abs(glm::dot(a.local.rotation, b.local.rotation)) - 1.0f), 1e-6f);
        ASSERT_EQ(a.renderers.size(), b.renderers.size());
        for (size_t r = 0; r < a.renderers.size(); ++r) {
            EXPECT_EQ(a.renderers[r].castShadows, b.renderers[r].castShadows);
            EXPECT_EQ(a.renderers[r].mesh->vertices.size(), b.renderers[r].mesh->vertices.size());
            EXPECT_EQ(fs::path(a.renderers[r].material->path).filename(),
                      fs::path(b.renderers[r].material->path).filename());
        }
        EXPECT_EQ(a.light.has_value(), b.light.has_value());
        if (a.light) {
            EXPECT_EQ(a.light->type, b.light->type);
            EXPECT_FLOAT_EQ(a.light->intensity, b.light->intensity);
            EXPECT_FLOAT_EQ(a.light->outerConeAngle, b.light->outerConeAngle);
            EXPECT_EQ(a.light->castShadows, b.light->castShadows);
            EXPECT_EQ(a.light->shadowResolution, b.light->shadowResolution);
        }
    }
    EXPECT_EQ(reloaded->ambient, scene->ambient);
    EXPECT_NE(reloaded->node(sphere).renderers[0].material->path.find("glossy.mat"),
              std::string::npos);
}

TEST(SceneSave, AGlbSourceIsRefusedWithAMessage) {
    Scene scene;
    scene.path = "model.glb";
    std::vector<Diagnostic> problems;
    EXPECT_FALSE(saveGltfScene(scene, (testDir() / "out.gltf").string(), problems));
    ASSERT_EQ(problems.size(), 1u);
    EXPECT_EQ(problems[0].code, DiagnosticCode::GltfUnsupported);
}

// [SECTION] Compressed files (tests/corpus/gltf/make_compressed.py)
namespace {

// The world positions a scene draws, rounded to a hundredth, and its triangle count.
std::pair<std::set<std::tuple<int, int, int>>, size_t> drawnGrid(const fs::path& file) {
    AssetCache assets;
    std::vector<Diagnostic> problems;
    auto scene = loadGltfScene(file.string(), assets, problems);
    EXPECT_TRUE(scene) << file;
    EXPECT_TRUE(problems.empty()) << file << ":\n" << loom::test::describe(problems);
    std::set<std::tuple<int, int, int>> points;
    size_t triangles = 0;
    for (NodeId id = 0; scene && id < scene->nodes.size(); ++id)
        for (const MeshRenderer& r : scene->node(id).renderers) {
            glm::mat4 world = scene->worldMatrix(id);
            for (const Vertex& v : r.mesh->vertices) {
                glm::vec3 p = glm::vec3(world * glm::vec4(v.position, 1.0f)) * 100.0f;
                points.insert(
                    {int(std::lround(p.x)), int(std::lround(p.y)), int(std::lround(p.z))});
                EXPECT_NEAR(
                    glm::dot(glm::normalize(glm::mat3(world) * v.normal), glm::vec3(0, 1, 0)), 1.0f,
                    1e-3f)
                    << file;
            }
            triangles += r.mesh->indices.size() / 3;
        }
    return {points, triangles};
}

}  // namespace

// gltfpack -cc's grid, as .gltf (floats) and .glb (quantized: KHR_mesh_quantization and the
// octahedral filter on the normals), draws the 5 x 5 lattice it was made from, facing up.
TEST(GltfCompression, AMeshoptGridDrawsTheGridItWasMadeFrom) {
    std::set<std::tuple<int, int, int>> lattice;
    for (int z = -2; z <= 2; ++z)
        for (int x = -2; x <= 2; ++x) lattice.insert({x * 100, 0, z * 100});
    for (const char* name : {"meshopt_grid.gltf", "meshopt_grid.glb"}) {
        auto [points, triangles] = drawnGrid(kGltfCorpus / "valid" / name);
        EXPECT_EQ(points, lattice) << name;
        EXPECT_EQ(triangles, 32u) << name;
    }
}

// draco_transcoder's grid, as .gltf and .glb: the lattice it was made from (within Draco's
// default 11-bit positions), facing up.
TEST(GltfCompression, ADracoGridDrawsTheGridItWasMadeFrom) {
    std::set<std::tuple<int, int, int>> lattice;
    for (int z = -2; z <= 2; ++z)
        for (int x = -2; x <= 2; ++x) lattice.insert({x * 100, 0, z * 100});
    for (const char* name : {"draco_grid.gltf", "draco_grid.glb"}) {
        auto [points, triangles] = drawnGrid(kGltfCorpus / "valid" / name);
        EXPECT_EQ(points, lattice) << name;
        EXPECT_EQ(triangles, 32u) << name;
    }
}
