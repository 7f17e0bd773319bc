// The Embree shadow reference and the shadow-mask comparison
// (engine/reference/src/shadow_reference.cpp), on CPU only: scenes built in code, floor points
// sampled analytically, shadows checked against closed-form ray-box and ray-sphere tests.
#include <engine/shadow_reference.h>
#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <thread>

namespace loom {
namespace {

// [SECTION] Scenes
struct Box {
    glm::vec3 min, max;
};

struct Sphere {
    glm::vec3 center;
    float radius;
};

// The closed-form casters a test expects Embree to reproduce.
struct Casters {
    std::vector<Box> boxes;
    std::vector<Sphere> spheres;
};

const Box kUnitBox{{-1.0f, 1.0f, -1.0f}, {1.0f, 2.0f, 1.0f}};

std::shared_ptr<Mesh> boxMesh(const Box& box) {
    auto mesh = std::make_shared<Mesh>();
    mesh->name = "box";
    for (int corner = 0; corner < 8; ++corner) {
        Vertex v;
        v.position = {(corner & 1) ? box.max.x : box.min.x, (corner & 2) ? box.max.y : box.min.y,
                      (corner & 4) ? box.max.z : box.min.z};
        mesh->vertices.push_back(v);
    }
    // Two triangles per face, corners numbered by the bits x=1, y=2, z=4.
    mesh->indices = {0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4,
                     2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};
    mesh->computeBounds();
    return mesh;
}

// A UV sphere: `rings` × `segments` quads.
std::shared_ptr<Mesh> sphereMesh(const Sphere& sphere, int rings, int segments) {
    auto mesh = std::make_shared<Mesh>();
    mesh->name = "sphere";
    for (int r = 0; r <= rings; ++r)
        for (int s = 0; s <= segments; ++s) {
            const float pi = std::numbers::pi_v<float>;
            const float theta = pi * r / rings, phi = 2.0f * pi * s / segments;
            const glm::vec3 n(std::sin(theta) * std::cos(phi), std::cos(theta),
                              std::sin(theta) * std::sin(phi));
            Vertex v;
            v.position = sphere.center + sphere.radius * n;
            v.normal = n;
            mesh->vertices.push_back(v);
        }
    for (int r = 0; r < rings; ++r)
        for (int s = 0; s < segments; ++s) {
            const uint32_t a = r * (segments + 1) + s, b = a + segments + 1;
            mesh->indices.insert(mesh->indices.end(), {a, b, a + 1, a + 1, b, b + 1});
        }
    mesh->computeBounds();
    return mesh;
}

// The floor: y = 0, |x|, |z| <= halfSize, facing +Y; it casts shadows too.
std::shared_ptr<Mesh> floorMesh(float halfSize) {
    auto mesh = std::make_shared<Mesh>();
    mesh->name = "floor";
    for (int corner = 0; corner < 4; ++corner) {
        Vertex v;
        v.position = {(corner & 1) ? halfSize : -halfSize, 0.0f,
                      (corner & 2) ? halfSize : -halfSize};
        v.normal = {0.0f, 1.0f, 0.0f};
        mesh->vertices.push_back(v);
    }
    mesh->indices = {0, 2, 1, 1, 2, 3};
    mesh->computeBounds();
    return mesh;
}

NodeId addMesh(Scene& scene, const std::string& name, std::shared_ptr<Mesh> mesh,
               glm::vec3 translation = glm::vec3(0.0f), NodeId parent = kNoNode) {
    Node node;
    node.name = name;
    node.local.translation = translation;
    node.renderers.push_back({std::move(mesh), nullptr, true, true});
    return scene.add(std::move(node), parent);
}

struct FloorAndBox {
    Scene scene;
    NodeId floor = kNoNode, box = kNoNode;
};

FloorAndBox floorAndBox() {
    FloorAndBox f;
    f.floor = addMesh(f.scene, "Floor", floorMesh(6.0f));
    f.box = addMesh(f.scene, "Box", boxMesh(kUnitBox));
    return f;
}

ShadowLight directional(glm::vec3 direction) {
    return {LightType::Directional, glm::vec3(0.0f), glm::normalize(direction)};
}

ShadowLight positional(LightType type, glm::vec3 position) {
    return {type, position, glm::vec3(0.0f, -1.0f, 0.0f)};
}

const ShadowLight kStraightDown = directional({0.0f, -1.0f, 0.0f});

// [SECTION] Floor samples
// Pixel (col, row) sees the floor point at its centre; rows go along +Z.
struct Grid {
    int width = 200, height = 200;
    float x0 = -5.0f, z0 = -5.0f, step = 0.05f;
    glm::vec3 point(int col, int row) const {
        return {x0 + (col + 0.5f) * step, 0.0f, z0 + (row + 0.5f) * step};
    }
    size_t size() const { return size_t(width) * height; }
};

std::vector<glm::vec3> gridPoints(const Grid& grid) {
    std::vector<glm::vec3> points;
    for (int row = 0; row < grid.height; ++row)
        for (int col = 0; col < grid.width; ++col) points.push_back(grid.point(col, row));
    return points;
}

std::vector<glm::vec3> upNormals(const Grid& grid) {
    return std::vector<glm::vec3>(grid.size(), glm::vec3(0.0f, 1.0f, 0.0f));
}

// A GPU buffer of the floor, every pixel covered, with the given GPU visibility.
SurfaceBuffer floorSurface(const Grid& grid, const std::vector<float>& gpuVisibility) {
    SurfaceBuffer s;
    s.width = grid.width;
    s.height = grid.height;
    const std::vector<glm::vec3> points = gridPoints(grid);
    for (size_t i = 0; i < points.size(); ++i) {
        s.positionVisibility.emplace_back(points[i], gpuVisibility[i]);
        s.normalReached.emplace_back(0.0f, 1.0f, 0.0f, 1.0f);
    }
    return s;
}

// [SECTION] Closed-form shadows
bool segmentHitsBox(glm::vec3 origin, glm::vec3 dir, float tmax, const Box& box) {
    float t0 = 0.0f, t1 = tmax;
    for (int a = 0; a < 3; ++a) {
        if (std::abs(dir[a]) < 1e-12f) {
            if (origin[a] < box.min[a] || origin[a] > box.max[a]) return false;
            continue;
        }
        float near = (box.min[a] - origin[a]) / dir[a], far = (box.max[a] - origin[a]) / dir[a];
        if (near > far) std::swap(near, far);
        t0 = std::max(t0, near);
        t1 = std::min(t1, far);
    }
    return t0 <= t1;
}

bool segmentHitsSphere(glm::vec3 origin, glm::vec3 dir, float tmax, const Sphere& sphere) {
    const glm::vec3 oc = origin - sphere.center;
    const float b = glm::dot(oc, dir), c = glm::dot(oc, oc) - sphere.radius * sphere.radius;
    const float disc = b * b - c;
    if (disc < 0.0f) return false;
    const float root = std::sqrt(disc), tNear = -b - root, tFar = -b + root;
    return tFar >= 0.0f && tNear <= tmax;
}

bool segmentHits(glm::vec3 origin, glm::vec3 dir, float tmax, const Casters& casters, float grow) {
    for (const Box& b : casters.boxes)
        if (segmentHitsBox(origin, dir, tmax, {b.min - grow, b.max + grow})) return true;
    for (const Sphere& s : casters.spheres)
        if (segmentHitsSphere(origin, dir, tmax, {s.center, s.radius + grow})) return true;
    return false;
}

// 1 lit, 0 shadowed, nullopt within `margin` of a shadow boundary (too close to call).
std::optional<uint8_t> analyticVisibility(glm::vec3 p, glm::vec3 n, const ShadowLight& light,
                                          const Casters& casters, float margin) {
    glm::vec3 toLight = -light.direction;
    float distance = std::numeric_limits<float>::infinity();
    if (light.type != LightType::Directional) {
        distance = glm::length(light.position - p);
        toLight = (light.position - p) / distance;
    }
    if (glm::dot(n, toLight) <= 0.0f) return 0;
    const bool grown = segmentHits(p, toLight, distance, casters, margin);
    const bool shrunk = segmentHits(p, toLight, distance, casters, -margin);
    if (grown != shrunk) return std::nullopt;
    return grown ? 0 : 1;
}

struct MaskCheck {
    long compared = 0, mismatched = 0, shadowed = 0;
};

MaskCheck checkAgainstAnalytic(const ShadowReference& reference, const Grid& grid,
                               const ShadowLight& light, const Casters& casters,
                               float margin = 0.01f) {
    const std::vector<glm::vec3> points = gridPoints(grid), normals = upNormals(grid);
    const std::vector<uint8_t> lit = reference.visibility(points, normals, light);
    EXPECT_EQ(lit.size(), points.size());
    MaskCheck check;
    for (size_t i = 0; i < points.size() && i < lit.size(); ++i) {
        const std::optional<uint8_t> expected =
            analyticVisibility(points[i], normals[i], light, casters, margin);
        if (!expected) continue;
        ++check.compared;
        check.shadowed += *expected == 0;
        check.mismatched += lit[i] != *expected;
    }
    return check;
}

void expectMatchesAnalytic(const ShadowReference& reference, const ShadowLight& light,
                           const Casters& casters, const Grid& grid = {}) {
    const MaskCheck check = checkAgainstAnalytic(reference, grid, light, casters);
    EXPECT_EQ(check.mismatched, 0);
    EXPECT_GT(check.compared, long(grid.size() * 95 / 100));  // few points too close to call
    EXPECT_GT(check.shadowed, 0);
}

long countShadowed(const std::vector<uint8_t>& lit) {
    return long(std::count(lit.begin(), lit.end(), uint8_t(0)));
}

// [SECTION] Ray casting
TEST(ShadowReference, StraightDownShadowIsTheBoxFootprint) {
    FloorAndBox f = floorAndBox();
    ShadowReference reference(f.scene);
    EXPECT_EQ(reference.triangleCount(), 2u + 12u);
    const Grid grid;
    const std::vector<uint8_t> lit =
        reference.visibility(gridPoints(grid), upNormals(grid), kStraightDown);
    ASSERT_EQ(lit.size(), grid.size());
    for (int row = 0; row < grid.height; ++row)
        for (int col = 0; col < grid.width; ++col) {
            const glm::vec3 p = grid.point(col, row);
            const bool under = std::abs(p.x) < 1.0f && std::abs(p.z) < 1.0f;
            ASSERT_EQ(lit[size_t(row) * grid.width + col], under ? 0 : 1)
                << "col " << col << " row " << row;
        }
    EXPECT_EQ(countShadowed(lit), 40 * 40);
}

TEST(ShadowReference, SlantedDirectionalShadowMatchesClosedForm) {
    FloorAndBox f = floorAndBox();
    ShadowReference reference(f.scene);
    expectMatchesAnalytic(reference, directional({0.6f, -1.0f, 0.3f}), {{kUnitBox}});
}

TEST(ShadowReference, PointAndSpotShadowsMatchClosedForm) {
    FloorAndBox f = floorAndBox();
    ShadowReference reference(f.scene);
    expectMatchesAnalytic(reference, positional(LightType::Point, {0.5f, 4.0f, -0.3f}),
                          {{kUnitBox}});
    expectMatchesAnalytic(reference, positional(LightType::Spot, {-1.5f, 3.0f, 1.0f}),
                          {{kUnitBox}});
}

TEST(ShadowReference, PointLightBetweenFloorAndBoxIsNotBlockedByTheBox) {
    FloorAndBox f = floorAndBox();
    ShadowReference reference(f.scene);
    // The segment to the light stops before the box, so nothing is shadowed.
    const Grid grid;
    const std::vector<uint8_t> lit = reference.visibility(
        gridPoints(grid), upNormals(grid), positional(LightType::Point, {0.0f, 0.5f, 0.0f}));
    EXPECT_EQ(countShadowed(lit), 0);
}

TEST(ShadowReference, SphereShadowMatchesClosedForm) {
    Scene scene;
    addMesh(scene, "Floor", floorMesh(6.0f));
    const Sphere ball{{0.3f, 1.5f, -0.2f}, 0.8f};
    addMesh(scene, "Ball", sphereMesh(ball, 64, 128));
    ShadowReference reference(scene);
    expectMatchesAnalytic(reference, directional({-0.4f, -1.0f, 0.5f}), {{}, {ball}});
    expectMatchesAnalytic(reference, positional(LightType::Point, {1.0f, 4.0f, 0.5f}),
                          {{}, {ball}});
}

TEST(ShadowReference, PointsFacingAwayAreShadowedWithoutARay) {
    Scene empty;
    ShadowReference reference(empty);  // nothing can occlude: only the facing test remains
    EXPECT_EQ(reference.triangleCount(), 0u);
    const std::vector<glm::vec3> points = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}};
    const std::vector<glm::vec3> normals = {{0, 1, 0}, {0, -1, 0}, {1, 0, 0}, {0, 0, 1}};
    // Straight down: only the up-facing point is lit; the grazing ones (dot 0) are not.
    EXPECT_EQ(reference.visibility(points, normals, kStraightDown),
              (std::vector<uint8_t>{1, 0, 0, 0}));
    // A point light below the floor.
    const ShadowLight below = positional(LightType::Point, {0.0f, -1.0f, 0.0f});
    EXPECT_EQ(reference.visibility(points, normals, below), (std::vector<uint8_t>{0, 1, 0, 0}));
}

TEST(ShadowReference, UndersideOfTheFloorIsShadowed) {
    FloorAndBox f = floorAndBox();
    ShadowReference reference(f.scene);
    const Grid grid;
    const std::vector<glm::vec3> down(grid.size(), glm::vec3(0.0f, -1.0f, 0.0f));
    EXPECT_EQ(countShadowed(reference.visibility(gridPoints(grid), down, kStraightDown)),
              long(grid.size()));
}

TEST(ShadowReference, RendererThatDoesNotCastShadowsIsLeftOut) {
    FloorAndBox f = floorAndBox();
    f.scene.node(f.box).renderers[0].castShadows = false;
    Node empty;
    empty.renderers.push_back({nullptr, nullptr, true, true});  // no mesh: skipped
    f.scene.add(empty);
    ShadowReference reference(f.scene);
    EXPECT_EQ(reference.triangleCount(), 2u);
    const Grid grid;
    EXPECT_EQ(countShadowed(reference.visibility(gridPoints(grid), upNormals(grid),
                                                 directional({0.6f, -1.0f, 0.3f}))),
              0);
}

TEST(ShadowReference, InvalidTrianglesAreDropped) {
    Scene scene;
    auto box = boxMesh(kUnitBox);
    box->indices.insert(box->indices.end(), {0, 1, 99, 4, 5});  // out of range, then a stub
    addMesh(scene, "Box", box);
    ShadowReference reference(scene);
    EXPECT_EQ(reference.triangleCount(), 12u);
    expectMatchesAnalytic(reference, kStraightDown, {{kUnitBox}});
}

TEST(ShadowReference, ChildNodesUseTheirWorldTransform) {
    Scene scene;
    addMesh(scene, "Floor", floorMesh(6.0f));
    Node parent;
    parent.name = "Parent";
    parent.local.translation = {1.0f, 0.0f, 0.0f};
    const NodeId parentId = scene.add(parent);
    const NodeId child = addMesh(scene, "Box", boxMesh(kUnitBox), {0.0f, 0.0f, 1.0f}, parentId);
    scene.node(child).local.scale = {0.5f, 1.0f, 0.5f};
    ShadowReference reference(scene);
    expectMatchesAnalytic(reference, directional({0.6f, -1.0f, 0.3f}),
                          {{{{0.5f, 1.0f, 0.5f}, {1.5f, 2.0f, 1.5f}}}});
}

// [SECTION] Updates
Box moved(const Box& box, glm::vec3 offset) {
    return {box.min + offset, box.max + offset};
}

TEST(ShadowReference, MovingTheBoxMovesTheShadowOnUpdate) {
    FloorAndBox f = floorAndBox();
    const ShadowLight light = directional({0.6f, -1.0f, 0.3f});
    ShadowReference reference(f.scene);
    f.scene.node(f.box).local.translation = {2.0f, 0.0f, 0.0f};
    expectMatchesAnalytic(reference, light, {{kUnitBox}});  // not updated: still the old one
    // Two transform-only updates: the first makes the scene refittable, the second refits it.
    reference.update(f.scene);
    expectMatchesAnalytic(reference, light, {{moved(kUnitBox, {2.0f, 0.0f, 0.0f})}});
    f.scene.node(f.box).local.translation = {-2.0f, 0.5f, 1.0f};
    reference.update(f.scene);
    expectMatchesAnalytic(reference, light, {{moved(kUnitBox, {-2.0f, 0.5f, 1.0f})}});
    EXPECT_EQ(reference.triangleCount(), 14u);
}

TEST(ShadowReference, AddingACasterRebuildsAndLaterMovesRefit) {
    FloorAndBox f = floorAndBox();
    const ShadowLight light = positional(LightType::Point, {0.0f, 6.0f, 0.0f});
    ShadowReference reference(f.scene);
    reference.update(f.scene);  // unchanged: refittable from here on
    const NodeId second = addMesh(f.scene, "Box2", boxMesh(kUnitBox), {2.5f, 0.0f, 2.5f});
    reference.update(f.scene);
    EXPECT_EQ(reference.triangleCount(), 2u + 12u + 12u);
    const Box secondBox = moved(kUnitBox, {2.5f, 0.0f, 2.5f});
    expectMatchesAnalytic(reference, light, {{kUnitBox, secondBox}});
    f.scene.node(second).local.translation = {-2.5f, 0.0f, 2.5f};
    f.scene.node(f.box).local.translation = {0.0f, 0.0f, -2.5f};
    reference.update(f.scene);
    expectMatchesAnalytic(
        reference, light,
        {{moved(kUnitBox, {0.0f, 0.0f, -2.5f}), moved(kUnitBox, {-2.5f, 0.0f, 2.5f})}});
}

TEST(ShadowReference, EditedMeshRebuilds) {
    FloorAndBox f = floorAndBox();
    ShadowReference reference(f.scene);
    reference.update(f.scene);
    Mesh& mesh = *f.scene.node(f.box).renderers[0].mesh;
    const Box wide{{-2.0f, 1.0f, -0.5f}, {2.0f, 2.0f, 0.5f}};
    mesh = *boxMesh(wide);
    mesh.revision = 1;
    mesh.indices.resize(mesh.indices.size() - 6);  // drop the +X face: 10 triangles
    reference.update(f.scene);
    EXPECT_EQ(reference.triangleCount(), 12u);
    expectMatchesAnalytic(reference, kStraightDown, {{wide}});
}

TEST(ShadowReference, RemovingTheCastersRebuilds) {
    FloorAndBox f = floorAndBox();
    ShadowReference reference(f.scene);
    f.scene.node(f.box).renderers.clear();
    reference.update(f.scene);
    EXPECT_EQ(reference.triangleCount(), 2u);
    const Grid grid;
    EXPECT_EQ(countShadowed(reference.visibility(gridPoints(grid), upNormals(grid), kStraightDown)),
              0);
}

// [SECTION] Comparison
// Under the straight-down light the reference shadow is columns and rows 80..119.
constexpr int kShadowLo = 80, kShadowHi = 119;

std::vector<float> squareMask(const Grid& grid, int lo, int hi, int shift) {
    std::vector<float> w(grid.size(), 1.0f);
    for (int row = lo; row <= hi; ++row)
        for (int col = lo + shift; col <= hi + shift; ++col) w[size_t(row) * grid.width + col] = 0;
    return w;
}

ShadowComparison compareFloor(const std::vector<float>& gpu, int band) {
    static FloorAndBox f = floorAndBox();
    static ShadowReference reference(f.scene);
    const Grid grid;
    return compareShadows(floorSurface(grid, gpu), kStraightDown, reference, band);
}

// Wrong pixels farther than `band` from a reference edge, by brute force.
long bruteForceOutsideBand(const Grid& grid, const std::vector<float>& gpu, int band) {
    auto shadowedRef = [](int col, int row) {
        return col >= kShadowLo && col <= kShadowHi && row >= kShadowLo && row <= kShadowHi;
    };
    std::vector<std::pair<int, int>> edges;
    for (int row = 0; row < grid.height; ++row)
        for (int col = 0; col < grid.width; ++col) {
            const bool s = shadowedRef(col, row);
            if (shadowedRef(col - 1, row) != s || shadowedRef(col + 1, row) != s ||
                shadowedRef(col, row - 1) != s || shadowedRef(col, row + 1) != s)
                edges.emplace_back(col, row);
        }
    long outside = 0;
    for (int row = 0; row < grid.height; ++row)
        for (int col = 0; col < grid.width; ++col) {
            if ((gpu[size_t(row) * grid.width + col] < 0.5f) == shadowedRef(col, row)) continue;
            int nearest = std::numeric_limits<int>::max();
            for (auto [ec, er] : edges)
                nearest = std::min(nearest, std::max(std::abs(ec - col), std::abs(er - row)));
            outside += nearest > band;
        }
    return outside;
}

TEST(CompareShadows, PerfectMaskHasNoWrongPixels) {
    const Grid grid;
    const ShadowComparison c = compareFloor(squareMask(grid, kShadowLo, kShadowHi, 0), 1);
    EXPECT_EQ(c.coveredPixels, long(grid.size()));
    EXPECT_EQ(c.wrongPixels, 0);
    EXPECT_EQ(c.outsideBandPixels, 0);
    EXPECT_DOUBLE_EQ(c.iou, 1.0);
    EXPECT_DOUBLE_EQ(c.mismatchPercent, 0.0);
    EXPECT_EQ(c.bandPixels, 1);
    EXPECT_GE(c.referenceMs, 0.0);
}

TEST(CompareShadows, OnePixelShiftStaysInsideTheBand) {
    const Grid grid;
    const std::vector<float> gpu = squareMask(grid, kShadowLo, kShadowHi, 1);
    const ShadowComparison c = compareFloor(gpu, 1);
    EXPECT_EQ(c.wrongPixels, 80);  // column 80 lost, column 120 gained
    EXPECT_EQ(c.falseLit, 40);
    EXPECT_EQ(c.falseShadow, 40);
    EXPECT_EQ(c.outsideBandPixels, 0);
    EXPECT_DOUBLE_EQ(c.mismatchPercent, 80.0 / 400.0);
    EXPECT_DOUBLE_EQ(c.iou, 1560.0 / 1640.0);
    EXPECT_EQ(compareFloor(gpu, 0).outsideBandPixels, 0);  // both wrong columns are edges
}

TEST(CompareShadows, ThreePixelShiftLeavesTheBand) {
    const Grid grid;
    const std::vector<float> gpu = squareMask(grid, kShadowLo, kShadowHi, 3);
    for (int band : {0, 1, 2, 3}) {
        const ShadowComparison c = compareFloor(gpu, band);
        EXPECT_EQ(c.wrongPixels, 240);
        EXPECT_EQ(c.outsideBandPixels, bruteForceOutsideBand(grid, gpu, band)) << band;
    }
    EXPECT_EQ(compareFloor(gpu, 1).outsideBandPixels, 76);  // columns 82 (rows 82..117) and 122
    EXPECT_EQ(compareFloor(gpu, 3).outsideBandPixels, 0);
}

TEST(CompareShadows, GrownAndShrunkMasksSplitFalseShadowAndFalseLit) {
    const Grid grid;
    const std::vector<float> grownMask = squareMask(grid, kShadowLo - 2, kShadowHi + 2, 0);
    const ShadowComparison grown = compareFloor(grownMask, 1);
    EXPECT_EQ(grown.falseShadow, 44 * 44 - 40 * 40);
    EXPECT_EQ(grown.falseLit, 0);
    EXPECT_DOUBLE_EQ(grown.iou, 1600.0 / 1936.0);
    // The lit pixels around the square are edges too: only the outer ring's corners are 2 px
    // from every edge.
    EXPECT_EQ(grown.outsideBandPixels, 4);
    EXPECT_EQ(grown.outsideBandPixels, bruteForceOutsideBand(grid, grownMask, 1));
    const ShadowComparison shrunk =
        compareFloor(squareMask(grid, kShadowLo + 2, kShadowHi - 2, 0), 1);
    EXPECT_EQ(shrunk.falseShadow, 0);
    EXPECT_EQ(shrunk.falseLit, 40 * 40 - 36 * 36);
    EXPECT_DOUBLE_EQ(shrunk.iou, 1296.0 / 1600.0);
}

TEST(CompareShadows, EmptyShadowsHaveIouOne) {
    Scene scene;
    addMesh(scene, "Floor", floorMesh(6.0f));
    ShadowReference reference(scene);
    const Grid grid;
    const ShadowComparison c = compareShadows(
        floorSurface(grid, std::vector<float>(grid.size(), 0.8f)), kStraightDown, reference, 1);
    EXPECT_EQ(c.wrongPixels, 0);
    EXPECT_DOUBLE_EQ(c.iou, 1.0);
    // Every GPU-shadowed pixel is wrong and, with no reference edge, outside the band.
    const ShadowComparison dark = compareShadows(
        floorSurface(grid, std::vector<float>(grid.size(), 0.2f)), kStraightDown, reference, 1);
    EXPECT_EQ(dark.falseShadow, long(grid.size()));
    EXPECT_EQ(dark.outsideBandPixels, long(grid.size()));
    EXPECT_DOUBLE_EQ(dark.iou, 0.0);
    EXPECT_DOUBLE_EQ(dark.mismatchPercent, 100.0);
}

TEST(CompareShadows, PixelsWithoutSurfaceOrLightAreIgnored) {
    FloorAndBox f = floorAndBox();
    ShadowReference reference(f.scene);
    const Grid grid;
    // All wrong (GPU shadowed everywhere), but the left half has no surface and the top rows
    // are out of the light's reach.
    SurfaceBuffer s = floorSurface(grid, std::vector<float>(grid.size(), 0.0f));
    for (int row = 0; row < grid.height; ++row)
        for (int col = 0; col < grid.width; ++col) {
            const size_t i = size_t(row) * grid.width + col;
            if (col < 100) s.positionVisibility[i].w = -1.0f;
            if (row < 20) s.normalReached[i].w = 0.0f;
        }
    const ShadowComparison c = compareShadows(s, kStraightDown, reference, 1);
    EXPECT_EQ(c.coveredPixels, 100 * 180);
    EXPECT_EQ(c.falseShadow, 100 * 180 - 20 * 40);  // the box's right half agrees
    EXPECT_EQ(c.falseLit, 0);
    const uint8_t* uncovered = &c.difference.rgba[(50 * grid.width + 10) * 4];
    EXPECT_EQ(uncovered[0] + uncovered[1] + uncovered[2], 0);
    EXPECT_EQ(uncovered[3], 255);

    SurfaceBuffer none = s;
    for (glm::vec4& pv : none.positionVisibility) pv.w = -1.0f;
    const ShadowComparison empty = compareShadows(none, kStraightDown, reference, 1);
    EXPECT_EQ(empty.coveredPixels, 0);
    EXPECT_DOUBLE_EQ(empty.mismatchPercent, 0.0);
    EXPECT_DOUBLE_EQ(empty.iou, 1.0);
}

TEST(CompareShadows, DifferenceImageColors) {
    const Grid grid;
    std::vector<float> gpu = squareMask(grid, kShadowLo, kShadowHi, 3);
    SurfaceBuffer s = floorSurface(grid, gpu);
    s.positionVisibility[5].w = -1.0f;  // row 0, column 5: no surface
    FloorAndBox f = floorAndBox();
    ShadowReference reference(f.scene);
    const ShadowComparison c = compareShadows(s, kStraightDown, reference, 1);
    ASSERT_EQ(c.difference.width, grid.width);
    ASSERT_EQ(c.difference.height, grid.height);
    ASSERT_EQ(c.difference.rgba.size(), grid.size() * 4);
    auto color = [&](int col, int row) {
        const uint8_t* p = &c.difference.rgba[(size_t(row) * grid.width + col) * 4];
        EXPECT_EQ(p[3], 255);
        return std::vector<int>{p[0], p[1], p[2]};
    };
    EXPECT_EQ(color(5, 0), (std::vector<int>{0, 0, 0}));
    EXPECT_EQ(color(10, 10), (std::vector<int>{90, 90, 90}));
    EXPECT_EQ(color(100, 100), (std::vector<int>{40, 40, 40}));
    EXPECT_EQ(color(80, 100), (std::vector<int>{0, 160, 160}));   // false lit, on the edge
    EXPECT_EQ(color(82, 100), (std::vector<int>{60, 255, 255}));  // false lit, 2 px away
    EXPECT_EQ(color(120, 100), (std::vector<int>{200, 0, 0}));    // false shadow, on the edge
    EXPECT_EQ(color(122, 100), (std::vector<int>{255, 60, 60}));  // false shadow, 2 px away
}

// [SECTION] A full frame
// 1280×720 floor points under a row of boxes and a ball: checks the mask and prints the time
// (docs/benchmarks.md: the bar is a benchmark, not this test).
TEST(CompareShadows, FullFrameMatchesClosedFormAndPrintsTime) {
    const Grid grid{1280, 720, -6.4f, -3.6f, 0.01f};
    Scene scene;
    addMesh(scene, "Floor", floorMesh(8.0f));
    Casters casters;
    for (int i = 0; i < 4; ++i) {
        const Box box{{-5.0f + 2.5f * i, 0.8f, -1.5f}, {-4.2f + 2.5f * i, 1.6f, -0.7f}};
        casters.boxes.push_back(box);
        addMesh(scene, "Box" + std::to_string(i), boxMesh(box));
    }
    casters.spheres.push_back({{0.5f, 1.2f, 1.5f}, 0.7f});
    addMesh(scene, "Ball", sphereMesh(casters.spheres[0], 64, 128));
    ShadowReference reference(scene);
    for (const ShadowLight& light :
         {directional({0.5f, -1.0f, 0.4f}), positional(LightType::Point, {0.0f, 5.0f, 0.0f})}) {
        std::vector<float> gpu;
        for (const glm::vec3& p : gridPoints(grid))
            gpu.push_back(
                float(analyticVisibility(p, {0, 1, 0}, light, casters, 0.0f).value_or(1)));
        const ShadowComparison c = compareShadows(floorSurface(grid, gpu), light, reference, 1);
        EXPECT_EQ(c.coveredPixels, 1280 * 720);
        EXPECT_EQ(c.outsideBandPixels, 0);
        EXPECT_LT(c.mismatchPercent, 0.1);
        EXPECT_GT(c.iou, 0.99);
        std::cout << "1280x720 " << (light.type == LightType::Directional ? "directional" : "point")
                  << ": referenceMs " << c.referenceMs << " on "
                  << std::thread::hardware_concurrency() << " threads, "
                  << reference.triangleCount() << " triangles, " << c.wrongPixels << " wrong px\n";
    }
}

}  // namespace
}  // namespace loom
