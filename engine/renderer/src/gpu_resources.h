#pragma once
// GL copies of engine resources, created on first use and refreshed when the source's
// revision changes. Private to the engine.
#include <epoxy/gl.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "engine/scene.h"
#include "engine/variants.h"

namespace loom {

struct GpuMesh {
    GLuint vao = 0, vbo = 0, ibo = 0;
    GLsizei indexCount = 0;
    uint64_t revision = ~0ull;
    ~GpuMesh();
};

struct GpuTexture {
    GLuint id = 0;
    GLenum target = GL_TEXTURE_2D;
    uint64_t revision = ~0ull;
    ~GpuTexture();
};

struct GpuUniform {
    GLint location = -1;
    GLenum type = 0;
    GLint unit = -1;  // samplers: the texture unit assigned at link time
};

struct GpuProgram {
    GLuint id = 0;
    bool ok = false;
    std::map<std::string, GpuUniform, std::less<>> uniforms;
    ~GpuProgram();
    const GpuUniform* find(std::string_view name) const;
};

class GpuCache {
public:
    const GpuMesh& mesh(const Mesh& mesh);
    const GpuTexture& texture(const Texture& texture);
    // Links the two stages; on failure `ok` is false and the log is in `problems`.
    static std::unique_ptr<GpuProgram> link(const CompiledVariant& variant,
                                            std::vector<Diagnostic>& problems);
    // The vertex stage alone, its gl_Position captured by transform feedback (no fragment
    // stage: it draws with GL_RASTERIZER_DISCARD). Renderer::drawnVertices.
    static std::unique_ptr<GpuProgram> linkPositionFeedback(const CompiledVariant& variant,
                                                            std::vector<Diagnostic>& problems);

private:
    std::map<const Mesh*, std::unique_ptr<GpuMesh>> mMeshes;
    std::map<const Texture*, std::unique_ptr<GpuTexture>> mTextures;
};

}  // namespace loom
