// The Embree reference for shadows (docs/shadows.md): world-space caster triangles in one Embree
// scene, occlusion rays in packets on all cores, and the pixel-by-pixel comparison with the
// GPU's shadow mask.
#include "engine/shadow_reference.h"

#include <embree3/rtcore.h>

#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>

#include <algorithm>
#include <atomic>
#include <cassert>
#include <chrono>
#include <cmath>
#include <functional>
#include <iostream>
#include <limits>
#include <thread>

#if defined(__SSE2__)
#include <xmmintrin.h>
#endif

namespace loom {

namespace {

// [SECTION] Embree device
const char* errorName(RTCError code) {
    switch (code) {
        case RTC_ERROR_NONE: return "no error";
        case RTC_ERROR_UNKNOWN: return "unknown error";
        case RTC_ERROR_INVALID_ARGUMENT: return "invalid argument";
        case RTC_ERROR_INVALID_OPERATION: return "invalid operation";
        case RTC_ERROR_OUT_OF_MEMORY: return "out of memory";
        case RTC_ERROR_UNSUPPORTED_CPU: return "unsupported CPU";
        case RTC_ERROR_CANCELLED: return "cancelled";
    }
    return "unrecognised error";
}

void reportEmbreeError(void*, RTCError code, const char* message) {
    std::cerr << "embree: " << errorName(code) << ": " << (message ? message : "") << '\n';
}

RTCDevice newDevice() {
    RTCDevice device = rtcNewDevice(nullptr);
    if (!device) {
        std::cerr << "embree: cannot create a device: " << errorName(rtcGetDeviceError(nullptr))
                  << "; shadow rays will not be traced\n";
        return nullptr;
    }
    rtcSetDeviceErrorFunction(device, reportEmbreeError, nullptr);
    return device;
}

// Embree asks for flush-to-zero and denormals-are-zero on tracing threads; the caller's own
// floating-point mode is restored afterwards.
class FlushDenormals {
public:
#if defined(__SSE2__)
    FlushDenormals() : mSaved(_mm_getcsr()) {
        _mm_setcsr(mSaved | 0x8040u);
    }
    ~FlushDenormals() {
        _mm_setcsr(mSaved);
    }

private:
    unsigned mSaved;
#endif
};

// [SECTION] Casters
// What decides between a refit and a rebuild.
struct CasterKey {
    NodeId node = kNoNode;
    size_t renderer = 0;
    const Mesh* mesh = nullptr;
    uint64_t revision = 0;
    size_t vertexCount = 0;
    bool operator==(const CasterKey&) const = default;
};

struct Caster {
    CasterKey key;
    RTCGeometry geometry = nullptr;  // null when the mesh has no valid triangle
};

std::vector<CasterKey> collectCasters(const Scene& scene) {
    std::vector<CasterKey> keys;
    for (NodeId id = 0; id < scene.nodes.size(); ++id) {
        const std::vector<MeshRenderer>& renderers = scene.nodes[id].renderers;
        for (size_t r = 0; r < renderers.size(); ++r) {
            const Mesh* mesh = renderers[r].mesh.get();
            if (!mesh || !renderers[r].castShadows) continue;
            keys.push_back({id, r, mesh, mesh->revision, mesh->vertices.size()});
        }
    }
    return keys;
}

// Triangles whose three indices name existing vertices; bad content is dropped, not read.
std::vector<uint32_t> validTriangles(const Mesh& mesh) {
    std::vector<uint32_t> out;
    out.reserve(mesh.indices.size());
    const size_t count = mesh.vertices.size();
    for (size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
        const uint32_t* t = &mesh.indices[i];
        if (t[0] < count && t[1] < count && t[2] < count) out.insert(out.end(), t, t + 3);
    }
    return out;
}

void writeWorldVertices(const Mesh& mesh, const glm::mat4& world, float* out) {
    for (const Vertex& v : mesh.vertices) {
        const glm::vec4 p = world * glm::vec4(v.position, 1.0f);
        *out++ = p.x;
        *out++ = p.y;
        *out++ = p.z;
    }
}

// Null when the mesh has no valid triangle or Embree refused it (it reports why).
RTCGeometry newGeometry(RTCDevice device, const Mesh& mesh, const std::vector<uint32_t>& triangles,
                        const glm::mat4& world, RTCBuildQuality quality) {
    if (triangles.empty()) return nullptr;
    RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    if (!geometry) return nullptr;
    rtcSetGeometryBuildQuality(geometry, quality);
    auto* vertices = static_cast<float*>(
        rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                3 * sizeof(float), mesh.vertices.size()));
    auto* indices = static_cast<uint32_t*>(
        rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                3 * sizeof(uint32_t), triangles.size() / 3));
    if (!vertices || !indices) {
        rtcReleaseGeometry(geometry);
        return nullptr;
    }
    writeWorldVertices(mesh, world, vertices);
    std::copy(triangles.begin(), triangles.end(), indices);
    rtcCommitGeometry(geometry);
    return geometry;
}

// Ray offsets scale with the whole scene (receivers included), not only with the casters.
float offsetEpsilon(const Scene& scene) {
    Bounds all{glm::vec3(std::numeric_limits<float>::max()),
               glm::vec3(std::numeric_limits<float>::lowest())};
    for (NodeId id = 0; id < scene.nodes.size(); ++id)
        for (const MeshRenderer& r : scene.nodes[id].renderers) {
            if (!r.mesh || r.mesh->vertices.empty()) continue;
            const Bounds b = r.mesh->bounds.transformed(scene.worldMatrix(id));
            all.min = glm::min(all.min, b.min);
            all.max = glm::max(all.max, b.max);
        }
    if (all.min.x > all.max.x) return 1e-5f;
    const float diagonal = glm::length(all.max - all.min);
    return std::isfinite(diagonal) ? std::max(1e-4f * diagonal, 1e-5f) : 1e-5f;
}

// [SECTION] Shadow rays
struct ShadowRay {
    bool trace = false;
    uint8_t visibility = 0;  // the answer when no ray is needed
    glm::vec3 origin{0.0f};
    glm::vec3 direction{0.0f};
    float tnear = 0.0f;
    float tfar = 0.0f;
};

ShadowRay shadowRay(const glm::vec3& p, const glm::vec3& n, const ShadowLight& light,
                    float epsilon) {
    ShadowRay ray;
    const bool directional = light.type == LightType::Directional;
    const glm::vec3 toLight = directional ? -light.direction : light.position - p;
    if (!(glm::dot(n, toLight) > 0.0f)) return ray;  // faces away (or NaN): shadowed
    // From the exact point, skipping the first `epsilon` along the ray (the surface itself):
    // an offset along the normal would move the reference's shadow edges.
    ray.origin = p;
    ray.tnear = epsilon;
    if (directional) {
        ray.direction = glm::normalize(toLight);
        ray.tfar = std::numeric_limits<float>::infinity();
    } else {
        const glm::vec3 path = light.position - ray.origin;
        const float distance = glm::length(path);
        if (!(distance > epsilon)) {
            ray.visibility = 1;  // the light sits on the surface: nothing can be in between
            return ray;
        }
        ray.direction = path / distance;
        ray.tfar = distance - epsilon;
    }
    ray.trace = true;
    return ray;
}

inline void occluded(const int* valid, RTCScene scene, RTCIntersectContext* context,
                     RTCRay8* rays) {
    rtcOccluded8(valid, scene, context, rays);
}

inline void occluded(const int* valid, RTCScene scene, RTCIntersectContext* context,
                     RTCRay16* rays) {
    rtcOccluded16(valid, scene, context, rays);
}

template <typename Packet>
void setLane(Packet& rays, int lane, const ShadowRay& ray) {
    rays.org_x[lane] = ray.origin.x;
    rays.org_y[lane] = ray.origin.y;
    rays.org_z[lane] = ray.origin.z;
    rays.dir_x[lane] = ray.direction.x;
    rays.dir_y[lane] = ray.direction.y;
    rays.dir_z[lane] = ray.direction.z;
    rays.tnear[lane] = ray.tnear;
    rays.tfar[lane] = ray.tfar;
    rays.mask[lane] = 0xffffffffu;
    rays.id[lane] = unsigned(lane);
}

// One run of consecutive points, `kWidth` rays a packet; occluded rays come back with
// tfar = -inf.
template <typename Packet, int kWidth>
void traceRun(RTCScene scene, const glm::vec3* points, const glm::vec3* normals, size_t count,
              const ShadowLight& light, float epsilon, uint8_t* out) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    for (size_t base = 0; base < count; base += kWidth) {
        Packet rays{};
        alignas(64) int valid[kWidth] = {};  // Embree reads the mask as one vector
        bool any = false;
        for (int lane = 0; lane < kWidth && base + lane < count; ++lane) {
            const ShadowRay ray =
                shadowRay(points[base + lane], normals[base + lane], light, epsilon);
            out[base + lane] = ray.trace ? 1 : ray.visibility;  // 1: no caster at all
            if (!ray.trace || !scene) continue;
            setLane(rays, lane, ray);
            valid[lane] = -1;
            any = true;
        }
        if (!any) continue;
        occluded(valid, scene, &context, &rays);
        for (int lane = 0; lane < kWidth; ++lane)
            if (valid[lane]) out[base + lane] = rays.tfar[lane] >= 0.0f ? 1 : 0;
    }
}

bool isCovered(const SurfaceBuffer& gpu, size_t i) {
    return gpu.positionVisibility[i].w >= 0.0f && gpu.normalReached[i].w > 0.5f;
}

// One run of consecutive pixels of a shadow debug render: the covered ones' rays `kWidth` a
// packet, as traceRun traces points; state -1 for the others.
template <typename Packet, int kWidth>
void traceSurfaces(RTCScene scene, const SurfaceBuffer& gpu, size_t begin, size_t end,
                   const ShadowLight& light, float epsilon, int8_t* state) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    size_t i = begin;
    while (i < end) {
        Packet rays{};
        alignas(64) int valid[kWidth] = {};  // Embree reads the mask as one vector
        size_t pixel[kWidth] = {};
        int lanes = 0;
        for (; i < end && lanes < kWidth; ++i) {
            if (!isCovered(gpu, i)) {
                state[i] = -1;
                continue;
            }
            const glm::vec3 n(gpu.normalReached[i]);
            const float length = glm::length(n);
            const ShadowRay ray = shadowRay(glm::vec3(gpu.positionVisibility[i]),
                                            length > 0.0f ? n / length : n, light, epsilon);
            state[i] = ray.trace ? 1 : int8_t(ray.visibility);  // 1: no caster at all
            if (!ray.trace || !scene) continue;
            setLane(rays, lanes, ray);
            valid[lanes] = -1;
            pixel[lanes++] = i;
        }
        if (lanes == 0) continue;
        occluded(valid, scene, &context, &rays);
        for (int lane = 0; lane < lanes; ++lane)
            state[pixel[lane]] = rays.tfar[lane] >= 0.0f ? 1 : 0;
    }
}

// Blocks of consecutive points handed out to every core; the calling thread works too.
void forEachBlock(size_t count, size_t blockSize,
                  const std::function<void(size_t begin, size_t end)>& work) {
    const size_t blocks = (count + blockSize - 1) / blockSize;
    const size_t threads =
        std::min<size_t>(std::max(1u, std::thread::hardware_concurrency()), blocks);
    std::atomic<size_t> next{0};
    auto worker = [&] {
        [[maybe_unused]] FlushDenormals flush;
        for (size_t b = next++; b < blocks; b = next++)
            work(b * blockSize, std::min(count, (b + 1) * blockSize));
    };
    std::vector<std::jthread> pool;
    for (size_t t = 1; t < threads; ++t) pool.emplace_back(worker);
    if (threads > 0) worker();
}

}  // namespace

// [SECTION] ShadowReference
struct ShadowReference::Impl {
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    std::vector<Caster> casters;
    // A first build is static and of high quality (what `loom shadowcheck` traces); the
    // first transform-only update rebuilds it refittable, and later ones refit.
    bool refittable = false;
    size_t triangles = 0;
    float epsilon = 1e-5f;
    bool wideRays = false;  // 16-ray packets are native on this CPU

    ~Impl() {
        releaseScene();
        if (device) rtcReleaseDevice(device);
    }

    void releaseScene() {
        for (Caster& c : casters)
            if (c.geometry) rtcReleaseGeometry(c.geometry);
        casters.clear();
        if (scene) rtcReleaseScene(scene);
        scene = nullptr;
        triangles = 0;
    }

    void rebuild(const Scene& source, std::vector<CasterKey> keys, bool makeRefittable);
    void refit(const Scene& source);
};

void ShadowReference::Impl::rebuild(const Scene& source, std::vector<CasterKey> keys,
                                    bool makeRefittable) {
    releaseScene();
    refittable = makeRefittable;
    epsilon = offsetEpsilon(source);
    if (!device) return;
    scene = rtcNewScene(device);
    if (!scene) return;
    rtcSetSceneFlags(scene, refittable ? RTC_SCENE_FLAG_DYNAMIC : RTC_SCENE_FLAG_NONE);
    rtcSetSceneBuildQuality(scene, refittable ? RTC_BUILD_QUALITY_MEDIUM : RTC_BUILD_QUALITY_HIGH);
    const RTCBuildQuality quality = refittable ? RTC_BUILD_QUALITY_REFIT : RTC_BUILD_QUALITY_HIGH;
    for (const CasterKey& key : keys) {
        const std::vector<uint32_t> valid = validTriangles(*key.mesh);
        RTCGeometry geometry =
            newGeometry(device, *key.mesh, valid, source.worldMatrix(key.node), quality);
        if (geometry) {
            rtcAttachGeometry(scene, geometry);
            triangles += valid.size() / 3;
        }
        casters.push_back({key, geometry});
    }
    rtcCommitScene(scene);
}

void ShadowReference::Impl::refit(const Scene& source) {
    epsilon = offsetEpsilon(source);
    if (!scene) return;
    for (const Caster& c : casters) {
        if (!c.geometry) continue;
        auto* vertices =
            static_cast<float*>(rtcGetGeometryBufferData(c.geometry, RTC_BUFFER_TYPE_VERTEX, 0));
        if (!vertices) continue;
        writeWorldVertices(*c.key.mesh, source.worldMatrix(c.key.node), vertices);
        rtcUpdateGeometryBuffer(c.geometry, RTC_BUFFER_TYPE_VERTEX, 0);
        rtcCommitGeometry(c.geometry);
    }
    rtcCommitScene(scene);
}

ShadowReference::ShadowReference(const Scene& scene) : mImpl(std::make_unique<Impl>()) {
    mImpl->device = newDevice();
    if (mImpl->device)
        mImpl->wideRays =
            rtcGetDeviceProperty(mImpl->device, RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED) != 0;
    mImpl->rebuild(scene, collectCasters(scene), false);
}

ShadowReference::~ShadowReference() = default;

void ShadowReference::update(const Scene& scene) {
    std::vector<CasterKey> keys = collectCasters(scene);
    const bool sameCasters =
        keys.size() == mImpl->casters.size() &&
        std::equal(keys.begin(), keys.end(), mImpl->casters.begin(),
                   [](const CasterKey& k, const Caster& c) { return k == c.key; });
    if (sameCasters && mImpl->refittable)
        mImpl->refit(scene);
    else
        mImpl->rebuild(scene, std::move(keys), sameCasters || mImpl->refittable);
}

std::vector<uint8_t> ShadowReference::visibility(const std::vector<glm::vec3>& points,
                                                 const std::vector<glm::vec3>& normals,
                                                 const ShadowLight& light) const {
    assert(points.size() == normals.size());
    const size_t count = std::min(points.size(), normals.size());
    std::vector<uint8_t> out(count, 0);
    ShadowLight unit = light;
    if (light.type == LightType::Directional && glm::length(light.direction) > 0.0f)
        unit.direction = glm::normalize(light.direction);
    const Impl& impl = *mImpl;
    forEachBlock(count, 1024, [&](size_t begin, size_t end) {
        if (impl.wideRays)
            traceRun<RTCRay16, 16>(impl.scene, &points[begin], &normals[begin], end - begin, unit,
                                   impl.epsilon, &out[begin]);
        else
            traceRun<RTCRay8, 8>(impl.scene, &points[begin], &normals[begin], end - begin, unit,
                                 impl.epsilon, &out[begin]);
    });
    return out;
}

void ShadowReference::visibility(const SurfaceBuffer& surfaces, const ShadowLight& light,
                                 std::vector<int8_t>& state) const {
    const size_t count =
        std::min(surfaces.positionVisibility.size(), surfaces.normalReached.size());
    state.resize(count);
    ShadowLight unit = light;
    if (light.type == LightType::Directional && glm::length(light.direction) > 0.0f)
        unit.direction = glm::normalize(light.direction);
    const Impl& impl = *mImpl;
    forEachBlock(count, 4096, [&](size_t begin, size_t end) {
        if (impl.wideRays)
            traceSurfaces<RTCRay16, 16>(impl.scene, surfaces, begin, end, unit, impl.epsilon,
                                        state.data());
        else
            traceSurfaces<RTCRay8, 8>(impl.scene, surfaces, begin, end, unit, impl.epsilon,
                                      state.data());
    });
}

size_t ShadowReference::triangleCount() const {
    return mImpl->triangles;
}

// [SECTION] Comparison
ShadowLight shadowLightOf(const Scene& scene, NodeId light) {
    const glm::mat4 world = scene.worldMatrix(light);
    const LightType type =
        scene.node(light).light ? scene.node(light).light->type : LightType::Point;
    return {type, glm::vec3(world[3]), glm::normalize(glm::vec3(world * glm::vec4(0, 0, -1, 0)))};
}

namespace {

constexpr int8_t kNotCovered = -1;
constexpr int8_t kShadowed = 0;
constexpr int8_t kLit = 1;

bool isReferenceEdge(const std::vector<int8_t>& state, int width, int height, int x, int y) {
    const int8_t s = state[size_t(y) * width + x];
    if (s == kNotCovered) return false;
    const int dx[4] = {-1, 1, 0, 0};
    const int dy[4] = {0, 0, -1, 1};
    for (int k = 0; k < 4; ++k) {
        const int nx = x + dx[k], ny = y + dy[k];
        if (nx < 0 || ny < 0 || nx >= width || ny >= height) continue;
        const int8_t t = state[size_t(ny) * width + nx];
        if (t != kNotCovered && t != s) return true;
    }
    return false;
}

// Chebyshev distance to the nearest reference edge pixel: a two-pass chamfer with unit
// weights on all eight neighbours, which is exact for that metric. Into `d`.
void edgeDistance(const std::vector<int8_t>& state, int width, int height, std::vector<int>& d) {
    const int far = std::numeric_limits<int>::max() / 2;
    d.assign(state.size(), far);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            if (isReferenceEdge(state, width, height, x, y)) d[size_t(y) * width + x] = 0;
    auto relax = [&](int x, int y, int nx, int ny) {
        if (nx < 0 || ny < 0 || nx >= width || ny >= height) return;
        int& here = d[size_t(y) * width + x];
        here = std::min(here, d[size_t(ny) * width + nx] + 1);
    };
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            relax(x, y, x - 1, y);
            relax(x, y, x - 1, y - 1);
            relax(x, y, x, y - 1);
            relax(x, y, x + 1, y - 1);
        }
    for (int y = height - 1; y >= 0; --y)
        for (int x = width - 1; x >= 0; --x) {
            relax(x, y, x + 1, y);
            relax(x, y, x + 1, y + 1);
            relax(x, y, x, y + 1);
            relax(x, y, x - 1, y + 1);
        }
}

struct Rgb {
    uint8_t r, g, b;
};

constexpr Rgb kNotCoveredColor{0, 0, 0};
constexpr Rgb kAgreeLit{90, 90, 90};
constexpr Rgb kAgreeShadowed{40, 40, 40};
constexpr Rgb kFalseShadow[2] = {{200, 0, 0}, {255, 60, 60}};  // inside, outside the band
constexpr Rgb kFalseLit[2] = {{0, 160, 160}, {60, 255, 255}};

void setPixel(Image& image, size_t i, Rgb color) {
    uint8_t* p = &image.rgba[i * 4];
    p[0] = color.r;
    p[1] = color.g;
    p[2] = color.b;
    p[3] = 255;
}

// The difference image's colour of a verdict.
Rgb differenceColor(ShadowVerdict v) {
    switch (v) {
        case ShadowVerdict::NotCompared: return kNotCoveredColor;
        case ShadowVerdict::Lit: return kAgreeLit;
        case ShadowVerdict::Shadowed: return kAgreeShadowed;
        case ShadowVerdict::FalseShadow: return kFalseShadow[0];
        case ShadowVerdict::FalseLit: return kFalseLit[0];
        case ShadowVerdict::FalseShadowOut: return kFalseShadow[1];
        case ShadowVerdict::FalseLitOut: return kFalseLit[1];
    }
    return kNotCoveredColor;
}

// Counts one covered pixel and gives its verdict.
ShadowVerdict comparePixel(ShadowComparison& c, bool gpuShadowed, bool referenceShadowed,
                           bool outsideBand, long& bothShadowed, long& eitherShadowed) {
    bothShadowed += gpuShadowed && referenceShadowed;
    eitherShadowed += gpuShadowed || referenceShadowed;
    if (gpuShadowed == referenceShadowed)
        return gpuShadowed ? ShadowVerdict::Shadowed : ShadowVerdict::Lit;
    ++c.wrongPixels;
    c.outsideBandPixels += outsideBand;
    c.falseShadow += gpuShadowed;
    c.falseLit += !gpuShadowed;
    if (gpuShadowed)
        return outsideBand ? ShadowVerdict::FalseShadowOut : ShadowVerdict::FalseShadow;
    return outsideBand ? ShadowVerdict::FalseLitOut : ShadowVerdict::FalseLit;
}

void tally(ShadowComparison& c, const SurfaceBuffer& gpu, const ReferenceShadows& truth) {
    long bothShadowed = 0, eitherShadowed = 0;
    for (size_t i = 0; i < truth.state.size(); ++i) {
        ShadowVerdict v = ShadowVerdict::NotCompared;
        if (truth.state[i] != kNotCovered) {
            ++c.coveredPixels;
            const bool gpuShadowed = gpu.positionVisibility[i].w < 0.5f;
            v = comparePixel(c, gpuShadowed, truth.state[i] == kShadowed,
                             truth.edgeDistance[i] > c.bandPixels, bothShadowed, eitherShadowed);
        }
        c.verdicts[i] = v;
        setPixel(c.difference, i, differenceColor(v));
    }
    c.iou = eitherShadowed ? double(bothShadowed) / double(eitherShadowed) : 1.0;
    c.mismatchPercent = c.coveredPixels ? 100.0 * double(c.wrongPixels) / c.coveredPixels : 0.0;
}

size_t pixelsOf(const SurfaceBuffer& gpu) {
    return size_t(std::max(gpu.width, 0)) * size_t(std::max(gpu.height, 0));
}

bool wellFormed(const SurfaceBuffer& gpu) {
    const size_t pixelCount = pixelsOf(gpu);
    return gpu.positionVisibility.size() == pixelCount && gpu.normalReached.size() == pixelCount;
}

}  // namespace

void traceReference(const SurfaceBuffer& gpu, const ShadowLight& light,
                    const ShadowReference& reference, ReferenceShadows& truth) {
    truth.width = truth.height = 0;
    truth.ms = 0.0;
    if (!wellFormed(gpu)) {
        truth.state.clear();
        truth.edgeDistance.clear();
        return;
    }
    truth.width = gpu.width;
    truth.height = gpu.height;
    const auto start = std::chrono::steady_clock::now();
    reference.visibility(gpu, light, truth.state);
    truth.ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    edgeDistance(truth.state, truth.width, truth.height, truth.edgeDistance);
}

ReferenceShadows traceReference(const SurfaceBuffer& gpu, const ShadowLight& light,
                                const ShadowReference& reference) {
    ReferenceShadows truth;
    traceReference(gpu, light, reference, truth);
    return truth;
}

void compareShadows(const SurfaceBuffer& gpu, const ReferenceShadows& truth, int bandPixels,
                    ShadowComparison& c) {
    Image difference = std::move(c.difference);
    std::vector<ShadowVerdict> verdicts = std::move(c.verdicts);
    c = ShadowComparison{};
    c.bandPixels = std::max(bandPixels, 0);
    c.referenceMs = truth.ms;
    const size_t pixelCount = pixelsOf(gpu);
    const bool sameView = gpu.width == truth.width && gpu.height == truth.height &&
                          truth.state.size() == pixelCount &&
                          truth.edgeDistance.size() == pixelCount;
    if (!wellFormed(gpu) || !sameView) return;
    c.difference = std::move(difference);
    c.difference.width = gpu.width;
    c.difference.height = gpu.height;
    c.difference.rgba.resize(pixelCount * 4);  // every pixel is written
    c.verdicts = std::move(verdicts);
    c.verdicts.resize(pixelCount);
    tally(c, gpu, truth);
}

ShadowComparison compareShadows(const SurfaceBuffer& gpu, const ReferenceShadows& truth,
                                int bandPixels) {
    ShadowComparison c;
    compareShadows(gpu, truth, bandPixels, c);
    return c;
}

ShadowComparison compareShadows(const SurfaceBuffer& gpu, const ShadowLight& light,
                                const ShadowReference& reference, int bandPixels) {
    return compareShadows(gpu, traceReference(gpu, light, reference), bandPixels);
}

// [SECTION] The truth view
namespace {

// Which verdict a pixel wrong for several lights shows: outside the band before inside it,
// false shadow before false lit.
int overlayRank(ShadowVerdict v) {
    switch (v) {
        case ShadowVerdict::FalseShadowOut: return 4;
        case ShadowVerdict::FalseLitOut: return 3;
        case ShadowVerdict::FalseShadow: return 2;
        case ShadowVerdict::FalseLit: return 1;
        default: return 0;
    }
}

}  // namespace

Image truthOverlay(const std::vector<const ShadowComparison*>& lights) {
    Image overlay;
    truthOverlay(lights, overlay);
    return overlay;
}

void truthOverlay(const std::vector<const ShadowComparison*>& lights, Image& overlay) {
    overlay.width = overlay.height = 0;
    for (const ShadowComparison* c : lights)
        if (c && c->difference.width > 0) {
            overlay.width = c->difference.width;
            overlay.height = c->difference.height;
            break;
        }
    const size_t pixelCount = size_t(overlay.width) * size_t(overlay.height);
    overlay.rgba.assign(pixelCount * 4, 0);
    for (size_t i = 0; i < pixelCount; ++i) {
        ShadowVerdict shown = ShadowVerdict::NotCompared;
        for (const ShadowComparison* c : lights)
            if (c && c->verdicts.size() == pixelCount &&
                overlayRank(c->verdicts[i]) > overlayRank(shown))
                shown = c->verdicts[i];
        if (overlayRank(shown) == 0) continue;
        const bool falseShadow =
            shown == ShadowVerdict::FalseShadow || shown == ShadowVerdict::FalseShadowOut;
        const bool outside =
            shown == ShadowVerdict::FalseShadowOut || shown == ShadowVerdict::FalseLitOut;
        const uint8_t* color = falseShadow ? kTruthFalseShadow : kTruthFalseLit;
        uint8_t* p = &overlay.rgba[i * 4];
        p[0] = color[0];
        p[1] = color[1];
        p[2] = color[2];
        p[3] = outside ? 255 : kTruthInBandAlpha;
    }
}

void blendOver(Image& picture, const Image& overlay) {
    assert(picture.width == overlay.width && picture.height == overlay.height);
    if (picture.width != overlay.width || picture.height != overlay.height) return;
    const size_t bytes = std::min(picture.rgba.size(), overlay.rgba.size());
    for (size_t i = 0; i + 3 < bytes; i += 4) {
        const unsigned alpha = overlay.rgba[i + 3];
        if (alpha == 0) continue;
        for (size_t k = 0; k < 3; ++k)
            picture.rgba[i + k] = uint8_t(
                (overlay.rgba[i + k] * alpha + picture.rgba[i + k] * (255u - alpha) + 127u) / 255u);
    }
}

}  // namespace loom
