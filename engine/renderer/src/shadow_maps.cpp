#include "shadow_maps.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

namespace loom {

// [SECTION] Light-space fitting
static glm::vec3 upFor(glm::vec3 direction) {
    return std::abs(direction.y) > 0.99f ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0);
}

static std::array<glm::vec3, 8> corners(const Bounds& b) {
    std::array<glm::vec3, 8> c;
    for (int i = 0; i < 8; ++i)
        c[i] = {i & 1 ? b.max.x : b.min.x, i & 2 ? b.max.y : b.min.y, i & 4 ? b.max.z : b.min.z};
    return c;
}

static float farthest(glm::vec3 from, const Bounds& b) {
    float d = 0.0f;
    for (glm::vec3 c : corners(b)) d = std::max(d, glm::length(c - from));
    return d;
}

static float nearest(glm::vec3 from, const Bounds& b) {
    return glm::length(glm::clamp(from, b.min, b.max) - from);
}

// The camera frustum's corners, its far end cut where the scene ends.
static std::array<glm::vec3, 8> frustumCorners(const View& camera, const Bounds& scene) {
    glm::mat4 inverse = glm::inverse(camera.projection * camera.view);
    float reach = farthest(camera.position, scene);
    std::array<glm::vec3, 8> out;
    for (int i = 0; i < 4; ++i) {
        glm::vec2 ndc(i & 1 ? 1.0f : -1.0f, i & 2 ? 1.0f : -1.0f);
        glm::vec4 n = inverse * glm::vec4(ndc, -1.0f, 1.0f);
        glm::vec4 m = inverse * glm::vec4(ndc, 0.0f, 1.0f);
        glm::vec3 nearPoint = glm::vec3(n) / n.w, midPoint = glm::vec3(m) / m.w;
        out[i] = nearPoint;
        out[i + 4] = nearPoint + glm::normalize(midPoint - nearPoint) * reach;
    }
    return out;
}

ShadowProjection fitDirectional(glm::vec3 direction, const View& camera, const Bounds& scene,
                                int resolution) {
    glm::mat4 view = glm::lookAt(glm::vec3(0.0f), direction, upFor(direction));
    Bounds seen{glm::vec3(1e30f), glm::vec3(-1e30f)}, all = seen;
    for (glm::vec3 c : frustumCorners(camera, scene)) {
        glm::vec3 p = glm::vec3(view * glm::vec4(c, 1.0f));
        seen.min = glm::min(seen.min, p), seen.max = glm::max(seen.max, p);
    }
    for (glm::vec3 c : corners(scene)) {
        glm::vec3 p = glm::vec3(view * glm::vec4(c, 1.0f));
        all.min = glm::min(all.min, p), all.max = glm::max(all.max, p);
    }
    glm::vec2 lo = glm::max(glm::vec2(seen.min), glm::vec2(all.min));
    glm::vec2 hi = glm::min(glm::vec2(seen.max), glm::vec2(all.max));
    if (lo.x >= hi.x || lo.y >= hi.y) lo = glm::vec2(all.min), hi = glm::vec2(all.max);
    // Quantise the extent (square) to steps of 1/64 of the scene, snap the centre to texels.
    float diagonal = std::max(glm::length(scene.max - scene.min), 1e-3f);
    float step = diagonal / 64.0f;
    float extent = std::ceil(std::max(hi.x - lo.x, hi.y - lo.y) / step + 1.0f) * step;
    float texel = extent / float(resolution);
    glm::vec2 centre = glm::floor((lo + hi) * 0.5f / texel) * texel;
    float margin = diagonal * 0.01f;
    glm::mat4 projection =
        glm::ortho(centre.x - extent / 2, centre.x + extent / 2, centre.y - extent / 2,
                   centre.y + extent / 2, -all.max.z - margin, -all.min.z + margin);
    ShadowProjection out;
    out.viewProj[0] = projection * view;
    out.texelWorld = texel;
    return out;
}

static void perspectiveRange(glm::vec3 position, float range, const Bounds& scene, float& n,
                             float& f) {
    float diagonal = std::max(glm::length(scene.max - scene.min), 1e-3f);
    f = farthest(position, scene) * 1.01f;
    if (range > 0.0f) f = std::min(f, range);
    // As far out as possible for depth precision, but never past the nearest geometry.
    n = std::clamp(nearest(position, scene) * 0.5f, diagonal * 1e-3f, f * 0.5f);
}

ShadowProjection fitSpot(glm::vec3 position, glm::vec3 direction, float outerCone, float range,
                         const Bounds& scene, int resolution) {
    ShadowProjection out;
    perspectiveRange(position, range, scene, out.nearPlane, out.farPlane);
    float fov = std::min(2.0f * outerCone + 4.0f / float(resolution), 3.0f);
    glm::mat4 view = glm::lookAt(position, position + direction, upFor(direction));
    out.viewProj[0] = glm::perspective(fov, 1.0f, out.nearPlane, out.farPlane) * view;
    out.texelWorld = 2.0f * std::tan(fov * 0.5f) / float(resolution);
    return out;
}

ShadowProjection fitPoint(glm::vec3 position, float range, const Bounds& scene, int resolution) {
    ShadowProjection out;
    perspectiveRange(position, range, scene, out.nearPlane, out.farPlane);
    // GL cube face order +X -X +Y -Y +Z -Z, with the up vectors the cube map lookup expects.
    const glm::vec3 look[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    const glm::vec3 up[6] = {{0, -1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}, {0, -1, 0}, {0, -1, 0}};
    glm::mat4 projection =
        glm::perspective(glm::half_pi<float>(), 1.0f, out.nearPlane, out.farPlane);
    for (int f = 0; f < 6; ++f)
        out.viewProj[f] = projection * glm::lookAt(position, position + look[f], up[f]);
    out.faces = 6;
    out.texelWorld = 2.0f / float(resolution);
    return out;
}

// [SECTION] GL resources
static void compareParameters(GLuint texture) {
    glTextureParameteri(texture, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTextureParameteri(texture, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTextureParameteri(texture, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTextureParameteri(texture, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTextureParameteri(texture, GL_TEXTURE_WRAP_R, GL_CLAMP_TO_EDGE);
    glTextureParameteri(texture, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
    glTextureParameteri(texture, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
}

ShadowMap::~ShadowMap() {
    glDeleteFramebuffers(1, &framebuffer);
    glDeleteTextures(1, &texture);
}

void ShadowMap::allocate(bool wantCube, int wantResolution) {
    if (texture && cube == wantCube && resolution == wantResolution) return;
    glDeleteFramebuffers(1, &framebuffer);
    glDeleteTextures(1, &texture);
    cube = wantCube;
    resolution = wantResolution;
    glCreateTextures(cube ? GL_TEXTURE_CUBE_MAP : GL_TEXTURE_2D, 1, &texture);
    // 16-bit depth, as Unity's URP: half the memory of 32-bit float (a 2048 cube map is 48 MiB
    // instead of 96) and on llvmpipe a cheaper lookup (`loom bench frame --flat` 35 -> 30 ms on
    // entrance.gltf, alternated with the old build). The entrance image changes by at most 3/255
    // and the Embree checks give the same wrong pixels; glPolygonOffset's units follow the format's
    // precision.
    glTextureStorage2D(texture, 1, GL_DEPTH_COMPONENT16, resolution, resolution);
    compareParameters(texture);
    glCreateFramebuffers(1, &framebuffer);
    glNamedFramebufferDrawBuffer(framebuffer, GL_NONE);
    glNamedFramebufferReadBuffer(framebuffer, GL_NONE);
}

void ShadowMap::bindFace(int face) const {
    if (cube)
        glNamedFramebufferTextureLayer(framebuffer, GL_DEPTH_ATTACHMENT, texture, 0, face);
    else
        glNamedFramebufferTexture(framebuffer, GL_DEPTH_ATTACHMENT, texture, 0);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
    glViewport(0, 0, resolution, resolution);
}

ShadowFallback::~ShadowFallback() {
    glDeleteTextures(1, &texture2D);
    glDeleteTextures(1, &cube);
}

void ShadowFallback::create() {
    if (texture2D) return;
    const float one[6] = {1, 1, 1, 1, 1, 1};
    glCreateTextures(GL_TEXTURE_2D, 1, &texture2D);
    glTextureStorage2D(texture2D, 1, GL_DEPTH_COMPONENT32F, 1, 1);
    glTextureSubImage2D(texture2D, 0, 0, 0, 1, 1, GL_DEPTH_COMPONENT, GL_FLOAT, one);
    compareParameters(texture2D);
    glCreateTextures(GL_TEXTURE_CUBE_MAP, 1, &cube);
    glTextureStorage2D(cube, 1, GL_DEPTH_COMPONENT32F, 1, 1);
    glTextureSubImage3D(cube, 0, 0, 0, 0, 1, 1, 6, GL_DEPTH_COMPONENT, GL_FLOAT, one);
    compareParameters(cube);
}

// [SECTION] The shadow debug render's targets
ShadowDebugTargets::ShadowDebugTargets(int w, int h) : width(w), height(h) {
    glCreateTextures(GL_TEXTURE_2D, 2, colors);
    for (GLuint c : colors) glTextureStorage2D(c, 1, GL_RGBA32F, width, height);
    glCreateRenderbuffers(1, &depth);
    glNamedRenderbufferStorage(depth, GL_DEPTH_COMPONENT32F, width, height);
    glCreateFramebuffers(1, &framebuffer);
    glNamedFramebufferTexture(framebuffer, GL_COLOR_ATTACHMENT0, colors[0], 0);
    glNamedFramebufferTexture(framebuffer, GL_COLOR_ATTACHMENT1, colors[1], 0);
    glNamedFramebufferRenderbuffer(framebuffer, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
    const GLenum buffers[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    glNamedFramebufferDrawBuffers(framebuffer, 2, buffers);
}

ShadowDebugTargets::~ShadowDebugTargets() {
    glDeleteFramebuffers(1, &framebuffer);
    glDeleteTextures(2, colors);
    glDeleteRenderbuffers(1, &depth);
}

void ShadowDebugTargets::read(int attachment, std::vector<glm::vec4>& out) const {
    out.resize(size_t(width) * height);  // no new memory when it has the size (no page faults)
    glNamedFramebufferReadBuffer(framebuffer, GL_COLOR_ATTACHMENT0 + attachment);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer);
    glReadPixels(0, 0, width, height, GL_RGBA, GL_FLOAT, out.data());
}

}  // namespace loom
