#pragma once
// The forward renderer (docs/renderer.md). Per camera: opaque objects front to back, each drawn
// once in its Base pass (ambient + emission); then per light, every object it reaches once
// more (Light pass, additive, limited to the light's screen rectangle and, for point and spot
// lights, to the pixels inside the light's volume, marked in the stencil buffer); then
// transparent objects back to front, each with its own passes. Variants are chosen per draw from
// the engine's pass keywords, the material's and the global keywords (docs/keywords.md); GL
// programs are built on first use and cached; a variant that fails draws with the error shader.
//
//     loom::Renderer renderer(assets);
//     loom::RenderTarget target(512, 512);
//     loom::View view = loom::sceneCameraView(scene, scene.firstCamera(), 1.0f);
//     renderer.render(scene, view, target);
//     loom::writePng("out.png", target.readPixels());
#include <glm/mat4x4.hpp>

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/assets.h"
#include "engine/gpu.h"
#include "engine/scene.h"
#include "engine/surface_buffer.h"
#include "engine/variants.h"

namespace loom {

struct View {
    glm::mat4 view{1.0f};
    glm::mat4 projection{1.0f};
    glm::vec3 position{0.0f};
};

// The view from a scene camera node (or a default view of the scene's bounds when
// `camera` is kNoNode).
View sceneCameraView(const Scene& scene, NodeId camera, float aspect);

struct FrameStats {
    int drawCalls = 0;
    int basePasses = 0;
    int lightPasses = 0;
    int shadowMaps = 0;        // maps used (a point light's cube counts once)
    int shadowMapsReused = 0;  // of those, kept from an earlier frame: nothing they show changed
    int shadowCasterDraws = 0;
    int lightVolumes = 0;      // point and spot light volumes marked in the stencil buffer
    int64_t lightSamples = 0;  // pixels shaded by Light passes (with countLightSamples)
    int errorDraws = 0;        // draws made with the error shader
    int programsBuilt = 0;     // GL programs linked during this frame
    // Passes drawn with the placeholder shader, or with an older revision's program, because
    // their own program is still being built (Renderer::buildInBackground).
    int pending = 0;
};

// What a draw used, for tests and the editor: the keywords of the chosen variant.
struct DrawRecord {
    NodeId node = kNoNode;
    std::string pass;  // "Base", "Light", "Always"
    std::vector<std::string> keywords;
    bool error = false;
};

// How shadow maps are biased (defaults tuned with `loom shadowcheck` on the content's
// shadow scenes; a light's `shadowBias` scales the first two).
struct ShadowTuning {
    float normalOffsetTexels = 0.3f;  // lookup point moved along the normal
    float depthBiasTexels = 0.25f;    // ... and towards the light
    float slopeFactor = 1.5f;         // glPolygonOffset while drawing casters
    float slopeUnits = 2.0f;
    glm::vec2 shiftTexels{0.0f};  // moves every 2D shadow matrix (to test the checks)
};

class Renderer {
public:
    explicit Renderer(AssetCache& assets);
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    FrameStats render(const Scene& scene, const View& view, RenderTarget& target);

    // What the GPU's shadows give for `light` at every pixel (docs/shadows.md, `loom
    // shadowcheck`): the shaded point, its visibility, its geometric normal, whether the
    // light reaches it. Drawn with only that light, into float targets of the given size, with
    // the SHADOW / NOSHADOW switches each object's frame draw sees (its material's, the global
    // ones, its receive-shadows switch).
    SurfaceBuffer renderShadowDebug(const Scene& scene, const View& view, NodeId light, int width,
                                    int height);
    // The same into `out`, whose buffers are reused when they have the size already (the
    // truth view renders one a frame).
    void renderShadowDebug(const Scene& scene, const View& view, NodeId light, int width,
                           int height, SurfaceBuffer& out);

    // Where `material`'s vertex stage puts each of `mesh`'s vertices drawn at `world` (its
    // first pass that is no ShadowCaster, with the material's keywords; time 0), in world
    // space, read back from the GPU (transform feedback): for framing what a shader that
    // moves vertices draws (the shader graph's node previews). Empty when the material has no
    // vertex stage that builds.
    std::vector<glm::vec3> drawnVertices(const Mesh& mesh, const Material& material,
                                         const glm::mat4& world);
    // The programs drawnVertices linked so far: one per vertex stage (told apart by its
    // SPIR-V), kept, so measuring again after an edit that left the vertex stage as it was (a
    // graph edit of the fragment side) links none.
    int positionFeedbackLinks() const;

    // Draws `node`'s meshes as an outline (wireframe over what is there), for the editor.
    void drawOutline(const Scene& scene, const View& view, RenderTarget& target, NodeId node,
                     glm::vec4 color);

    float time = 0.0f;           // seconds, for loom_Time
    glm::vec3 clearColor{0.0f};  // linear: where nothing is drawn
    ShadowTuning shadows;
    bool scissorLights = true;  // limit light passes to the light's screen rectangle
    // ... and, on a target with a stencil buffer, to the pixels inside a point or spot
    // light's volume (its range sphere, a spot's cone)
    bool stencilLights = true;
    // Keep a light's shadow map while nothing it shows changes (its projection, the casters,
    // their transforms, meshes, materials and keywords; the time when a caster moves its
    // vertices), as engines cache static shadows.
    bool cacheShadowMaps = true;
    bool recordDraws = false;  // fill `draws()` each frame
    // Draws see the global keywords (setGlobalKeyword). Off for a renderer on another thread
    // (the editor's thumbnails), which must not read what the main thread changes.
    bool globalKeywordsApply = true;
    // Count the pixels Light passes shade (FrameStats::lightSamples), with occlusion queries
    // that make the frame wait for the GPU: for tests and benchmarks.
    bool countLightSamples = false;
    // Validate a material's GLSL variants on worker threads, as the editor does at start: a
    // pass whose program is not built yet draws meanwhile with the program of the material's
    // last good revision, or (none yet) the placeholder shader's Base pass, and counts in
    // FrameStats::pending. The program is linked in the first frame after its stages arrive.
    // Engine shaders, and stages compiled elsewhere (a graph edit's), are built at once.
    bool buildInBackground = false;
    // Waits until a background build finishes or `limit` passes; false when nothing builds.
    bool waitForPrograms(std::chrono::milliseconds limit);
    const std::vector<DrawRecord>& draws() const;

    // Every GLSL / link problem met so far (each reported once).
    const std::vector<Diagnostic>& problems() const;

    struct Impl;  // defined in renderer.cpp

private:
    std::unique_ptr<Impl> mImpl;
};

}  // namespace loom
