#include "engine/renderer.h"

#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cmath>
#include <set>
#include <span>

#include "renderer_internal.h"

namespace loom {

// [SECTION] Views

Bounds sceneBounds(const Scene& scene) {
    Bounds all{glm::vec3(1e30f), glm::vec3(-1e30f)};
    for (NodeId id = 0; id < scene.nodes.size(); ++id)
        for (const MeshRenderer& r : scene.node(id).renderers) {
            if (!r.mesh) continue;
            Bounds b = r.mesh->bounds.transformed(scene.worldMatrix(id));
            all.min = glm::min(all.min, b.min);
            all.max = glm::max(all.max, b.max);
        }
    if (all.min.x > all.max.x) return Bounds{glm::vec3(-1.0f), glm::vec3(1.0f)};
    return all;
}

View sceneCameraView(const Scene& scene, NodeId camera, float aspect) {
    View v;
    if (camera != kNoNode && scene.node(camera).camera) {
        glm::mat4 world = scene.worldMatrix(camera);
        v.view = glm::inverse(world);
        v.position = glm::vec3(world[3]);
        v.projection = scene.node(camera).camera->projection(aspect);
        return v;
    }
    // No camera: look at the scene's bounds from the front, slightly above.
    Bounds b = sceneBounds(scene);
    float radius = std::max(0.5f * glm::length(b.max - b.min), 0.01f);
    v.position = b.center() + glm::normalize(glm::vec3(0.0f, 0.6f, 1.0f)) * radius * 2.2f;
    v.view = glm::lookAt(v.position, b.center(), glm::vec3(0, 1, 0));
    v.projection = glm::perspective(0.8f, aspect, radius * 0.01f, radius * 10.0f);
    return v;
}

// [SECTION] Per-effect state: variants, GL programs
void Renderer::Impl::report(const std::vector<Diagnostic>& found) {
    for (const Diagnostic& d : found)
        if (d.severity == Severity::Error && reported.insert(d.format()).second)
            problems.push_back(d);
}

EffectState& Renderer::Impl::stateFor(EffectAsset& asset) {
    EffectState& state = effects[&asset];
    if (state.revision != asset.revision) {
        // The effect was reloaded: compile anew on use, keeping the working programs.
        for (auto& [key, program] : state.programs)
            if (program && program->ok) state.lastGood[key] = std::move(program);
        state.programs.clear();
        state.passes.clear();
        state.revision = asset.revision;
        // Stages compiled elsewhere for this revision (a graph editor's worker), or none yet.
        state.compiler = asset.compiled ? asset.compiled : std::make_shared<VariantCompiler>(false);
        for (const Pass& pass : asset.effect->subShaders.front().passes)
            state.passes.emplace_back(pass);
        state.snapshot.reset();
        building -= state.building.size();
        state.building.clear();  // builds of the old revision finish unread
    }
    return state;
}

// Validates the variant's stages on a worker, from a copy of the effect (the asset's may be
// reloaded meanwhile).
void Renderer::Impl::startBuild(EffectAsset& asset, EffectState& state, size_t pass,
                                VariantKey key) {
    if (!workers) workers = std::make_unique<WorkQueue>(std::thread::hardware_concurrency());
    if (!state.snapshot) state.snapshot = std::make_shared<const Effect>(*asset.effect);
    state.building[{pass, key}] =
        workers->run([compiler = state.compiler, effect = state.snapshot,
                      variants = state.passes[pass], signal = signal, pass, key] {
            CompiledVariant variant = compiler->compile(*effect, pass, variants, key);
            std::lock_guard lock(signal->mutex);
            ++signal->count;
            signal->finished.notify_all();
            return variant;
        });
    ++building;
    ++started;
}

// The program of an earlier revision of the same variant that worked, or null.
static const GpuProgram* lastGood(const EffectState& state, size_t pass, VariantKey key) {
    auto good = state.lastGood.find({pass, key});
    return good != state.lastGood.end() ? good->second.get() : nullptr;
}

const GpuProgram* Renderer::Impl::program(EffectAsset& asset, size_t pass, VariantKey key,
                                          bool* waiting) {
    EffectState& state = stateFor(asset);
    auto& slot = state.programs[{pass, key}];
    if (!slot) {
        CompiledVariant variant;
        auto job = state.building.find({pass, key});
        if (job != state.building.end()) {
            bool ready = job->second.wait_for(std::chrono::seconds(0)) == std::future_status::ready;
            if (!ready && waiting) {
                *waiting = true;
                return lastGood(state, pass, key);
            }
            variant = job->second.get();
            state.building.erase(job);
            --building;
            ++backgroundBuilt;
        } else if (waiting && !state.compiler->has(*asset.effect, pass, state.passes[pass], key)) {
            startBuild(asset, state, pass, key);
            *waiting = true;
            return lastGood(state, pass, key);
        } else {
            // First use: compile this one variant (at most one compile per draw) and link it.
            variant = state.compiler->compile(*asset.effect, pass, state.passes[pass], key);
        }
        // A generated effect's problems say which part of its source they come from.
        for (const auto* stage : {variant.vertex.get(), variant.fragment.get()}) {
            if (!stage) continue;
            std::vector<Diagnostic> found = stage->problems;
            if (asset.explain)
                for (Diagnostic& d : found) asset.explain(d);
            report(found);
        }
        std::vector<Diagnostic> linkProblems;
        slot = GpuCache::link(variant, linkProblems);
        for (Diagnostic& d : linkProblems) d.where.file = asset.path;
        report(linkProblems);
        ++stats.programsBuilt;
    }
    return slot->ok ? slot.get() : lastGood(state, pass, key);
}

bool Renderer::waitForPrograms(std::chrono::milliseconds limit) {
    Impl& impl = *mImpl;
    if (impl.building == 0) return false;
    auto until = std::chrono::steady_clock::now() + limit;
    // The textures the waiting materials will want, meanwhile, one at a time.
    std::set<const Texture*> sent;
    for (const auto& material : impl.waitingMaterials) {
        for (const auto& [name, value] : material->values) {
            const auto* texture = std::get_if<std::shared_ptr<Texture>>(&value);
            if (!texture || !*texture || !sent.insert(texture->get()).second) continue;
            impl.gpu.texture(**texture);
            std::lock_guard lock(impl.signal->mutex);
            if (impl.signal->count == impl.started) return true;
        }
    }
    std::unique_lock lock(impl.signal->mutex);
    impl.signal->finished.wait_until(lock, until,
                                     [&] { return impl.signal->count == impl.started; });
    return true;
}

// [SECTION] GL state
static GLenum glFactor(BlendFactor f) {
    switch (f) {
        case BlendFactor::Zero: return GL_ZERO;
        case BlendFactor::One: return GL_ONE;
        case BlendFactor::SrcColor: return GL_SRC_COLOR;
        case BlendFactor::OneMinusSrcColor: return GL_ONE_MINUS_SRC_COLOR;
        case BlendFactor::SrcAlpha: return GL_SRC_ALPHA;
        case BlendFactor::OneMinusSrcAlpha: return GL_ONE_MINUS_SRC_ALPHA;
        case BlendFactor::DstColor: return GL_DST_COLOR;
        case BlendFactor::OneMinusDstColor: return GL_ONE_MINUS_DST_COLOR;
        case BlendFactor::DstAlpha: return GL_DST_ALPHA;
        case BlendFactor::OneMinusDstAlpha: return GL_ONE_MINUS_DST_ALPHA;
    }
    return GL_ONE;
}

static GLenum glCompare(CompareFunc f) {
    switch (f) {
        case CompareFunc::Less: return GL_LESS;
        case CompareFunc::LEqual: return GL_LEQUAL;
        case CompareFunc::Equal: return GL_EQUAL;
        case CompareFunc::GEqual: return GL_GEQUAL;
        case CompareFunc::Greater: return GL_GREATER;
        case CompareFunc::NotEqual: return GL_NOTEQUAL;
        case CompareFunc::Always: return GL_ALWAYS;
        case CompareFunc::Never: return GL_NEVER;
    }
    return GL_LEQUAL;
}

// Defaults for what the effect leaves unset: Base/Always passes are opaque and write depth;
// Light passes add onto what is there, test depth less-or-equal, and write no depth.
void applyState(const RenderState& s, LightMode mode) {
    bool light = mode == LightMode::Light;
    BlendMode blend =
        s.blend.value_or(light ? BlendMode{true, BlendFactor::One, BlendFactor::One} : BlendMode{});
    if (blend.enabled) {
        glEnable(GL_BLEND);
        glBlendFunc(glFactor(blend.src), glFactor(blend.dst));
    } else {
        glDisable(GL_BLEND);
    }
    CullMode cull = s.cull.value_or(CullMode::Back);
    if (cull == CullMode::Off) {
        glDisable(GL_CULL_FACE);
    } else {
        glEnable(GL_CULL_FACE);
        glCullFace(cull == CullMode::Back ? GL_BACK : GL_FRONT);
    }
    glDepthMask(s.zWrite.value_or(!light) ? GL_TRUE : GL_FALSE);
    glDepthFunc(glCompare(s.zTest.value_or(CompareFunc::LEqual)));
    uint8_t mask = s.colorMask.value_or(15);
    glColorMask(mask & 1, mask & 2, mask & 4, mask & 8);
    if (s.offset) {
        glEnable(GL_POLYGON_OFFSET_FILL);
        glPolygonOffset(s.offset->x, s.offset->y);
    } else {
        glDisable(GL_POLYGON_OFFSET_FILL);
    }
}

// [SECTION] Uniforms
void setMat4(const GpuProgram& p, std::string_view name, const glm::mat4& m) {
    if (auto* u = p.find(name)) glProgramUniformMatrix4fv(p.id, u->location, 1, GL_FALSE, &m[0][0]);
}
void setMat3(const GpuProgram& p, std::string_view name, const glm::mat3& m) {
    if (auto* u = p.find(name)) glProgramUniformMatrix3fv(p.id, u->location, 1, GL_FALSE, &m[0][0]);
}
void setVec4(const GpuProgram& p, std::string_view name, glm::vec4 v) {
    const GpuUniform* u = p.find(name);
    if (!u) return;
    switch (u->type) {
        case GL_FLOAT: glProgramUniform1f(p.id, u->location, v.x); break;
        case GL_FLOAT_VEC2: glProgramUniform2f(p.id, u->location, v.x, v.y); break;
        case GL_FLOAT_VEC3: glProgramUniform3f(p.id, u->location, v.x, v.y, v.z); break;
        case GL_FLOAT_VEC4: glProgramUniform4f(p.id, u->location, v.x, v.y, v.z, v.w); break;
        case GL_INT: glProgramUniform1i(p.id, u->location, int(v.x)); break;
        default: break;
    }
}

static std::shared_ptr<Texture> defaultTexture(const Property& prop) {
    TextureKind kind = prop.type == PropertyType::Cube ? TextureKind::Cube : TextureKind::Texture2D;
    auto t = builtinTexture(prop.texture.empty() ? "white" : prop.texture, kind);
    return t ? t : builtinTexture("white", kind);
}

static void bindTexture(GpuCache& gpu, const GpuProgram& p, const Property& prop,
                        const std::shared_ptr<Texture>& texture) {
    const GpuUniform* u = p.find(prop.name);
    if (!u || u->unit < 0) return;
    // One built-in per default name and thread (a thumbnail worker draws too): kept so the GL
    // copy is made once.
    static thread_local std::map<std::string, std::shared_ptr<Texture>> defaults;
    const Texture* t = texture.get();
    if (!t) {
        auto& d = defaults[prop.texture + (prop.type == PropertyType::Cube ? "#cube" : "")];
        if (!d) d = defaultTexture(prop);
        t = d.get();
    }
    glBindTextureUnit(GLuint(u->unit), gpu.texture(*t).id);
}

void applyMaterial(GpuCache& gpu, const GpuProgram& p, const Effect& effect,
                   const Material& material) {
    for (const Property& prop : effect.properties) {
        auto it = material.values.find(prop.name);
        bool isTexture = prop.type == PropertyType::Texture2D || prop.type == PropertyType::Cube;
        if (isTexture) {
            const auto* t = it == material.values.end()
                                ? nullptr
                                : std::get_if<std::shared_ptr<Texture>>(&it->second);
            bindTexture(gpu, p, prop, t ? *t : nullptr);
            continue;
        }
        glm::vec4 value = prop.value;
        if (it != material.values.end()) {
            if (auto* f = std::get_if<float>(&it->second)) value = glm::vec4(*f, 0, 0, 0);
            if (auto* v = std::get_if<glm::vec4>(&it->second)) value = *v;
        }
        setVec4(p, prop.name, value);
    }
}

void setLightUniforms(const GpuProgram& p, const LightInfo& l) {
    const Light& light = *l.light;
    bool directional = light.type == LightType::Directional;
    setVec4(p, "loom_LightPos",
            directional ? glm::vec4(-l.direction, 0.0f) : glm::vec4(l.position, 1.0f));
    setVec4(p, "loom_LightDir", glm::vec4(l.direction, 0.0f));
    setVec4(p, "loom_LightColor", glm::vec4(light.color * light.intensity, 1.0f));
    setVec4(p, "loom_LightRange", glm::vec4(light.range));
    float cosOuter = std::cos(light.outerConeAngle), cosInner = std::cos(light.innerConeAngle);
    float scale = 1.0f / std::max(0.001f, cosInner - cosOuter);
    setVec4(p, "loom_SpotScaleOffset", glm::vec4(scale, -cosOuter * scale, 0, 0));
}

// [SECTION] Light reach and screen rectangles
static bool sphereTouchesBox(glm::vec3 c, float r, const Bounds& b) {
    glm::vec3 nearest = glm::clamp(c, b.min, b.max);
    glm::vec3 d = nearest - c;
    return glm::dot(d, d) <= r * r;
}

static bool lightReaches(const LightInfo& l, const Bounds& b) {
    const Light& light = *l.light;
    if (light.type == LightType::Directional || light.range <= 0.0f) {
        if (light.type != LightType::Spot) return true;
    } else if (!sphereTouchesBox(l.position, light.range, b)) {
        return false;
    }
    if (light.type != LightType::Spot) return true;
    // Cone against the box's bounding sphere.
    glm::vec3 c = b.center();
    float r = 0.5f * glm::length(b.max - b.min);
    glm::vec3 d = c - l.position;
    float along = glm::dot(d, l.direction);
    float across = glm::length(d - along * l.direction);
    float outer = std::min(light.outerConeAngle, 1.5707f);
    return across * std::cos(outer) - along * std::sin(outer) <= r;
}

// The pixels a point or spot light's range sphere can cover; the whole target otherwise.
static glm::ivec4 lightRect(const LightInfo& l, const View& view, int width, int height) {
    glm::ivec4 full(0, 0, width, height);
    if (l.light->type == LightType::Directional || l.light->range <= 0.0f) return full;
    glm::mat4 viewProj = view.projection * view.view;
    glm::vec2 lo(1e9f), hi(-1e9f);
    float r = l.light->range;
    for (int i = 0; i < 8; ++i) {
        glm::vec3 corner =
            l.position + r * glm::vec3(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1);
        glm::vec4 clip = viewProj * glm::vec4(corner, 1.0f);
        if (clip.w <= 1e-4f) return full;  // part of the sphere is behind the camera
        glm::vec2 ndc = glm::vec2(clip) / clip.w;
        lo = glm::min(lo, ndc);
        hi = glm::max(hi, ndc);
    }
    lo = glm::clamp((lo * 0.5f + 0.5f) * glm::vec2(width, height), glm::vec2(0),
                    glm::vec2(width, height));
    hi = glm::clamp((hi * 0.5f + 0.5f) * glm::vec2(width, height), glm::vec2(0),
                    glm::vec2(width, height));
    glm::ivec2 a(glm::floor(lo)), b(glm::ceil(hi));
    return glm::ivec4(a, b - a);
}

// [SECTION] Draw items and their passes
Renderer::Renderer(AssetCache& assets) : mImpl(std::make_unique<Impl>(assets)) {}
Renderer::~Renderer() = default;
const std::vector<DrawRecord>& Renderer::draws() const {
    return mImpl->draws;
}
const std::vector<Diagnostic>& Renderer::problems() const {
    return mImpl->problems;
}

void collect(const Scene& scene, const View& view, std::vector<DrawItem>& items,
             std::vector<LightInfo>& lights, EffectAsset* error) {
    for (NodeId id = 0; id < scene.nodes.size(); ++id) {
        const Node& node = scene.node(id);
        glm::mat4 world = scene.worldMatrix(id);
        if (node.light)
            lights.push_back({id, &*node.light, glm::vec3(world[3]),
                              glm::normalize(glm::vec3(world * glm::vec4(0, 0, -1, 0))), nullptr});
        for (const MeshRenderer& r : node.renderers) {
            if (!r.mesh || r.mesh->indices.empty() || !r.material) continue;
            EffectAsset* asset = r.material->effect.get();
            auto unusable = [](const EffectAsset* a) {
                return !a || !a->effect || a->effect->subShaders.empty();
            };
            if (unusable(asset)) asset = error;
            if (unusable(asset)) continue;
            const Effect* effect = &*asset->effect;
            Bounds b = r.mesh->bounds.transformed(world);
            float depth = -(view.view * glm::vec4(b.center(), 1.0f)).z;
            items.push_back(
                {id, &r, world, b, effect, asset, depth, effect->subShaders.front().queue});
        }
    }
}

KeywordSwitches engineKeywords(const DrawItem& item, const LightInfo* light) {
    KeywordSwitches engine;
    if (!light) return engine;
    static const char* kTypeKeyword[] = {"DIRECTIONAL", "POINT", "SPOT"};
    engine[kTypeKeyword[int(light->light->type)]] = true;
    bool shadowed = light->shadow && item.renderer->receiveShadows;
    engine[shadowed ? "SHADOW" : "NOSHADOW"] = true;
    return engine;
}

void setObjectUniforms(const FrameContext& f, const GpuProgram& p, const DrawItem& item,
                       const glm::mat4& viewProj) {
    setMat4(p, "loom_ObjectToWorld", item.world);
    setMat4(p, "loom_WorldToObject", glm::inverse(item.world));
    setMat3(p, "loom_NormalToWorld", glm::inverseTranspose(glm::mat3(item.world)));
    setMat4(p, "loom_MatrixV", f.view.view);
    setMat4(p, "loom_MatrixP", f.view.projection);
    setMat4(p, "loom_MatrixVP", viewProj);
    setVec4(p, "loom_CameraPos", glm::vec4(f.view.position, 1.0f));
    setVec4(p, "loom_Time", glm::vec4(f.time, std::sin(f.time), std::cos(f.time), 0.0f));
    setVec4(p, "loom_Ambient", glm::vec4(f.scene.ambient, 1.0f));
}

void drawMesh(Renderer::Impl& impl, const Mesh& mesh) {
    const GpuMesh& gpu = impl.gpu.mesh(mesh);
    glBindVertexArray(gpu.vao);
    glDrawElements(GL_TRIANGLES, gpu.indexCount, GL_UNSIGNED_INT, nullptr);
    ++impl.stats.drawCalls;
}

static void drawPass(FrameContext& f, const DrawItem& item, size_t passIndex,
                     const LightInfo* light) {
    Renderer::Impl& impl = f.impl;
    const Pass& pass = item.effect->subShaders.front().passes[passIndex];
    EffectState& state = impl.stateFor(*item.asset);
    KeywordSwitches engine = engineKeywords(item, light);
    const Material& material = *item.renderer->material;
    VariantKey key = state.passes[passIndex].select({&material.keywords, f.globals, &engine});
    bool waiting = false;
    const GpuProgram* program =
        impl.program(*item.asset, passIndex, key, f.background ? &waiting : nullptr);
    const Effect* effect = item.effect;
    LightMode mode = pass.lightMode;
    RenderState renderState = pass.state;
    if (waiting) ++impl.stats.pending;
    if (!program) {
        // Still building with no earlier revision to show, the placeholder; failed, the error
        // shader: its Base pass, once, not per light.
        if (waiting && !light) impl.waitingMaterials.push_back(item.renderer->material);
        if (!waiting) ++impl.stats.errorDraws;
        EffectAsset& standIn = waiting ? *impl.placeholderEffect : *impl.errorEffect;
        if (light || !standIn.effect) return;
        program = impl.program(standIn, 0, 0);
        if (!program) return;
        effect = &*standIn.effect;
        renderState = RenderState{};
        mode = LightMode::Base;
    }
    applyState(renderState, mode);
    glUseProgram(program->id);
    setObjectUniforms(f, *program, item, f.view.projection * f.view.view);
    if (light) {
        setLightUniforms(*program, *light);
        bindShadow(impl, *program, *light, f.tuning);
    }
    applyMaterial(impl.gpu, *program, *effect, material);
    if (light && f.countSamples) {
        GLuint query = 0;
        glGenQueries(1, &query);
        glBeginQuery(GL_SAMPLES_PASSED, query);
        drawMesh(impl, *item.renderer->mesh);
        glEndQuery(GL_SAMPLES_PASSED);
        impl.sampleQueries.push_back(query);
    } else {
        drawMesh(impl, *item.renderer->mesh);
    }
    ++(light ? impl.stats.lightPasses : impl.stats.basePasses);
    if (f.record) {
        impl.draws.push_back({item.node, lightModeName(pass.lightMode),
                              state.passes[passIndex].keywords(key), effect != item.effect});
    }
}

static void drawBasePasses(FrameContext& f, const DrawItem& item) {
    const auto& passes = item.effect->subShaders.front().passes;
    for (size_t p = 0; p < passes.size(); ++p)
        if (passes[p].lightMode == LightMode::Base || passes[p].lightMode == LightMode::Always)
            drawPass(f, item, p, nullptr);
}

// Whether the item's own Base (or Always) pass writes its depth: only then does a light
// volume marked against the depth buffer hold for its Light passes.
static bool writesBaseDepth(const DrawItem& item) {
    for (const Pass& pass : item.effect->subShaders.front().passes)
        if ((pass.lightMode == LightMode::Base || pass.lightMode == LightMode::Always) &&
            pass.state.zWrite.value_or(true))
            return true;
    return false;
}

// The pixels a light's passes may touch: its screen rectangle, or the whole target.
static glm::ivec4 lightScissor(const FrameContext& f, const LightInfo& light) {
    int width = f.target.width(), height = f.target.height();
    return f.scissor ? lightRect(light, f.view, width, height) : glm::ivec4(0, 0, width, height);
}

// `rect`: the light's lightScissor().
static void drawLightPasses(FrameContext& f, const DrawItem& item, const LightInfo& light,
                            glm::ivec4 rect) {
    if (rect.z <= 0 || rect.w <= 0 || !lightReaches(light, item.bounds)) return;
    const auto& passes = item.effect->subShaders.front().passes;
    glEnable(GL_SCISSOR_TEST);
    glScissor(rect.x, rect.y, rect.z, rect.w);
    for (size_t p = 0; p < passes.size(); ++p)
        if (passes[p].lightMode == LightMode::Light) drawPass(f, item, p, &light);
    glDisable(GL_SCISSOR_TEST);
}

// [SECTION] Light volumes
static bool hasStencil(const RenderTarget& target) {
    GLuint fbo = target.framebuffer();
    GLenum attachment = fbo ? GL_STENCIL_ATTACHMENT : GL_STENCIL;
    GLint type = GL_NONE, bits = 0;
    glGetNamedFramebufferAttachmentParameteriv(fbo, attachment,
                                               GL_FRAMEBUFFER_ATTACHMENT_OBJECT_TYPE, &type);
    if (type == GL_NONE) return false;
    glGetNamedFramebufferAttachmentParameteriv(fbo, attachment,
                                               GL_FRAMEBUFFER_ATTACHMENT_STENCIL_SIZE, &bits);
    return bits >= 8;
}

// A unit cone down -Z: apex at the origin, base at z = -1 whose polygon surrounds the unit
// circle, closed by a cap.
static std::shared_ptr<Mesh> makeVolumeCone(int segments) {
    auto mesh = std::make_shared<Mesh>();
    mesh->name = "light cone";
    const float step = 6.28318531f / float(segments);
    const float outer = 1.0f / std::cos(0.5f * step);  // the polygon's edges touch the circle
    mesh->vertices.resize(size_t(segments) + 2);
    mesh->vertices[0].position = glm::vec3(0.0f);
    mesh->vertices[1].position = glm::vec3(0.0f, 0.0f, -1.0f);
    for (int i = 0; i < segments; ++i)
        mesh->vertices[size_t(i) + 2].position =
            glm::vec3(outer * std::cos(step * float(i)), outer * std::sin(step * float(i)), -1.0f);
    for (uint32_t i = 0; i < uint32_t(segments); ++i) {
        uint32_t a = i + 2, b = (i + 1) % uint32_t(segments) + 2;
        mesh->indices.insert(mesh->indices.end(), {0, b, a, 1, a, b});
    }
    mesh->computeBounds();
    return mesh;
}

// A light's volume: a unit mesh and the transform that fits it around the light's reach.
struct LightVolume {
    glm::mat4 world;
    const Mesh* mesh;
};

static LightVolume lightVolume(Renderer::Impl& impl, const LightInfo& l) {
    const Light& light = *l.light;
    float r = light.range;
    if (light.type == LightType::Spot && light.outerConeAngle < 1.3f) {  // < 75°
        glm::vec3 axis = l.direction;
        glm::vec3 u = glm::normalize(
            glm::cross(axis, std::abs(axis.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0)));
        glm::vec3 v = glm::cross(axis, u);
        float radius = r * std::tan(light.outerConeAngle);
        glm::mat4 world(glm::vec4(u * radius, 0), glm::vec4(v * radius, 0), glm::vec4(-axis * r, 0),
                        glm::vec4(l.position, 1));
        if (!impl.volumeCone) impl.volumeCone = makeVolumeCone(24);
        return {world, impl.volumeCone.get()};
    }
    // A UV sphere's faces lie inside the sphere through its vertices, by at most the angle
    // from a cell's corner to its centre: grow it by that, and a little more.
    const int rings = 12, segments = 24;
    const float pi = 3.14159265f;
    float half = std::hypot(0.5f * pi / float(rings), pi / float(segments));
    glm::mat4 world = glm::translate(glm::mat4(1.0f), l.position) *
                      glm::scale(glm::mat4(1.0f), glm::vec3(1.01f * r / std::cos(half)));
    if (!impl.volumeSphere) impl.volumeSphere = makeSphere(1.0f, rings, segments);
    return {world, impl.volumeSphere.get()};
}

// Within `rect`: a cleared stencil that counts the volume's faces behind the visible
// surface, nothing else written.
static void beginVolumeMarking(glm::ivec4 rect) {
    glEnable(GL_SCISSOR_TEST);
    glScissor(rect.x, rect.y, rect.z, rect.w);
    glEnable(GL_STENCIL_TEST);
    glStencilMask(0xFF);
    glClearStencil(0);
    glClear(GL_STENCIL_BUFFER_BIT);
    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    glDisable(GL_BLEND);
    glDisable(GL_CULL_FACE);
    glDisable(GL_POLYGON_OFFSET_FILL);
    glDepthMask(GL_FALSE);
    glDepthFunc(GL_LESS);
    glEnable(GL_DEPTH_CLAMP);
    glStencilFunc(GL_ALWAYS, 0, 0xFF);
    glStencilOpSeparate(GL_BACK, GL_KEEP, GL_INCR_WRAP, GL_KEEP);
    glStencilOpSeparate(GL_FRONT, GL_KEEP, GL_DECR_WRAP, GL_KEEP);
}

// The stencil marked: from here on only the marked pixels are drawn (the Light passes).
static void endVolumeMarking() {
    glDisable(GL_DEPTH_CLAMP);
    glDisable(GL_SCISSOR_TEST);
    glStencilMask(0);
    glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
    glStencilFunc(GL_NOTEQUAL, 0, 0xFF);
}

// Marks in the stencil buffer the pixels whose visible surface lies inside the light's
// volume (its range sphere, or for a spot its cone cut at the range), so that its Light
// passes shade only those: on llvmpipe the early stencil test skips the shading, and a
// light whose range covers a corner of the screen costs that corner. Depth-fail counting
// (faces behind the surface: back +1, front -1) is right with the camera inside the volume
// too; depth clamping keeps faces beyond the far plane. False for a directional light or an
// infinite range, whose light reaches everywhere.
static bool markLightVolume(FrameContext& f, const LightInfo& l, glm::ivec4 rect) {
    Renderer::Impl& impl = f.impl;
    const Light& light = *l.light;
    if (light.type == LightType::Directional || light.range <= 0.0f) return false;
    if (!impl.volumeEffect->effect) return false;
    // While it builds in the background the light shades its whole rectangle (the same image).
    bool waiting = false;
    const GpuProgram* program =
        impl.program(*impl.volumeEffect, 0, 0, f.background ? &waiting : nullptr);
    if (waiting) ++impl.stats.pending;
    if (!program) return false;
    LightVolume volume = lightVolume(impl, l);
    if (rect.z <= 0 || rect.w <= 0) return false;
    beginVolumeMarking(rect);
    glUseProgram(program->id);
    DrawItem item{kNoNode, nullptr, volume.world, Bounds{}, nullptr, nullptr, 0, 0};
    setObjectUniforms(f, *program, item, f.view.projection * f.view.view);
    drawMesh(impl, *volume.mesh);
    ++impl.stats.lightVolumes;
    endVolumeMarking();
    return true;
}

// [SECTION] Selection outline
void Renderer::drawOutline(const Scene& scene, const View& view, RenderTarget& target, NodeId node,
                           glm::vec4 color) {
    Impl& impl = *mImpl;
    auto outline = impl.assets.builtinEffect("Outline");
    if (!outline->effect || node >= scene.nodes.size()) return;
    const GpuProgram* program = impl.program(*outline, 0, 0);
    if (!program) return;
    glBindFramebuffer(GL_FRAMEBUFFER, target.framebuffer());
    glViewport(0, 0, target.width(), target.height());
    glEnable(GL_FRAMEBUFFER_SRGB);
    applyState(outline->effect->subShaders.front().passes[0].state, LightMode::Always);
    glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
    glEnable(GL_POLYGON_OFFSET_LINE);
    glPolygonOffset(-1.0f, -4.0f);
    glUseProgram(program->id);
    FrameContext f{impl, scene, view, target, time, false, false, false, shadows, cacheShadowMaps};
    glm::mat4 world = scene.worldMatrix(node);
    for (const MeshRenderer& r : scene.node(node).renderers) {
        if (!r.mesh) continue;
        DrawItem item{node, &r, world, r.mesh->bounds.transformed(world), nullptr, nullptr, 0, 0};
        setObjectUniforms(f, *program, item, view.projection * view.view);
        setVec4(*program, "_Color", color);
        drawMesh(impl, *r.mesh);
    }
    glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    glDisable(GL_POLYGON_OFFSET_LINE);
    glBindVertexArray(0);
}

// [SECTION] Frame
// Opaque items by queue, front to back (what hides others draws first, and the depth test
// skips what they hide); then transparent ones by queue, back to front (each blends over
// what is behind it). Gives where the transparent ones begin.
static std::vector<DrawItem>::iterator sortForDrawing(std::vector<DrawItem>& items) {
    auto opaqueEnd = std::partition(items.begin(), items.end(), [](const DrawItem& d) {
        return d.queue < kFirstTransparentQueue;
    });
    std::stable_sort(items.begin(), opaqueEnd, [](const DrawItem& a, const DrawItem& b) {
        return a.queue != b.queue ? a.queue < b.queue : a.depth < b.depth;
    });
    std::stable_sort(opaqueEnd, items.end(), [](const DrawItem& a, const DrawItem& b) {
        return a.queue != b.queue ? a.queue < b.queue : a.depth > b.depth;
    });
    return opaqueEnd;
}

static void clearTarget(const RenderTarget& target, glm::vec3 color) {
    glBindFramebuffer(GL_FRAMEBUFFER, target.framebuffer());
    glViewport(0, 0, target.width(), target.height());
    glEnable(GL_FRAMEBUFFER_SRGB);
    glEnable(GL_DEPTH_TEST);
    glDepthMask(GL_TRUE);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glDisable(GL_SCISSOR_TEST);
    glClearColor(color.r, color.g, color.b, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
}

// The frame's lights, each with the pixels its passes may touch (lightScissor).
struct FrameLights {
    const std::vector<LightInfo>& lights;
    std::vector<glm::ivec4> rects;
};

static FrameLights lightsInView(const FrameContext& f, const std::vector<LightInfo>& lights) {
    FrameLights frame{lights, {}};
    for (const LightInfo& light : lights) frame.rects.push_back(lightScissor(f, light));
    return frame;
}

// An object drawn whole in its turn: its Base passes, then its Light passes light by light.
static void drawWhole(FrameContext& f, const DrawItem& item, const FrameLights& l) {
    drawBasePasses(f, item);
    for (size_t i = 0; i < l.lights.size(); ++i) drawLightPasses(f, item, l.lights[i], l.rects[i]);
}

// Opaque objects: every Base pass first, laying down the depth of what is visible; then
// light by light its volume and every Light pass, which shade only the visible pixels the
// light can reach.
// An object without such a Base pass is drawn whole in its turn, as transparent ones are.
static void drawOpaque(FrameContext& f, std::span<const DrawItem> opaque, const FrameLights& l) {
    for (const DrawItem& item : opaque) {
        if (writesBaseDepth(item))
            drawBasePasses(f, item);
        else
            drawWhole(f, item, l);
    }
    for (size_t i = 0; i < l.lights.size(); ++i) {
        bool masked = f.stencil && markLightVolume(f, l.lights[i], l.rects[i]);
        for (const DrawItem& item : opaque)
            if (writesBaseDepth(item)) drawLightPasses(f, item, l.lights[i], l.rects[i]);
        if (masked) glDisable(GL_STENCIL_TEST);
    }
}

// Transparent objects, back to front, each with its own passes: they write no depth, so
// the volumes (marked against the opaque depth) do not hold for them.
static void drawTransparent(FrameContext& f, std::span<const DrawItem> transparent,
                            const FrameLights& l) {
    for (const DrawItem& item : transparent) drawWhole(f, item, l);
}

// Adds up the pixels this frame's Light passes shaded (Renderer::countLightSamples).
static void addUpLightSamples(Renderer::Impl& impl) {
    for (GLuint query : impl.sampleQueries) {
        GLuint64 samples = 0;
        glGetQueryObjectui64v(query, GL_QUERY_RESULT, &samples);
        impl.stats.lightSamples += int64_t(samples);
    }
    if (!impl.sampleQueries.empty())
        glDeleteQueries(GLsizei(impl.sampleQueries.size()), impl.sampleQueries.data());
    impl.sampleQueries.clear();
}

FrameStats Renderer::render(const Scene& scene, const View& view, RenderTarget& target) {
    Impl& impl = *mImpl;
    impl.stats = FrameStats{};
    impl.draws.clear();
    impl.waitingMaterials.clear();
    impl.assets.poll();

    std::vector<DrawItem> items;
    std::vector<LightInfo> lights;
    collect(scene, view, items, lights, impl.errorEffect.get());
    bool stencil = stencilLights && hasStencil(target);
    FrameContext f{impl,
                   scene,
                   view,
                   target,
                   time,
                   scissorLights,
                   stencil,
                   recordDraws,
                   shadows,
                   cacheShadowMaps,
                   countLightSamples};
    static const KeywordSwitches kNone;
    if (!globalKeywordsApply) f.globals = &kNone;
    f.background = buildInBackground;
    renderShadowMaps(f, items, lights);
    auto opaqueEnd = sortForDrawing(items);

    clearTarget(target, clearColor);
    FrameLights frameLights = lightsInView(f, lights);
    drawOpaque(f, {items.begin(), opaqueEnd}, frameLights);
    drawTransparent(f, {opaqueEnd, items.end()}, frameLights);
    glBindVertexArray(0);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
    addUpLightSamples(impl);
    impl.drewFrame = true;
    return impl.stats;
}

}  // namespace loom
