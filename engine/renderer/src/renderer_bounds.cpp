// Renderer::drawnVertices: where a material's vertex stage puts a mesh's vertices, read back
// from the GPU. The vertex stage of the material's first drawing pass runs over the vertices
// as points with GL_RASTERIZER_DISCARD, its gl_Position captured by transform feedback; with
// the view and projection matrices the identity, gl_Position is the world position the stage
// computed. So a shader that moves vertices (a graph's Vertex Position) is measured by the
// code that moves them, not by a guess: the shader graph's previews frame what they draw with it.
#include <glm/gtc/matrix_inverse.hpp>

#include <cmath>
#include <optional>

#include "renderer_internal.h"

namespace loom {

namespace {

constexpr size_t kFeedbackProgramsKept = 16;

// What tells one vertex stage from another: its optimised SPIR-V, which a graph edit of the
// fragment side alone leaves as it was (the GLSL holds both stages' code, so it changes with
// every edit); the GLSL when there is none.
std::string feedbackKey(const StageProgram& vertex) {
    if (vertex.spirv.empty()) return "glsl\n" + vertex.glsl;
    std::string key = "spirv\n";
    key.append(reinterpret_cast<const char*>(vertex.spirv.data()),
               vertex.spirv.size() * sizeof(uint32_t));
    return key;
}

// The first pass that draws colour (Base, Always or Light, in the effect's order).
std::optional<size_t> drawingPass(const Effect& effect) {
    const auto& passes = effect.subShaders.front().passes;
    for (size_t p = 0; p < passes.size(); ++p)
        if (passes[p].lightMode != LightMode::ShadowCaster) return p;
    return std::nullopt;
}

}  // namespace

std::vector<glm::vec3> Renderer::drawnVertices(const Mesh& mesh, const Material& material,
                                               const glm::mat4& world) {
    Impl& impl = *mImpl;
    const std::vector<glm::vec3> fallback;
    EffectAsset* asset = material.effect.get();
    if (!asset || !asset->effect || asset->effect->subShaders.empty() || mesh.vertices.empty())
        return fallback;
    std::optional<size_t> pass = drawingPass(*asset->effect);
    if (!pass) return fallback;
    EffectState& state = impl.stateFor(*asset);
    VariantKey key = state.passes[*pass].select({&material.keywords, nullptr, nullptr});
    CompiledVariant variant =
        state.compiler->compile(*asset->effect, *pass, state.passes[*pass], key);
    if (!variant.vertex || !variant.vertex->ok) return fallback;
    const std::string stage = feedbackKey(*variant.vertex);
    auto found = impl.feedbackPrograms.find(stage);
    if (found == impl.feedbackPrograms.end()) {
        // A handful of vertex stages are in use at a time (a graph's, on the preview mesh): a
        // cache grown past that is dropped rather than kept forever.
        if (impl.feedbackPrograms.size() >= kFeedbackProgramsKept) impl.feedbackPrograms.clear();
        std::vector<Diagnostic> problems;
        std::unique_ptr<GpuProgram> linked = GpuCache::linkPositionFeedback(variant, problems);
        ++impl.feedbackLinks;
        impl.report(problems);
        found = impl.feedbackPrograms.emplace(stage, std::move(linked)).first;
    }
    const GpuProgram& program = *found->second;
    if (!program.ok) return fallback;

    glUseProgram(program.id);
    glm::mat4 identity(1.0f);
    setMat4(program, "loom_ObjectToWorld", world);
    setMat4(program, "loom_WorldToObject", glm::inverse(world));
    setMat3(program, "loom_NormalToWorld", glm::inverseTranspose(glm::mat3(world)));
    setMat4(program, "loom_MatrixV", identity);
    setMat4(program, "loom_MatrixP", identity);
    setMat4(program, "loom_MatrixVP", identity);
    setVec4(program, "loom_CameraPos", glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
    setVec4(program, "loom_Time", glm::vec4(0.0f, 0.0f, 1.0f, 0.0f));
    applyMaterial(impl.gpu, program, *asset->effect, material);

    // A draw needs a complete framebuffer even when nothing is rasterized: one without
    // attachments (GL 4.3), since the context may have none of its own (EGL offscreen).
    GLuint framebuffer = 0;
    glCreateFramebuffers(1, &framebuffer);
    glNamedFramebufferParameteri(framebuffer, GL_FRAMEBUFFER_DEFAULT_WIDTH, 1);
    glNamedFramebufferParameteri(framebuffer, GL_FRAMEBUFFER_DEFAULT_HEIGHT, 1);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
    const GLsizeiptr bytes = GLsizeiptr(mesh.vertices.size() * sizeof(glm::vec4));
    GLuint buffer = 0;
    glCreateBuffers(1, &buffer);
    glNamedBufferData(buffer, bytes, nullptr, GL_STREAM_READ);
    glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, buffer);
    glEnable(GL_RASTERIZER_DISCARD);
    glBindVertexArray(impl.gpu.mesh(mesh).vao);
    glBeginTransformFeedback(GL_POINTS);
    glDrawArrays(GL_POINTS, 0, GLsizei(mesh.vertices.size()));
    glEndTransformFeedback();
    glDisable(GL_RASTERIZER_DISCARD);
    glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, 0);
    std::vector<glm::vec4> positions(mesh.vertices.size());
    glGetNamedBufferSubData(buffer, 0, bytes, positions.data());
    glDeleteBuffers(1, &buffer);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glDeleteFramebuffers(1, &framebuffer);
    glBindVertexArray(0);
    glUseProgram(0);

    std::vector<glm::vec3> drawn;
    drawn.reserve(positions.size());
    for (const glm::vec4& p : positions) {
        glm::vec3 at = std::abs(p.w) > 1e-6f ? glm::vec3(p) / p.w : glm::vec3(p);
        if (std::isfinite(at.x) && std::isfinite(at.y) && std::isfinite(at.z)) drawn.push_back(at);
    }
    return drawn;
}

int Renderer::positionFeedbackLinks() const {
    return mImpl->feedbackLinks;
}

}  // namespace loom
