// Shadow maps (directional: fitted orthographic; spot: perspective; point: cube) drawn with
// each material's ShadowCaster pass or the built-in depth pass, their binding for Light
// passes, and the shadow debug render that `loom shadowcheck` compares with Embree.
#include <glm/gtc/matrix_transform.hpp>

#include <cstring>

#include "engine/limits.h"
#include "engine/signature.h"
#include "renderer_internal.h"

namespace loom {

// [SECTION] Casters
static std::optional<size_t> shadowCasterPass(const Effect& effect) {
    const auto& passes = effect.subShaders.front().passes;
    for (size_t p = 0; p < passes.size(); ++p)
        if (passes[p].lightMode == LightMode::ShadowCaster) return p;
    return std::nullopt;
}

// Culling: the caster pass's own, else what the material's first pass draws with.
static CullMode casterCull(const Effect& caster, size_t pass, const Effect& material) {
    const Pass& casterPass = caster.subShaders.front().passes[pass];
    const Pass& firstPass = material.subShaders.front().passes.front();
    return casterPass.state.cull.value_or(firstPass.state.cull.value_or(CullMode::Back));
}

// The program that draws `item` into `light`'s shadow map: the material's own ShadowCaster
// pass (so vertex displacement moves the shadow), or the engine's depth pass; `asset` and
// `pass` say whose. Null when there is none, or while it builds in the background (pending).
static const GpuProgram* casterProgram(FrameContext& f, const DrawItem& item,
                                       const LightInfo& light, EffectAsset*& asset,
                                       std::optional<size_t>& pass) {
    Renderer::Impl& impl = f.impl;
    asset = item.asset;
    pass = shadowCasterPass(*item.effect);
    KeywordSwitches engine = engineKeywords(item, &light);
    const Material& material = *item.renderer->material;
    const GpuProgram* program = nullptr;
    if (pass) {
        // While the material's own pass builds in the background, the engine's stands in.
        EffectState& state = impl.stateFor(*asset);
        VariantKey key = state.passes[*pass].select({&material.keywords, f.globals, &engine});
        bool waiting = false;
        program = impl.program(*asset, *pass, key, f.background ? &waiting : nullptr);
        if (waiting) ++impl.stats.pending;
        if (!program && !waiting) return nullptr;
    }
    if (!program) {
        asset = impl.depthEffect.get();
        pass = 0;
        if (!asset->effect) return nullptr;
        EffectState& state = impl.stateFor(*asset);
        VariantKey key = state.passes[0].select({&material.keywords, f.globals, &engine});
        bool waiting = false;
        program = impl.program(*asset, 0, key, f.background ? &waiting : nullptr);
        if (waiting) ++impl.stats.pending;  // not drawn yet: the map is drawn again
    }
    return program;
}

static void drawCaster(FrameContext& f, const DrawItem& item, const LightInfo& light,
                       const glm::mat4& viewProj) {
    Renderer::Impl& impl = f.impl;
    EffectAsset* asset = nullptr;
    std::optional<size_t> pass;
    const GpuProgram* program = casterProgram(f, item, light, asset, pass);
    if (!program) return;
    const Material& material = *item.renderer->material;
    CullMode cull = casterCull(*asset->effect, *pass, *item.effect);
    if (cull == CullMode::Off) {
        glDisable(GL_CULL_FACE);
    } else {
        glEnable(GL_CULL_FACE);
        glCullFace(cull == CullMode::Back ? GL_BACK : GL_FRONT);
    }
    glUseProgram(program->id);
    setObjectUniforms(f, *program, item, viewProj);
    setLightUniforms(*program, light);
    applyMaterial(impl.gpu, *program, *asset->effect, material);
    drawMesh(impl, *item.renderer->mesh);
    ++impl.stats.shadowCasterDraws;
}

static ShadowProjection fit(const FrameContext& f, const LightInfo& l, const Bounds& bounds) {
    int resolution = std::clamp(l.light->shadowResolution, 16, 8192);
    switch (l.light->type) {
        case LightType::Directional: return fitDirectional(l.direction, f.view, bounds, resolution);
        case LightType::Spot:
            return fitSpot(l.position, l.direction, l.light->outerConeAngle, l.light->range, bounds,
                           resolution);
        case LightType::Point: return fitPoint(l.position, l.light->range, bounds, resolution);
    }
    return {};
}

static uint64_t shadowSignature(const FrameContext& f, const std::vector<DrawItem>& items,
                                const ShadowMap& map) {
    Signature s;
    s.add(map.cube);
    s.add(map.resolution);
    for (int face = 0; face < map.projection.faces; ++face) s.add(map.projection.viewProj[face]);
    s.add(f.tuning.slopeFactor);
    s.add(f.tuning.slopeUnits);
    for (const auto& [keyword, on] : *f.globals) {
        s.bytes(keyword.data(), keyword.size());
        s.add(on);
    }
    for (const DrawItem& item : items) {
        if (!item.renderer->castShadows) continue;
        const Mesh* mesh = item.renderer->mesh.get();
        const Material* material = item.renderer->material.get();
        s.add(item.node);
        s.add(item.world);
        s.add(mesh);
        s.add(mesh->revision);
        if (shadowCasterPass(*item.effect)) {
            // A caster pass of its own: the material's values, the effect, and the time
            // (it may move vertices with them).
            s.add(material);
            s.add(material->revision);
            s.add(item.asset);
            s.add(item.asset->revision);
            s.add(f.time);
        } else {
            // The engine's depth pass: only its culling and keywords come from the material,
            // so an edit of the material's shading keeps the map.
            const EffectAsset& depth = *f.impl.depthEffect;
            s.add(&depth);
            s.add(depth.revision);
            if (depth.effect) s.add(casterCull(*depth.effect, 0, *item.effect));
            for (const auto& [keyword, on] : material->keywords) {
                s.bytes(keyword.data(), keyword.size());
                s.add(on);
            }
        }
    }
    return s.value == 0 ? 1 : s.value;
}

void renderShadowMaps(FrameContext& f, const std::vector<DrawItem>& items,
                      std::vector<LightInfo>& lights) {
    Renderer::Impl& impl = f.impl;
    impl.shadowFallback.create();
    Bounds bounds = sceneBounds(f.scene);
    size_t budget = limits::kShadowMapBytes;  // past it, lights draw unshadowed
    for (LightInfo& light : lights) {
        light.shadow = nullptr;
        if (!light.light->castShadows || shadowMapBytes(*light.light) > budget) continue;
        budget -= shadowMapBytes(*light.light);
        auto& map = impl.shadowMaps[light.node];
        if (!map) map = std::make_unique<ShadowMap>();
        if (f.background && impl.backgroundBuilt == 0 && (impl.building > 0 || !impl.drewFrame)) {
            // A fast start's first frames draw every object with the placeholder, which no
            // shadow reaches: making the maps (the first costs llvmpipe 100 ms and more) waits
            // until the first background build arrives, or there is none.
            light.shadow = map.get();
            map->signature = 0;
            ++impl.stats.pending;
            for (const DrawItem& item : items) {  // their builds start now all the same
                EffectAsset* asset = nullptr;
                std::optional<size_t> pass;
                if (item.renderer->castShadows) casterProgram(f, item, light, asset, pass);
            }
            continue;
        }
        map->allocate(light.light->type == LightType::Point,
                      std::clamp(light.light->shadowResolution, 16, 8192));
        map->projection = fit(f, light, bounds);
        uint64_t signature = shadowSignature(f, items, *map);
        light.shadow = map.get();
        ++impl.stats.shadowMaps;
        if (f.cacheShadows && map->signature == signature) {
            ++impl.stats.shadowMapsReused;
            continue;
        }
        map->signature = signature;
        glDisable(GL_BLEND);
        glDisable(GL_SCISSOR_TEST);
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LESS);
        glDepthMask(GL_TRUE);
        glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
        glEnable(GL_POLYGON_OFFSET_FILL);
        glPolygonOffset(f.tuning.slopeFactor, f.tuning.slopeUnits);
        int pendingBefore = impl.stats.pending;
        for (int face = 0; face < map->projection.faces; ++face) {
            map->bindFace(face);
            glClear(GL_DEPTH_BUFFER_BIT);
            for (const DrawItem& item : items)
                if (item.renderer->castShadows)
                    drawCaster(f, item, light, map->projection.viewProj[face]);
        }
        // A caster drawn with a stand-in: drawn again once its own pass is built.
        if (impl.stats.pending != pendingBefore) map->signature = 0;
        glDisable(GL_POLYGON_OFFSET_FILL);
        glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    }
    glBindFramebuffer(GL_FRAMEBUFFER, f.target.framebuffer());
    glViewport(0, 0, f.target.width(), f.target.height());
}

// [SECTION] Binding for Light passes
static void bindSampler(const GpuProgram& p, std::string_view name, GLuint texture) {
    if (const GpuUniform* u = p.find(name); u && u->unit >= 0)
        glBindTextureUnit(GLuint(u->unit), texture);
}

void bindShadow(Renderer::Impl& impl, const GpuProgram& p, const LightInfo& light,
                const ShadowTuning& tuning) {
    const ShadowMap* map = light.shadow;
    bool cube = map && map->cube;
    bindSampler(p, "loom_ShadowMap", map && !cube ? map->texture : impl.shadowFallback.texture2D);
    bindSampler(p, "loom_ShadowCube", cube ? map->texture : impl.shadowFallback.cube);
    if (!map) {
        setVec4(p, "loom_ShadowParams", glm::vec4(0.0f, 1.0f, 0.1f, 1.0f));
        setMat4(p, "loom_ShadowMatrix", glm::mat4(1.0f));
        return;
    }
    const ShadowProjection& s = map->projection;
    float texelUv = 1.0f / float(map->resolution);
    glm::mat4 matrix = s.viewProj[0];
    if (tuning.shiftTexels != glm::vec2(0.0f))  // clip space spans 2: a texel is 2/resolution
        matrix =
            glm::translate(glm::mat4(1.0f), glm::vec3(tuning.shiftTexels * 2.0f * texelUv, 0.0f)) *
            matrix;
    setMat4(p, "loom_ShadowMatrix", matrix);
    setVec4(p, "loom_ShadowParams", glm::vec4(s.texelWorld, texelUv, s.nearPlane, s.farPlane));
    float scale = light.light->shadowBias;
    setVec4(
        p, "loom_ShadowBias",
        glm::vec4(tuning.normalOffsetTexels * scale, tuning.depthBiasTexels * scale, 0.0f, 0.0f));
}

// [SECTION] The shadow debug render
SurfaceBuffer Renderer::renderShadowDebug(const Scene& scene, const View& view, NodeId lightNode,
                                          int width, int height) {
    SurfaceBuffer out;
    renderShadowDebug(scene, view, lightNode, width, height, out);
    return out;
}

void Renderer::renderShadowDebug(const Scene& scene, const View& view, NodeId lightNode, int width,
                                 int height, SurfaceBuffer& out) {
    Impl& impl = *mImpl;
    impl.stats = FrameStats{};
    out.width = width;
    out.height = height;
    std::vector<DrawItem> items;
    std::vector<LightInfo> lights;
    collect(scene, view, items, lights, impl.errorEffect.get());
    lights.erase(std::remove_if(lights.begin(), lights.end(),
                                [&](const LightInfo& l) { return l.node != lightNode; }),
                 lights.end());
    if (lights.empty() || !impl.debugEffect->effect) {
        out.positionVisibility.clear();
        out.normalReached.clear();
        return;
    }
    RenderTarget target;  // only its size: the debug render draws into FloatTargets
    target.resize(width, height);
    FrameContext f{impl, scene, view, target, time, false, false, false, shadows};
    renderShadowMaps(f, items, lights);

    // Kept from the last call of the same size: a truth view renders one a frame.
    if (!impl.debugTargets || impl.debugTargets->width != width ||
        impl.debugTargets->height != height)
        impl.debugTargets = std::make_unique<ShadowDebugTargets>(width, height);
    ShadowDebugTargets& targets = *impl.debugTargets;
    glBindFramebuffer(GL_FRAMEBUFFER, targets.framebuffer);
    glViewport(0, 0, width, height);
    glDisable(GL_FRAMEBUFFER_SRGB);
    // Clears obey the masks and the scissor: whatever drew last (the editor's outline writes
    // no depth; a kept shadow map sets nothing) must not keep the depth from being cleared.
    glDisable(GL_SCISSOR_TEST);
    glDisable(GL_STENCIL_TEST);
    glDepthMask(GL_TRUE);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    const float noSurface[4] = {0, 0, 0, -1}, zero[4] = {0, 0, 0, 0};
    glClearNamedFramebufferfv(targets.framebuffer, GL_COLOR, 0, noSurface);
    glClearNamedFramebufferfv(targets.framebuffer, GL_COLOR, 1, zero);
    glClear(GL_DEPTH_BUFFER_BIT);
    EffectAsset& debug = *impl.debugEffect;
    EffectState& state = impl.stateFor(debug);
    // Drawn upside down (y flipped in clip space, so the winding turns too): GL's first row,
    // which glReadPixels gives first, is the image's top row, and nothing is flipped on the CPU.
    // Every pixel sees the same point as in the frame; the geometric normal is turned towards
    // the camera in the shader.
    const glm::mat4 viewProj =
        glm::scale(glm::mat4(1.0f), glm::vec3(1.0f, -1.0f, 1.0f)) * view.projection * view.view;
    glFrontFace(GL_CW);
    for (const DrawItem& item : items) {
        // The keywords the frame draws the object with (a material's or the game's SHADOW /
        // NOSHADOW switch), so that the truth view shows what the frame shows.
        KeywordSwitches engine = engineKeywords(item, &lights[0]);
        VariantKey key =
            state.passes[0].select({&item.renderer->material->keywords, f.globals, &engine});
        const GpuProgram* program = impl.program(debug, 0, key);
        if (!program) continue;
        RenderState s = debug.effect->subShaders.front().passes[0].state;
        s.cull = item.effect->subShaders.front().passes.front().state.cull;
        applyState(s, LightMode::Base);
        glUseProgram(program->id);
        setObjectUniforms(f, *program, item, viewProj);
        setLightUniforms(*program, lights[0]);
        bindShadow(impl, *program, lights[0], shadows);
        drawMesh(impl, *item.renderer->mesh);
    }
    glFrontFace(GL_CCW);
    glBindVertexArray(0);
    targets.read(0, out.positionVisibility);
    targets.read(1, out.normalReached);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

}  // namespace loom
