#include <cstddef>

#include "engine/startup.h"
#include "gpu_resources.h"

namespace loom {

GpuMesh::~GpuMesh() {
    glDeleteVertexArrays(1, &vao);
    glDeleteBuffers(1, &vbo);
    glDeleteBuffers(1, &ibo);
}
GpuTexture::~GpuTexture() {
    glDeleteTextures(1, &id);
}
GpuProgram::~GpuProgram() {
    glDeleteProgram(id);
}

const GpuUniform* GpuProgram::find(std::string_view name) const {
    auto it = uniforms.find(name);
    return it == uniforms.end() ? nullptr : &it->second;
}

// [SECTION] Meshes
static void uploadMesh(const Mesh& mesh, GpuMesh& gpu) {
    if (!gpu.vao) {
        glCreateVertexArrays(1, &gpu.vao);
        glCreateBuffers(1, &gpu.vbo);
        glCreateBuffers(1, &gpu.ibo);
    }
    glNamedBufferData(gpu.vbo, GLsizeiptr(mesh.vertices.size() * sizeof(Vertex)),
                      mesh.vertices.data(), GL_STATIC_DRAW);
    glNamedBufferData(gpu.ibo, GLsizeiptr(mesh.indices.size() * sizeof(uint32_t)),
                      mesh.indices.data(), GL_STATIC_DRAW);
    glVertexArrayVertexBuffer(gpu.vao, 0, gpu.vbo, 0, sizeof(Vertex));
    glVertexArrayElementBuffer(gpu.vao, gpu.ibo);
    struct Attribute {
        GLuint location;
        GLint size;
        size_t offset;
    };
    // Locations match the loom_Position.. inputs declared in engine/glsl/Loom.glsl.
    const Attribute attributes[] = {{0, 3, offsetof(Vertex, position)},
                                    {1, 3, offsetof(Vertex, normal)},
                                    {2, 4, offsetof(Vertex, tangent)},
                                    {3, 2, offsetof(Vertex, uv0)},
                                    {4, 2, offsetof(Vertex, uv1)}};
    for (const Attribute& a : attributes) {
        glEnableVertexArrayAttrib(gpu.vao, a.location);
        glVertexArrayAttribFormat(gpu.vao, a.location, a.size, GL_FLOAT, GL_FALSE,
                                  GLuint(a.offset));
        glVertexArrayAttribBinding(gpu.vao, a.location, 0);
    }
    gpu.indexCount = GLsizei(mesh.indices.size());
    gpu.revision = mesh.revision;
}

const GpuMesh& GpuCache::mesh(const Mesh& mesh) {
    auto& slot = mMeshes[&mesh];
    if (!slot) slot = std::make_unique<GpuMesh>();
    if (slot->revision != mesh.revision) uploadMesh(mesh, *slot);
    return *slot;
}

// [SECTION] Textures
static void uploadTexture(const Texture& texture, GpuTexture& gpu) {
    startup::Timed timed(startup::Part::Uploads);
    glDeleteTextures(1, &gpu.id);
    bool cube = texture.kind == TextureKind::Cube && texture.faces.size() == 6;
    gpu.target = cube ? GL_TEXTURE_CUBE_MAP : GL_TEXTURE_2D;
    glCreateTextures(gpu.target, 1, &gpu.id);
    gpu.revision = texture.revision;
    if (texture.faces.empty() || texture.faces[0].width <= 0) return;
    const Image& first = texture.faces[0];
    int levels = 1;
    for (int size = std::max(first.width, first.height); size > 1; size /= 2) ++levels;
    GLenum format = texture.colorSpace == ColorSpace::Srgb ? GL_SRGB8_ALPHA8 : GL_RGBA8;
    glTextureStorage2D(gpu.id, levels, format, first.width, first.height);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    for (size_t face = 0; face < (cube ? 6u : 1u); ++face) {
        const Image& img = texture.faces[face];
        if (img.width != first.width || img.height != first.height) continue;
        // Images are stored top row first; GL's 2D textures start at the bottom row, so
        // uploading as is makes v = 0 the top, as glTF UVs expect. Cube faces are authored
        // in GL's own convention.
        if (cube)
            glTextureSubImage3D(gpu.id, 0, 0, 0, GLint(face), img.width, img.height, 1, GL_RGBA,
                                GL_UNSIGNED_BYTE, img.rgba.data());
        else
            glTextureSubImage2D(gpu.id, 0, 0, 0, img.width, img.height, GL_RGBA, GL_UNSIGNED_BYTE,
                                img.rgba.data());
    }
    glGenerateTextureMipmap(gpu.id);
    glTextureParameteri(gpu.id, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTextureParameteri(gpu.id, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    GLenum wrap = cube ? GL_CLAMP_TO_EDGE : GL_REPEAT;
    glTextureParameteri(gpu.id, GL_TEXTURE_WRAP_S, wrap);
    glTextureParameteri(gpu.id, GL_TEXTURE_WRAP_T, wrap);
    glTextureParameteri(gpu.id, GL_TEXTURE_WRAP_R, wrap);
}

const GpuTexture& GpuCache::texture(const Texture& texture) {
    auto& slot = mTextures[&texture];
    if (!slot) slot = std::make_unique<GpuTexture>();
    if (slot->revision != texture.revision) uploadTexture(texture, *slot);
    return *slot;
}

// [SECTION] Programs
static bool isSampler(GLenum type) {
    return type == GL_SAMPLER_2D || type == GL_SAMPLER_CUBE || type == GL_SAMPLER_2D_SHADOW ||
           type == GL_SAMPLER_CUBE_SHADOW || type == GL_SAMPLER_2D_ARRAY ||
           type == GL_SAMPLER_2D_ARRAY_SHADOW || type == GL_SAMPLER_3D;
}

static GLuint compileGlStage(GLenum kind, const StageProgram& stage, std::string& log) {
    GLuint shader = glCreateShader(kind);
    const char* text = stage.glsl.c_str();
    glShaderSource(shader, 1, &text, nullptr);
    glCompileShader(shader);
    GLint ok = 0;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char buffer[4096] = {};
        glGetShaderInfoLog(shader, sizeof(buffer), nullptr, buffer);
        log += buffer;
    }
    return shader;
}

static void readUniforms(GpuProgram& program) {
    GLint count = 0;
    glGetProgramiv(program.id, GL_ACTIVE_UNIFORMS, &count);
    GLint nextUnit = 0;
    for (GLint i = 0; i < count; ++i) {
        char name[256];
        GLint size = 0;
        GLenum type = 0;
        glGetActiveUniform(program.id, GLuint(i), sizeof(name), nullptr, &size, &type, name);
        GpuUniform u{glGetUniformLocation(program.id, name), type, -1};
        if (isSampler(type)) {
            u.unit = nextUnit++;
            glProgramUniform1i(program.id, u.location, u.unit);
        }
        program.uniforms[name] = u;
    }
}

std::unique_ptr<GpuProgram> GpuCache::link(const CompiledVariant& variant,
                                           std::vector<Diagnostic>& problems) {
    startup::Timed timed(startup::Part::Programs);
    auto program = std::make_unique<GpuProgram>();
    if (!variant.ok()) return program;
    std::string log;
    GLuint vs = compileGlStage(GL_VERTEX_SHADER, *variant.vertex, log);
    GLuint fs = compileGlStage(GL_FRAGMENT_SHADER, *variant.fragment, log);
    program->id = glCreateProgram();
    glAttachShader(program->id, vs);
    glAttachShader(program->id, fs);
    glLinkProgram(program->id);
    glDeleteShader(vs);
    glDeleteShader(fs);
    GLint linked = 0;
    glGetProgramiv(program->id, GL_LINK_STATUS, &linked);
    if (!linked) {
        char buffer[4096] = {};
        glGetProgramInfoLog(program->id, sizeof(buffer), nullptr, buffer);
        log += buffer;
        problems.push_back(makeDiagnostic(DiagnosticCode::GlslLinkError, Severity::Error, "", "", 0,
                                          0, "the GL driver refused the program: " + log));
        return program;
    }
    readUniforms(*program);
    program->ok = true;
    return program;
}

std::unique_ptr<GpuProgram> GpuCache::linkPositionFeedback(const CompiledVariant& variant,
                                                           std::vector<Diagnostic>& problems) {
    auto program = std::make_unique<GpuProgram>();
    if (!variant.vertex || !variant.vertex->ok) return program;
    std::string log;
    GLuint vs = compileGlStage(GL_VERTEX_SHADER, *variant.vertex, log);
    program->id = glCreateProgram();
    glAttachShader(program->id, vs);
    const char* captured[] = {"gl_Position"};
    glTransformFeedbackVaryings(program->id, 1, captured, GL_INTERLEAVED_ATTRIBS);
    glLinkProgram(program->id);
    glDeleteShader(vs);
    GLint linked = 0;
    glGetProgramiv(program->id, GL_LINK_STATUS, &linked);
    if (!linked) {
        char buffer[4096] = {};
        glGetProgramInfoLog(program->id, sizeof(buffer), nullptr, buffer);
        problems.push_back(
            makeDiagnostic(DiagnosticCode::GlslLinkError, Severity::Error, "", "", 0, 0,
                           "the GL driver refused the vertex stage: " + log + buffer));
        return program;
    }
    readUniforms(*program);
    program->ok = true;
    return program;
}

}  // namespace loom
