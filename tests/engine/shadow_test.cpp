// GPU shadows against the Embree reference on the content's shadow scenes, that the check
// catches broken shadows, and SHADOW / cast-shadows switches taking effect the next frame.
#include <engine/shadow_reference.h>
#include <gtest/gtest.h>

#include "render_support.h"
#include "shadow_maps.h"  // engine/renderer/src: the fitting functions

#include <glm/gtc/matrix_transform.hpp>

namespace loom {
namespace {

using namespace loom::test;

constexpr int kSize = 512;

struct ShadowScene {
    GpuContext& context = gpu();
    AssetCache assets;
    std::unique_ptr<Scene> scene;
    NodeId light = kNoNode;
    View view;

    explicit ShadowScene(const std::string& name) {
        std::vector<Diagnostic> problems;
        scene = loadGltfScene(sourcePath("content/scenes/" + name + ".gltf"), assets, problems);
        EXPECT_TRUE(scene);
        EXPECT_FALSE(hasErrors(problems));
        for (NodeId id = 0; id < scene->nodes.size(); ++id)
            if (scene->node(id).light) light = id;
        view = sceneCameraView(*scene, scene->firstCamera(), 1.0f);
    }
    ShadowLight shadowLight() const {
        glm::mat4 world = scene->worldMatrix(light);
        return {scene->node(light).light->type, glm::vec3(world[3]),
                glm::normalize(glm::vec3(world * glm::vec4(0, 0, -1, 0)))};
    }
    ShadowComparison check(const ShadowTuning& tuning = {}) {
        Renderer renderer(assets);
        renderer.shadows = tuning;
        SurfaceBuffer gpuSurfaces = renderer.renderShadowDebug(*scene, view, light, kSize, kSize);
        ShadowReference reference(*scene);
        return compareShadows(gpuSurfaces, shadowLight(), reference, 1);
    }
};

bool passes(const ShadowComparison& c) {
    return c.outsideBandPixels == 0 && c.mismatchPercent <= 0.1 && c.iou >= 0.99;
}

std::string describe(const ShadowComparison& c) {
    return std::to_string(c.wrongPixels) + " wrong of " + std::to_string(c.coveredPixels) + " (" +
           std::to_string(c.mismatchPercent) + " %), IoU " + std::to_string(c.iou) +
           ", outside band " + std::to_string(c.outsideBandPixels);
}

// [SECTION] Every light type on every setup meets the bar
class ShadowBar : public testing::TestWithParam<std::string> {};

TEST_P(ShadowBar, MatchesEmbreeWithinTheEdgeBand) {
    ShadowScene s(GetParam());
    ASSERT_NE(s.light, kNoNode);
    ShadowComparison c = s.check();
    EXPECT_GT(c.coveredPixels, kSize * kSize / 4) << "the light must reach most of the view";
    // The scene really has a shadow in view, a few thousand pixels at least.
    long shadowed = 0;
    for (size_t i = 0; i < c.difference.rgba.size(); i += 4)
        shadowed += c.difference.rgba[i] == 40;  // agreement, shadowed
    EXPECT_GT(shadowed, 3000);
    EXPECT_EQ(c.outsideBandPixels, 0) << describe(c);
    EXPECT_LE(c.mismatchPercent, 0.1) << describe(c);
    EXPECT_GE(c.iou, 0.99) << describe(c);
}

INSTANTIATE_TEST_SUITE_P(Content, ShadowBar,
                         testing::Values("shadow-resting-directional", "shadow-resting-spot",
                                         "shadow-resting-point", "shadow-wall-directional",
                                         "shadow-wall-spot", "shadow-wall-point",
                                         "shadow-sphere-directional", "shadow-sphere-spot",
                                         "shadow-sphere-point"),
                         sceneName);

// [SECTION] The check catches broken shadows
class BrokenShadows : public testing::TestWithParam<std::string> {};

TEST_P(BrokenShadows, NoBiasAtAllFailsWithAcne) {
    ShadowScene s(GetParam());
    ShadowTuning none;
    none.normalOffsetTexels = none.depthBiasTexels = none.slopeFactor = none.slopeUnits = 0.0f;
    ShadowComparison c = s.check(none);
    EXPECT_FALSE(passes(c)) << describe(c);
    EXPECT_GT(c.falseShadow, c.falseLit) << "acne is false shadow";
}

TEST_P(BrokenShadows, FarTooMuchBiasFailsWithLightLeaking) {
    ShadowScene s(GetParam());
    ShadowTuning huge;
    huge.normalOffsetTexels = huge.depthBiasTexels = 25.0f;
    ShadowComparison c = s.check(huge);
    EXPECT_FALSE(passes(c)) << describe(c);
    EXPECT_GT(c.falseLit, 0);
}

INSTANTIATE_TEST_SUITE_P(Content, BrokenShadows,
                         testing::Values("shadow-resting-directional", "shadow-wall-spot",
                                         "shadow-sphere-point"),
                         sceneName);

TEST(BrokenShadows, ShadowMatrixOffByTexelsFails) {
    for (const char* name : {"shadow-resting-directional", "shadow-sphere-spot"}) {
        ShadowScene s(name);
        ShadowTuning shifted;
        shifted.shiftTexels = {2.0f, 1.0f};
        ShadowComparison c = s.check(shifted);
        EXPECT_FALSE(passes(c)) << name << ": " << describe(c);
    }
}

// [SECTION] Switching shadows at runtime
// Pixels of an upward-facing surface that the light reaches but the GPU shadows.
std::vector<size_t> shadowedFloorPixels(ShadowScene& s) {
    Renderer renderer(s.assets);
    SurfaceBuffer b = renderer.renderShadowDebug(*s.scene, s.view, s.light, kSize, kSize);
    std::vector<size_t> out;
    for (size_t i = 0; i < b.positionVisibility.size(); ++i)
        if (b.positionVisibility[i].w == 0.0f && b.normalReached[i].w > 0.5f &&
            b.normalReached[i].y > 0.99f)
            out.push_back(i);
    return out;
}

double meanLuma(const Image& image, const std::vector<size_t>& pixels) {
    double sum = 0.0;
    for (size_t i : pixels)
        sum += image.rgba[i * 4] + image.rgba[i * 4 + 1] + image.rgba[i * 4 + 2];
    return pixels.empty() ? 0.0 : sum / (3.0 * double(pixels.size()));
}

TEST(ShadowSwitches, MaterialShadowKeywordChangesTheNextFrame) {
    ShadowScene s("shadow-resting-directional");
    std::vector<size_t> region = shadowedFloorPixels(s);
    ASSERT_GT(region.size(), 3000u);
    Renderer renderer(s.assets);
    RenderTarget target(kSize, kSize);
    auto frame = [&] {
        renderer.render(*s.scene, s.view, target);
        return meanLuma(target.readPixels(), region);
    };
    double shadowed = frame();
    auto& floor = s.scene->node(s.scene->find("Floor")).renderers.at(0).material;
    floor->setKeyword("SHADOW", false);  // game code: this material draws without shadows
    double lit = frame();
    EXPECT_GT(lit, shadowed + 40.0) << "the shadow region must light up";
    floor->clearKeyword("SHADOW");
    EXPECT_NEAR(frame(), shadowed, 0.5);
    setGlobalKeyword("NOSHADOW", true);  // globally, the same
    EXPECT_NEAR(frame(), lit, 0.5);
    clearGlobalKeyword("NOSHADOW");
    EXPECT_NEAR(frame(), shadowed, 0.5);
}

TEST(ShadowSwitches, LightCastShadowsOffAndOn) {
    ShadowScene s("shadow-wall-point");
    std::vector<size_t> region = shadowedFloorPixels(s);
    ASSERT_GT(region.size(), 3000u);
    Renderer renderer(s.assets);
    renderer.recordDraws = true;
    RenderTarget target(kSize, kSize);
    auto frame = [&] {
        FrameStats stats = renderer.render(*s.scene, s.view, target);
        EXPECT_EQ(stats.shadowMaps, s.scene->node(s.light).light->castShadows ? 1 : 0);
        return meanLuma(target.readPixels(), region);
    };
    double shadowed = frame();
    s.scene->node(s.light).light->castShadows = false;
    double lit = frame();
    EXPECT_GT(lit, shadowed + 40.0);
    for (const DrawRecord& d : renderer.draws()) {
        if (d.pass == "Light") {
            EXPECT_EQ(d.keywords.at(1), "NOSHADOW");
        }
    }
    s.scene->node(s.light).light->castShadows = true;
    EXPECT_NEAR(frame(), shadowed, 0.5);
}

// Shadow maps are kept while nothing they show changes, and drawn again when a caster moves;
// a kept map gives exactly the image a fresh one does.
TEST(ShadowCache, MapsAreKeptUntilACasterMoves) {
    ShadowScene s("shadow-sphere-spot");
    Renderer renderer(s.assets);
    RenderTarget target(kSize, kSize);
    FrameStats first = renderer.render(*s.scene, s.view, target);
    EXPECT_EQ(first.shadowMapsReused, 0);
    FrameStats second = renderer.render(*s.scene, s.view, target);
    EXPECT_EQ(second.shadowMaps, 1);
    EXPECT_EQ(second.shadowMapsReused, 1);
    EXPECT_EQ(second.shadowCasterDraws, 0);
    Image kept = target.readPixels();

    Renderer fresh(s.assets);
    fresh.cacheShadowMaps = false;
    RenderTarget freshTarget(kSize, kSize);
    fresh.render(*s.scene, s.view, freshTarget);
    EXPECT_EQ(kept.rgba, freshTarget.readPixels().rgba);

    NodeId ball = kNoNode;
    for (NodeId id = 0; id < s.scene->nodes.size(); ++id)
        if (!s.scene->node(id).renderers.empty() && s.scene->node(id).name != "Floor") ball = id;
    ASSERT_NE(ball, kNoNode);
    s.scene->node(ball).local.translation += glm::vec3(0.3f, 0.0f, 0.0f);
    FrameStats moved = renderer.render(*s.scene, s.view, target);
    EXPECT_EQ(moved.shadowMapsReused, 0);
    EXPECT_GT(moved.shadowCasterDraws, 0);
    EXPECT_NE(target.readPixels().rgba, kept.rgba);
}

TEST(ShadowSwitches, ReceiveShadowsOffLightsTheReceiver) {
    ShadowScene s("shadow-sphere-spot");
    std::vector<size_t> region = shadowedFloorPixels(s);
    ASSERT_GT(region.size(), 1000u);
    Renderer renderer(s.assets);
    RenderTarget target(kSize, kSize);
    renderer.render(*s.scene, s.view, target);
    double shadowed = meanLuma(target.readPixels(), region);
    for (MeshRenderer& r : s.scene->node(s.scene->find("Floor")).renderers) {
        r.receiveShadows = false;
    }
    renderer.render(*s.scene, s.view, target);
    EXPECT_GT(meanLuma(target.readPixels(), region), shadowed + 20.0);
}

}  // namespace
}  // namespace loom

namespace loom {
namespace {

using namespace loom::test;

// [SECTION] ShadowCaster passes move the shadow with the vertices
const char* kDisplacedEffect = R"(Shader "Test/Displaced" {
    SubShader {
        Pass {
            Tags { "LightMode" = "Base" }
            GLSLPROGRAM
            #include "Loom.glsl"
            #ifdef VERTEX
            void main() {
                gl_Position = loom_worldToClip(loom_objectToWorld(loom_Position) + vec3(OFFSET));
            }
            #endif
            #ifdef FRAGMENT
            out vec4 c;
            void main() { c = vec4(1.0); }
            #endif
            ENDGLSL
        }
        Pass {
            Tags { "LightMode" = "ShadowCaster" }
            GLSLPROGRAM
            #include "Loom.glsl"
            #ifdef VERTEX
            void main() {
                gl_Position = loom_worldToClip(loom_objectToWorld(loom_Position) + vec3(OFFSET));
            }
            #endif
            #ifdef FRAGMENT
            void main() {}
            #endif
            ENDGLSL
        }
    }
}
)";

// Floor pixels (normal up) the GPU shadows, as a mask over the image.
std::vector<uint8_t> floorShadowMask(const SurfaceBuffer& b) {
    std::vector<uint8_t> mask(b.positionVisibility.size(), 0);
    for (size_t i = 0; i < mask.size(); ++i)
        mask[i] = b.positionVisibility[i].w >= 0.0f && b.positionVisibility[i].w < 0.5f &&
                  b.normalReached[i].y > 0.99f && b.positionVisibility[i].y < 1e-3f;
    return mask;
}

double iou(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b) {
    long both = 0, either = 0;
    for (size_t i = 0; i < a.size(); ++i) both += a[i] && b[i], either += a[i] || b[i];
    return either ? double(both) / double(either) : 1.0;
}

// A caster drawn with the engine's depth pass shows the same in the map whatever its
// material shades: a material edit (a graph edit in the editor) keeps the maps, unless the
// material has a ShadowCaster pass of its own.
TEST(ShadowCache, AMaterialEditKeepsTheMapsUnlessItHasACasterPass) {
    ShadowScene s("shadow-sphere-spot");
    NodeId ball = kNoNode;
    for (NodeId id = 0; id < s.scene->nodes.size(); ++id)
        if (!s.scene->node(id).renderers.empty() && s.scene->node(id).name != "Floor") ball = id;
    ASSERT_NE(ball, kNoNode);
    Renderer renderer(s.assets);
    RenderTarget target(kSize, kSize);
    renderer.render(*s.scene, s.view, target);
    auto red = std::make_shared<Material>();
    red->effect = s.assets.builtinEffect("Default");
    red->setVector("_Color", glm::vec4(1.0f, 0.0f, 0.0f, 1.0f));
    for (MeshRenderer& r : s.scene->node(ball).renderers) r.material = red;
    FrameStats edited = renderer.render(*s.scene, s.view, target);
    EXPECT_EQ(edited.shadowMapsReused, 1);
    EXPECT_EQ(edited.shadowCasterDraws, 0);
    Renderer fresh(s.assets);
    fresh.cacheShadowMaps = false;
    RenderTarget freshTarget(kSize, kSize);
    fresh.render(*s.scene, s.view, freshTarget);
    EXPECT_EQ(target.readPixels().rgba, freshTarget.readPixels().rgba);

    auto dir = scratchDir("caster_edit");
    std::string text = kDisplacedEffect;
    for (size_t at; (at = text.find("OFFSET")) != std::string::npos;)
        text.replace(at, 6, "0.0, 0.0, 0.0");
    writeFile(dir / "caster.shader", text);
    auto own = std::make_shared<Material>();
    own->effect = s.assets.effect((dir / "caster.shader").string());
    ASSERT_TRUE(own->effect->effect);
    for (MeshRenderer& r : s.scene->node(ball).renderers) r.material = own;
    FrameStats casting = renderer.render(*s.scene, s.view, target);
    EXPECT_EQ(casting.shadowMapsReused, 0);
    EXPECT_GT(casting.shadowCasterDraws, 0);
}

TEST(ShadowCasters, AShadowCasterPassDisplacesTheShadowLikeTheObject) {
    GpuContext& context = gpu();
    (void)context;
    const float offset = 0.8f;  // along +X, in world units
    auto dir = scratchDir("displaced");
    std::string text = kDisplacedEffect;
    for (size_t at; (at = text.find("OFFSET")) != std::string::npos;)
        text.replace(at, 6, std::to_string(offset) + ", 0.0, 0.0");
    writeFile(dir / "displaced.shader", text);

    std::vector<Diagnostic> problems;
    AssetCache assets;
    auto scene = loadGltfScene(sourcePath("content/scenes/shadow-sphere-directional.gltf"), assets,
                               problems);
    ASSERT_TRUE(scene);
    NodeId sphere = scene->find("Sphere"), sun = scene->find("Sun");
    ASSERT_NE(sphere, kNoNode);
    View view = sceneCameraView(*scene, scene->firstCamera(), 1.0f);
    Renderer renderer(assets);
    auto original = floorShadowMask(renderer.renderShadowDebug(*scene, view, sun, 256, 256));

    // The same sphere, really moved.
    scene->node(sphere).local.translation.x += offset;
    auto moved = floorShadowMask(renderer.renderShadowDebug(*scene, view, sun, 256, 256));
    scene->node(sphere).local.translation.x -= offset;

    // The sphere in place, displaced by its material's vertex code (and ShadowCaster pass).
    auto material = std::make_shared<Material>();
    material->effect = assets.effect((dir / "displaced.shader").string());
    ASSERT_TRUE(material->effect->effect);
    for (MeshRenderer& r : scene->node(sphere).renderers) r.material = material;
    auto displaced = floorShadowMask(renderer.renderShadowDebug(*scene, view, sun, 256, 256));

    EXPECT_LT(iou(original, moved), 0.7) << "the offset must move the shadow visibly";
    // The debug render draws the sphere undisplaced, so it hides different floor pixels than
    // the moved sphere: compare where both see the floor.
    EXPECT_GT(iou(displaced, moved), 0.9);
}

// [SECTION] The directional map does not swim
TEST(ShadowFit, DirectionalMapIsSnappedToTexelsAsTheCameraMoves) {
    Bounds scene{glm::vec3(-5, 0, -5), glm::vec3(5, 2, 5)};
    glm::vec3 dir = glm::normalize(glm::vec3(0.3f, -1.0f, 0.2f));
    const int resolution = 1024;
    auto texelOfOrigin = [&](float cameraX) {
        View v;
        v.position = {cameraX, 3.0f, 6.0f};
        v.view = glm::lookAt(v.position, glm::vec3(cameraX, 0, 0), glm::vec3(0, 1, 0));
        v.projection = glm::perspective(0.8f, 1.0f, 0.1f, 40.0f);
        ShadowProjection p = fitDirectional(dir, v, scene, resolution);
        glm::vec4 clip = p.viewProj[0] * glm::vec4(0, 0, 0, 1);
        return glm::vec2(clip) * 0.5f * float(resolution);  // in texels from the centre
    };
    glm::vec2 first = texelOfOrigin(0.0f);
    for (float x = 0.001f; x < 0.05f; x += 0.0037f) {
        glm::vec2 t = texelOfOrigin(x);
        // The world moves across the map only by whole texels.
        glm::vec2 d = t - first;
        EXPECT_NEAR(d.x, std::round(d.x), 1e-2f) << x;
        EXPECT_NEAR(d.y, std::round(d.y), 1e-2f) << x;
    }
}

}  // namespace
}  // namespace loom
