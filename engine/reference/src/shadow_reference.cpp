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

size_t ShadowReference::triangleCount() const {
    return mImpl->triangles;
}

// [SECTION] Comparison
namespace {

constexpr int8_t kNotCovered = -1;
constexpr int8_t kShadowed = 0;
constexpr int8_t kLit = 1;

struct Covered {
    std::vector<size_t> pixels;
    std::vector<glm::vec3> points;
    std::vector<glm::vec3> normals;
};

Covered coveredPoints(const SurfaceBuffer& gpu, size_t pixelCount) {
    Covered c;
    for (size_t i = 0; i < pixelCount; ++i) {
        const glm::vec4& pv = gpu.positionVisibility[i];
        const glm::vec4& nr = gpu.normalReached[i];
        if (!(pv.w >= 0.0f && nr.w > 0.5f)) continue;
        const glm::vec3 n(nr);
        const float length = glm::length(n);
        c.pixels.push_back(i);
        c.points.emplace_back(pv);
        c.normals.push_back(length > 0.0f ? n / length : n);
    }
    return c;
}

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
// weights on all eight neighbours, which is exact for that metric.
std::vector<int> edgeDistance(const std::vector<int8_t>& state, int width, int height) {
    const int far = std::numeric_limits<int>::max() / 2;
    std::vector<int> d(state.size(), far);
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
    return d;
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

// Counts one covered pixel and paints it.
void comparePixel(ShadowComparison& c, size_t i, bool gpuShadowed, bool referenceShadowed,
                  bool outsideBand, long& bothShadowed, long& eitherShadowed) {
    bothShadowed += gpuShadowed && referenceShadowed;
    eitherShadowed += gpuShadowed || referenceShadowed;
    if (gpuShadowed == referenceShadowed) {
        setPixel(c.difference, i, gpuShadowed ? kAgreeShadowed : kAgreeLit);
        return;
    }
    ++c.wrongPixels;
    c.outsideBandPixels += outsideBand;
    c.falseShadow += gpuShadowed;
    c.falseLit += !gpuShadowed;
    setPixel(c.difference, i, gpuShadowed ? kFalseShadow[outsideBand] : kFalseLit[outsideBand]);
}

void tally(ShadowComparison& c, const SurfaceBuffer& gpu, const std::vector<int8_t>& state) {
    const std::vector<int> distance = edgeDistance(state, gpu.width, gpu.height);
    long bothShadowed = 0, eitherShadowed = 0;
    for (size_t i = 0; i < state.size(); ++i) {
        if (state[i] == kNotCovered) {
            setPixel(c.difference, i, kNotCoveredColor);
            continue;
        }
        ++c.coveredPixels;
        const bool gpuShadowed = gpu.positionVisibility[i].w < 0.5f;
        comparePixel(c, i, gpuShadowed, state[i] == kShadowed, distance[i] > c.bandPixels,
                     bothShadowed, eitherShadowed);
    }
    c.iou = eitherShadowed ? double(bothShadowed) / double(eitherShadowed) : 1.0;
    c.mismatchPercent = c.coveredPixels ? 100.0 * double(c.wrongPixels) / c.coveredPixels : 0.0;
}

}  // namespace

ShadowComparison compareShadows(const SurfaceBuffer& gpu, const ShadowLight& light,
                                const ShadowReference& reference, int bandPixels) {
    ShadowComparison c;
    c.bandPixels = std::max(bandPixels, 0);
    const size_t pixelCount = size_t(std::max(gpu.width, 0)) * size_t(std::max(gpu.height, 0));
    assert(gpu.positionVisibility.size() == pixelCount && gpu.normalReached.size() == pixelCount);
    if (gpu.positionVisibility.size() != pixelCount || gpu.normalReached.size() != pixelCount)
        return c;
    c.difference = Image{gpu.width, gpu.height, std::vector<uint8_t>(pixelCount * 4, 0)};

    const Covered covered = coveredPoints(gpu, pixelCount);
    const auto start = std::chrono::steady_clock::now();
    const std::vector<uint8_t> lit = reference.visibility(covered.points, covered.normals, light);
    c.referenceMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

    std::vector<int8_t> state(pixelCount, kNotCovered);
    for (size_t k = 0; k < covered.pixels.size(); ++k)
        state[covered.pixels[k]] = lit[k] ? kLit : kShadowed;
    tally(c, gpu, state);
    return c;
}

}  // namespace loom
