#pragma once
// Helpers for rendering tests: an offscreen GPU, scenes built in code, pixel comparisons.
#include <engine/renderer.h>
#include <gtest/gtest.h>

#include <glm/gtc/quaternion.hpp>
#define GLM_ENABLE_EXPERIMENTAL
#include <glm/gtx/quaternion.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "test_files.h"

namespace loom::test {

inline std::string sourcePath(const std::string& relative) {
    return std::string(LOOM_SOURCE_DIR) + "/" + relative;
}

// One offscreen GL context per test process.
inline GpuContext& gpu() {
    static std::unique_ptr<GpuContext> context = [] {
        std::string error;
        auto c = GpuContext::createOffscreen(error);
        if (!c) ADD_FAILURE() << error;
        return c;
    }();
    return *context;
}

// A square in the XZ plane, facing +Y, `half` wide each way.
inline std::shared_ptr<Mesh> floorMesh(float half) {
    auto mesh = std::make_shared<Mesh>();
    mesh->name = "floor";
    for (int i = 0; i < 4; ++i) {
        Vertex v;
        float x = (i & 1) ? half : -half, z = (i & 2) ? half : -half;
        v.position = {x, 0.0f, z};
        v.normal = {0.0f, 1.0f, 0.0f};
        v.tangent = {1.0f, 0.0f, 0.0f, 1.0f};
        v.uv0 = {(i & 1) ? 1.0f : 0.0f, (i & 2) ? 1.0f : 0.0f};
        mesh->vertices.push_back(v);
    }
    mesh->indices = {0, 2, 1, 1, 2, 3};
    mesh->computeBounds();
    return mesh;
}

inline NodeId addMeshNode(Scene& scene, const std::string& name, std::shared_ptr<Mesh> mesh,
                          std::shared_ptr<Material> material, glm::vec3 at = glm::vec3(0.0f)) {
    Node node;
    node.name = name;
    node.local.translation = at;
    node.renderers.push_back({std::move(mesh), std::move(material), true, true});
    return scene.add(std::move(node));
}

// Rotation that makes a node's -Z axis (where lights shine and cameras look) point along `dir`.
inline glm::quat facing(glm::vec3 dir) {
    return glm::rotation(glm::vec3(0.0f, 0.0f, -1.0f), glm::normalize(dir));
}

// An orthographic camera looking straight down at the XZ square [-half, half]^2: pixel
// (column c, row r from the top) of a W x H image sees world point
// x = -half + 2 half (c + 0.5) / W, z = -half + 2 half (r + 0.5) / H.
inline NodeId addTopCamera(Scene& scene, float half) {
    Node node;
    node.name = "Top";
    node.local.translation = {0.0f, 5.0f, 0.0f};
    // -90 degrees about X: looks down -Y with the camera's up along world -Z.
    node.local.rotation = glm::angleAxis(-1.5707963f, glm::vec3(1, 0, 0));
    Camera camera;
    camera.perspective = false;
    camera.xmag = camera.ymag = half;
    camera.znear = 0.1f;
    camera.zfar = 20.0f;
    node.camera = camera;
    return scene.add(std::move(node));
}

inline NodeId addLight(Scene& scene, const Light& light, glm::vec3 at, glm::vec3 dir) {
    Node node;
    node.name = "Light";
    node.local.translation = at;
    node.local.rotation = facing(dir);
    node.light = light;
    return scene.add(std::move(node));
}

inline glm::u8vec4 pixel(const Image& image, int column, int row) {
    const uint8_t* p = &image.rgba[(size_t(row) * image.width + column) * 4];
    return {p[0], p[1], p[2], p[3]};
}

// The largest difference of any channel of any pixel (256 when the sizes differ).
inline int maxChannelDifference(const Image& a, const Image& b) {
    if (a.width != b.width || a.height != b.height || a.rgba.size() != b.rgba.size()) return 256;
    int worst = 0;
    for (size_t i = 0; i < a.rgba.size(); ++i)
        worst = std::max(worst, std::abs(int(a.rgba[i]) - int(b.rgba[i])));
    return worst;
}

// The pixels of two images in which any color channel differs by more than 2 (-1 when the
// sizes differ): "the object looks different", beside rounding.
inline int differingPixels(const Image& a, const Image& b) {
    if (a.width != b.width || a.height != b.height) return -1;
    int count = 0;
    for (size_t i = 0; i + 3 < a.rgba.size(); i += 4)
        for (size_t c = 0; c < 3; ++c)
            if (std::abs(int(a.rgba[i + c]) - int(b.rgba[i + c])) > 2) {
                ++count;
                break;
            }
    return count;
}

// The peak signal-to-noise ratio of `b` against `a` over the colour channels, in dB (as image
// tools compute it: 10 log10(255^2 / mean squared error)); infinity for equal images, 0 when
// the sizes differ.
inline double psnr(const Image& a, const Image& b) {
    if (a.width != b.width || a.height != b.height || a.rgba.size() != b.rgba.size()) return 0.0;
    double sum = 0.0;
    size_t n = 0;
    for (size_t i = 0; i + 3 < a.rgba.size(); i += 4)
        for (size_t c = 0; c < 3; ++c, ++n) {
            double d = double(a.rgba[i + c]) - double(b.rgba[i + c]);
            sum += d * d;
        }
    if (sum == 0.0) return std::numeric_limits<double>::infinity();
    return 10.0 * std::log10(255.0 * 255.0 / (sum / double(n)));
}

inline float srgbEncode(float linear) {
    linear = std::clamp(linear, 0.0f, 1.0f);
    return linear <= 0.0031308f ? 12.92f * linear : 1.055f * std::pow(linear, 1.0f / 2.4f) - 0.055f;
}

inline void writeFile(const std::filesystem::path& path, const std::string& text) {
    std::filesystem::create_directories(path.parent_path());
    std::ofstream(path, std::ios::binary) << text;
}

// A fresh folder `name` in this test's folder.
inline std::filesystem::path scratchDir(const std::string& name) {
    auto dir = testDir() / name;
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

// A content scene's test name, for a parameterized suite: "shadow-wall-spot" -> "wall_spot".
inline std::string sceneName(const testing::TestParamInfo<std::string>& param) {
    std::string name = param.param.substr(7);
    for (char& c : name)
        if (c == '-') c = '_';
    return name;
}

}  // namespace loom::test
