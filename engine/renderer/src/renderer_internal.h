#pragma once
// Renderer internals shared by renderer.cpp (frames, passes) and renderer_shadows.cpp
// (shadow maps, the shadow debug render).
#include <condition_variable>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <set>

#include "engine/renderer.h"
#include "engine/work_queue.h"
#include "gpu_resources.h"
#include "shadow_maps.h"

namespace loom {

struct EffectState {
    uint64_t revision = ~0ull;
    std::shared_ptr<VariantCompiler> compiler;
    std::vector<PassVariants> passes;
    std::map<std::pair<size_t, VariantKey>, std::unique_ptr<GpuProgram>> programs;
    // Working programs of earlier revisions: drawn while the newest edit does not compile.
    std::map<std::pair<size_t, VariantKey>, std::unique_ptr<GpuProgram>> lastGood;
    // Background builds (Renderer::buildInBackground): a copy of this revision's effect that
    // the workers read while the asset may be reloaded, and the variants being validated.
    std::shared_ptr<const Effect> snapshot;
    std::map<std::pair<size_t, VariantKey>, std::future<CompiledVariant>> building;
};

// Counts background builds that finished, for Renderer::waitForPrograms; shared with the jobs.
struct BuildSignal {
    std::mutex mutex;
    std::condition_variable finished;
    uint64_t count = 0;
};

struct LightInfo {
    NodeId node;
    const Light* light;
    glm::vec3 position, direction;  // direction: where it shines
    const ShadowMap* shadow;        // nullptr when the light casts none this frame
};

struct DrawItem {
    NodeId node;
    const MeshRenderer* renderer;
    glm::mat4 world;
    Bounds bounds;
    const Effect* effect;
    EffectAsset* asset;
    float depth;  // view-space distance of the bounds' center
    int queue;
};

constexpr int kFirstTransparentQueue = 2501;  // as Unity: queues past AlphaTest sort back to front

struct Renderer::Impl {
    AssetCache& assets;
    GpuCache gpu;
    std::map<const EffectAsset*, EffectState> effects;
    std::shared_ptr<EffectAsset> errorEffect, placeholderEffect;
    std::vector<Diagnostic> problems;
    std::set<std::string> reported;
    std::vector<DrawRecord> draws;
    FrameStats stats;

    // Shadows
    std::map<NodeId, std::unique_ptr<ShadowMap>> shadowMaps;
    ShadowFallback shadowFallback;
    std::shared_ptr<EffectAsset> depthEffect, debugEffect;
    std::unique_ptr<ShadowDebugTargets> debugTargets;  // renderShadowDebug's, of its last size

    // drawnVertices' programs by their vertex stage (its SPIR-V): a graph edit that leaves the
    // vertex stage as it was (most do) links none: on llvmpipe a measure took 15-17 ms with a new
    // vertex stage (Mesa's shader cache off), 0.3 ms with its program kept.
    std::map<std::string, std::unique_ptr<GpuProgram>, std::less<>> feedbackPrograms;
    int feedbackLinks = 0;

    // Light volumes (renderer.cpp): unit meshes scaled to each point or spot light.
    std::shared_ptr<EffectAsset> volumeEffect;
    std::shared_ptr<Mesh> volumeSphere, volumeCone;
    std::vector<unsigned> sampleQueries;  // this frame's Light pass sample counts

    explicit Impl(AssetCache& a)
        : assets(a),
          errorEffect(a.builtinEffect("Error")),
          placeholderEffect(a.builtinEffect("Placeholder")),
          depthEffect(a.builtinEffect("ShadowDepth")),
          debugEffect(a.builtinEffect("ShadowDebug")),
          volumeEffect(a.builtinEffect("LightVolume")) {}

    // Background builds: the workers (made on first use), what they signal, how many run.
    std::unique_ptr<WorkQueue> workers;
    std::shared_ptr<BuildSignal> signal = std::make_shared<BuildSignal>();
    size_t building = 0;
    uint64_t started = 0;        // background builds ever started (signal->count: finished)
    size_t backgroundBuilt = 0;  // background builds taken (linked, or failed)
    bool drewFrame = false;      // render() has finished a frame
    // Materials drawn with the placeholder: their textures are sent to the GPU while the frame
    // waits for their programs (waitForPrograms), not in the frame that first draws them.
    std::vector<std::shared_ptr<const Material>> waitingMaterials;

    EffectState& stateFor(EffectAsset& asset);
    // The program of one variant, built at once; with `waiting` (a background build) null and
    // `*waiting` set while its stages are still being validated on a worker.
    const GpuProgram* program(EffectAsset& asset, size_t pass, VariantKey key,
                              bool* waiting = nullptr);
    void startBuild(EffectAsset& asset, EffectState& state, size_t pass, VariantKey key);
    void report(const std::vector<Diagnostic>& found);
};

struct FrameContext {
    Renderer::Impl& impl;
    const Scene& scene;
    const View& view;
    const RenderTarget& target;
    float time;
    bool scissor;
    bool stencil;  // mark each point and spot light's volume in the stencil buffer
    bool record;
    const ShadowTuning& tuning;
    bool cacheShadows = true;   // Renderer::cacheShadowMaps
    bool countSamples = false;  // Renderer::countLightSamples
    bool background = false;    // Renderer::buildInBackground
    // The global keywords every draw sees (none when Renderer::globalKeywordsApply is off).
    const KeywordSwitches* globals = &globalKeywords();
};

// [SECTION] Shared helpers (renderer.cpp)
Bounds sceneBounds(const Scene& scene);
void applyState(const RenderState& s, LightMode mode);
void setMat4(const GpuProgram& p, std::string_view name, const glm::mat4& m);
void setMat3(const GpuProgram& p, std::string_view name, const glm::mat3& m);
void setVec4(const GpuProgram& p, std::string_view name, glm::vec4 v);
void applyMaterial(GpuCache& gpu, const GpuProgram& p, const Effect& effect,
                   const Material& material);
void setLightUniforms(const GpuProgram& p, const LightInfo& l);
void setObjectUniforms(const FrameContext& f, const GpuProgram& p, const DrawItem& item,
                       const glm::mat4& viewProj);
// `error`: drawn for a material whose effect did not load (as Unity's magenta), so that the
// object stays visible where it is broken.
void collect(const Scene& scene, const View& view, std::vector<DrawItem>& items,
             std::vector<LightInfo>& lights, EffectAsset* error);
KeywordSwitches engineKeywords(const DrawItem& item, const LightInfo* light);
void drawMesh(Renderer::Impl& impl, const Mesh& mesh);

// [SECTION] Shadows (renderer_shadows.cpp)
// Renders the shadow map of every light in `lights` that casts shadows, and points the
// lights at them.
void renderShadowMaps(FrameContext& f, const std::vector<DrawItem>& items,
                      std::vector<LightInfo>& lights);
// Binds a Light pass program's shadow samplers and uniforms for `light`.
void bindShadow(Renderer::Impl& impl, const GpuProgram& p, const LightInfo& light,
                const ShadowTuning& tuning);

}  // namespace loom
