#pragma once
// Node previews (thesis ch. 5 and §5.2; docs/graph-editor.md): what a node computes — a group:
// what feeds one of its outputs — drawn as colour on a preview mesh (a sphere, a cube, a plane,
// or an object's own mesh), lit from the upper left, and framed on where the graph's vertex
// stage puts the mesh, so that a node that enlarges or displaces it still fits its field
// (thesis fig. 8.6). The graph editor's previews and `loom preview` make them the same way, in
// two halves: building (compile and validate, on any thread) and drawing (on the thread of the
// GL context, which the asset cache and the renderer belong to).
//
//     PreviewBuild built = buildPreview(graph, library, {.node = glossy}, key);  // any thread
//     PreviewStage stage;                                    // the GL context's thread
//     stage.setMesh(PreviewMesh::Cube);
//     auto material = std::make_shared<Material>();
//     stage.apply(assets, built, key, "content/materials/silver.mat", *material, problems);
//     RenderTarget target(128, 128);
//     stage.draw(renderer, material, stage.frame(renderer, *material), target);
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <engine/renderer.h>
#include <shadergraph/compiler.h>

namespace loom::plugin {

// [SECTION] Preview meshes
enum class PreviewMesh { Sphere, Cube, Plane, Object };
inline constexpr PreviewMesh kPreviewMeshes[] = {PreviewMesh::Sphere, PreviewMesh::Cube,
                                                 PreviewMesh::Plane, PreviewMesh::Object};
const char* previewMeshName(PreviewMesh mesh);  // "sphere", "cube", "plane", "object"
std::optional<PreviewMesh> previewMeshFromName(std::string_view name);

// The meshes of `node`'s renderers as one mesh, shaped as the scene shows them (its world
// transform without the translation): what PreviewMesh::Object draws on. Null for a node
// without meshes.
std::shared_ptr<Mesh> objectPreviewMesh(const Scene& scene, NodeId node);

// [SECTION] Building (any thread)
// What is previewed: a node, which of its outputs ("": its first colour output, else its
// first; a group: its first), and whether the colour is lit as a matte surface by every light
// with its shadows (a lighting node's output is lit either way).
struct PreviewRequest {
    sg::NodeId node = sg::kNoNode;
    std::string output;
    bool lit = false;
    bool operator==(const PreviewRequest&) const = default;
};

// A preview's effect (sg::compileGraph with CompilerOptions::preview), its text parsed and
// every variant validated with glslang: the stages the renderer takes over.
struct PreviewBuild {
    PreviewRequest request;
    sg::CompiledEffect effect;
    std::shared_ptr<VariantCompiler> compiled;  // none when the text did not parse
    std::shared_ptr<const Effect> parsed;
    std::vector<Diagnostic> problems;  // the parser's and glslang's (the graph's: effect)
    bool ok() const;
};
// Why a build failed, as the user reads it: its first error.
std::string firstError(const PreviewBuild& built);
// `key` names the effect as the asset cache will (its problems' file); `threads` as
// VariantCompiler::compileAll (0: all cores).
PreviewBuild buildPreview(const sg::Graph& graph, const sg::NodeLibrary& library,
                          const PreviewRequest& request, const std::string& key,
                          unsigned threads = 1);

// [SECTION] Drawing (the GL context's thread)
// The preview scene: the mesh at the origin, a directional light from the upper left of the
// view (no shadows), a faint ambient. Each mesh is looked at from its own side: a sphere from
// the front, a cube and an object from above and to the right, a plane from above at an angle.
class PreviewStage {
public:
    PreviewStage();  // a sphere 1 m in radius
    // `object`: the mesh for PreviewMesh::Object (objectPreviewMesh); without one, a sphere.
    void setMesh(PreviewMesh kind, std::shared_ptr<Mesh> object = nullptr);
    PreviewMesh mesh() const { return mKind; }
    const std::shared_ptr<Mesh>& drawnMesh() const;

    // The build handed to the asset cache under `key` (its validated stages go to the
    // renderer), and the textures it names set on `material`, their paths relative to
    // `materialFile`. Problems (a texture that does not load) are appended.
    static void apply(AssetCache& assets, const PreviewBuild& build, const std::string& key,
                      const std::filesystem::path& materialFile, Material& material,
                      std::vector<Diagnostic>& problems);
    // Where the camera looks from: every vertex, as `material`'s vertex stage puts it, inside
    // the field with a margin (a square target).
    View frame(Renderer& renderer, const Material& material) const;
    // Draws the mesh with `material` into `target`.
    FrameStats draw(Renderer& renderer, const std::shared_ptr<Material>& material, const View& view,
                    RenderTarget& target);

private:
    Scene mScene;
    NodeId mObject = kNoNode, mLight = kNoNode;
    PreviewMesh mKind = PreviewMesh::Sphere;
    std::shared_ptr<Mesh> mSphere, mCube, mPlane;
};

}  // namespace loom::plugin
