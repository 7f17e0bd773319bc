// The truth view headless (engine/truth_view.h, docs/shadows.md): its overlay marks exactly the
// pixels where the GPU's shadows and Embree's disagree, in its two colours, and leaves every other
// pixel of the picture as it was; it computes again when what it shows changes, and only then;
// Fix bias from a bias of 0 meets the shadow bar.
#include <engine/truth_view.h>
#include <gtest/gtest.h>

#include "render_support.h"

namespace loom {
namespace {

using namespace loom::test;

struct TruthScene {
    GpuContext& context = gpu();
    AssetCache assets;
    std::unique_ptr<Scene> scene;
    NodeId light = kNoNode;
    int width = 512, height = 384;
    View view;

    explicit TruthScene(const std::string& name, size_t shadowLights = 1) {
        std::vector<Diagnostic> problems;
        scene = loadGltfScene(sourcePath("content/scenes/" + name + ".gltf"), assets, problems);
        EXPECT_TRUE(scene);
        EXPECT_FALSE(hasErrors(problems));
        std::vector<NodeId> lights = shadowCastingLights(*scene);
        EXPECT_EQ(lights.size(), shadowLights);
        light = lights.empty() ? kNoNode : lights[0];
        view = sceneCameraView(*scene, scene->firstCamera(), float(width) / float(height));
    }
    Light& lightOf() { return *scene->node(light).light; }
};

std::string describe(const ShadowComparison& c) {
    return std::to_string(c.wrongPixels) + " wrong (" + std::to_string(c.falseShadow) +
           " false shadow, " + std::to_string(c.falseLit) + " false lit) of " +
           std::to_string(c.coveredPixels) + ", outside the band " +
           std::to_string(c.outsideBandPixels);
}

bool isColor(const Image& image, size_t pixel, const uint8_t (&rgb)[3]) {
    const uint8_t* p = &image.rgba[pixel * 4];
    return p[0] == rgb[0] && p[1] == rgb[1] && p[2] == rgb[2];
}

bool samePixel(const Image& a, const Image& b, size_t pixel) {
    return std::equal(&a.rgba[pixel * 4], &a.rgba[pixel * 4 + 4], &b.rgba[pixel * 4]);
}

class RestingScenes : public testing::TestWithParam<std::string> {};
// The spot and point light's resting scenes: with no bias at all but the slope-scaled polygon
// offset, the directional one's acne is a pixel or two (its map's texels are the smallest).
class AcneScenes : public testing::TestWithParam<std::string> {};

// [SECTION] The overlay
TEST_P(AcneScenes, ZeroBiasShowsFalseShadowInItsColourAndLeavesAgreementUntouched) {
    TruthScene s(GetParam());
    s.lightOf().shadowBias = 0.0f;
    Renderer renderer(s.assets);
    RenderTarget target(s.width, s.height);
    renderer.render(*s.scene, s.view, target);
    const Image plain = target.readPixels();
    TruthView truth;
    truth.compute(*s.scene, s.view, renderer, s.width, s.height, {s.light});
    ASSERT_EQ(truth.lights().size(), 1u);
    const ShadowComparison& c = truth.lights()[0].comparison;
    // Acne: surfaces shadow themselves where nothing is in the way.
    EXPECT_GT(c.outsideBandPixels, 10) << describe(c);
    EXPECT_GT(c.falseShadow, 2 * c.falseLit) << describe(c);
    Image shown = plain;
    blendOver(shown, truth.overlay());
    long red = 0, untouchedWrong = 0, touchedRight = 0;
    for (size_t i = 0; i < c.verdicts.size(); ++i) {
        switch (c.verdicts[i]) {
            case ShadowVerdict::FalseShadowOut: red += isColor(shown, i, kTruthFalseShadow); break;
            case ShadowVerdict::FalseLitOut:
                EXPECT_TRUE(isColor(shown, i, kTruthFalseLit)) << "pixel " << i;
                break;
            case ShadowVerdict::FalseShadow:
            case ShadowVerdict::FalseLit: untouchedWrong += samePixel(shown, plain, i); break;
            default: touchedRight += !samePixel(shown, plain, i);
        }
    }
    EXPECT_EQ(red,
              long(std::count(c.verdicts.begin(), c.verdicts.end(), ShadowVerdict::FalseShadowOut)))
        << "every false shadow pixel outside the band is drawn red";
    EXPECT_EQ(untouchedWrong, 0) << "a wrong pixel inside the band is tinted";
    EXPECT_EQ(touchedRight, 0) << "where the GPU and Embree agree the picture is untouched";
    if (const char* images = std::getenv("LOOM_TEST_IMAGES"))
        writePng(std::string(images) + "/truth-" + GetParam() + "-bias0.png", shown);
}

INSTANTIATE_TEST_SUITE_P(Content, AcneScenes,
                         testing::Values("shadow-resting-spot", "shadow-resting-point"), sceneName);

// [SECTION] Fix bias
TEST_P(RestingScenes, FixBiasFromZeroLeavesNoWrongPixelOutsideTheBand) {
    TruthScene s(GetParam());
    s.lightOf().shadowBias = 0.0f;
    Renderer renderer(s.assets);
    TruthView truth;
    std::vector<BiasFix> fixes =
        truth.fixBias(*s.scene, s.view, renderer, s.width, s.height, {s.light});
    ASSERT_EQ(fixes.size(), 1u);
    const BiasFix& f = fixes[0];
    EXPECT_EQ(f.before, 0.0f);
    EXPECT_GT(f.after, 0.0f);
    EXPECT_EQ(s.lightOf().shadowBias, f.after) << "the bias is set in the scene";
    EXPECT_GT(f.outsideBefore, 0);
    EXPECT_EQ(f.outsideAfter, 0);
    EXPECT_LE(100.0 * double(f.wrongAfter) / double(f.covered), 0.1);
    // What the view shows afterwards is the new bias's, and a truth view made afresh (a new
    // reference, the bias read from the scene) counts the same.
    ASSERT_EQ(truth.lights().size(), 1u);
    EXPECT_EQ(truth.lights()[0].comparison.wrongPixels, f.wrongAfter);
    TruthView fresh;
    Renderer other(s.assets);
    fresh.compute(*s.scene, s.view, other, s.width, s.height, {s.light});
    const ShadowComparison& c = fresh.lights()[0].comparison;
    EXPECT_EQ(c.wrongPixels, f.wrongAfter) << describe(c);
    EXPECT_EQ(c.outsideBandPixels, 0) << describe(c);
    EXPECT_LE(c.mismatchPercent, 0.1) << describe(c);
}

INSTANTIATE_TEST_SUITE_P(Content, RestingScenes,
                         testing::Values("shadow-resting-directional", "shadow-resting-spot",
                                         "shadow-resting-point"),
                         sceneName);

TEST(TruthView, FixBiasKeepsABiasNothingBeats) {
    TruthScene s("shadow-wall-spot");
    Renderer renderer(s.assets);
    TruthView truth;
    truth.compute(*s.scene, s.view, renderer, s.width, s.height, {s.light});
    const long wrongAtOne = truth.lights()[0].comparison.wrongPixels;
    std::vector<BiasFix> fixes =
        truth.fixBias(*s.scene, s.view, renderer, s.width, s.height, {s.light});
    ASSERT_EQ(fixes.size(), 1u);
    EXPECT_EQ(fixes[0].wrongBefore, wrongAtOne);
    EXPECT_LE(fixes[0].wrongAfter, wrongAtOne) << "never worse than the bias it had";
    EXPECT_EQ(fixes[0].outsideAfter, 0);
    EXPECT_GT(fixes[0].tried, 12) << "a scan and a search";
}

// [SECTION] Updates
TEST(TruthView, ComputesAgainWhenALightAnObjectTheCameraOrTheBiasChangesAndOnlyThen) {
    TruthScene s("shadow-resting-directional");
    Renderer renderer(s.assets);
    TruthView truth;
    auto update = [&] {
        return truth.update(*s.scene, s.view, renderer, s.width, s.height, {s.light});
    };
    EXPECT_TRUE(update()) << "the first";
    EXPECT_FALSE(update()) << "nothing changed";
    const long before = truth.lights()[0].comparison.coveredPixels;
    const int computed = truth.computed();

    s.scene->node(s.light).local.rotation = glm::angleAxis(glm::radians(4.0f), glm::vec3(0, 1, 0)) *
                                            s.scene->node(s.light).local.rotation;
    EXPECT_TRUE(update()) << "the light turned";
    EXPECT_FALSE(update());

    NodeId caster = kNoNode;  // the first object that casts a shadow and is not the floor
    for (NodeId id = 0; id < s.scene->nodes.size() && caster == kNoNode; ++id)
        if (!s.scene->node(id).renderers.empty() && s.scene->node(id).name != "Floor") caster = id;
    ASSERT_NE(caster, kNoNode);
    s.scene->node(caster).local.translation.x += 0.3f;
    EXPECT_TRUE(update()) << "an object moved";
    // The reference was refitted, not made afresh: it still gives a new one's answer.
    TruthView fresh;
    Renderer other(s.assets);
    fresh.compute(*s.scene, s.view, other, s.width, s.height, {s.light});
    EXPECT_EQ(truth.lights()[0].comparison.wrongPixels, fresh.lights()[0].comparison.wrongPixels);
    EXPECT_EQ(truth.lights()[0].comparison.falseShadow, fresh.lights()[0].comparison.falseShadow);

    s.view.view = glm::translate(s.view.view, glm::vec3(0.1f, 0.0f, 0.0f));
    EXPECT_TRUE(update()) << "the camera moved";
    s.lightOf().shadowBias = 0.5f;
    EXPECT_TRUE(update()) << "the bias changed";
    s.scene->node(caster).renderers[0].castShadows = false;
    EXPECT_TRUE(update()) << "an object stopped casting shadows";
    EXPECT_NE(truth.lights()[0].comparison.coveredPixels, 0);
    s.lightOf().color = glm::vec3(0.2f);
    EXPECT_FALSE(update()) << "a light's colour shows nothing new";
    s.scene->node(s.light).name = "Renamed Sun";
    EXPECT_FALSE(update()) << "nor its name, which the counts' label takes all the same";
    EXPECT_EQ(truth.lights()[0].name, "Renamed Sun");
    EXPECT_EQ(truth.computed(), computed + 5);
    EXPECT_GT(before, 0);
}

// Every light shown, one moved: only its comparison is made again, and all three are what a
// fresh compute says (the others' were still right).
TEST(TruthView, MovingOneLightWithEveryLightShownComputesThatOneOnly) {
    TruthScene s("entrance", 3);
    std::vector<NodeId> lights = shadowCastingLights(*s.scene);
    ASSERT_EQ(lights.size(), 3u);
    Scene* scene = s.scene.get();
    const int width = s.width, height = s.height;
    View& view = s.view;
    AssetCache& assets = s.assets;
    Renderer renderer(assets);
    TruthView truth;
    ASSERT_TRUE(truth.update(*scene, view, renderer, width, height, lights));
    EXPECT_EQ(truth.recomputedLights(), 3);
    const NodeId spot = scene->find("Spot");
    ASSERT_NE(spot, kNoNode);
    scene->node(spot).local.translation.x += 0.4f;
    ASSERT_TRUE(truth.update(*scene, view, renderer, width, height, lights));
    EXPECT_EQ(truth.recomputedLights(), 1);
    scene->node(spot).light->shadowBias = 0.3f;
    ASSERT_TRUE(truth.update(*scene, view, renderer, width, height, lights));
    EXPECT_EQ(truth.recomputedLights(), 1) << "a bias is one light's too";
    TruthView fresh;
    Renderer other(assets);
    fresh.compute(*scene, view, other, width, height, lights);
    ASSERT_EQ(fresh.lights().size(), 3u);
    ASSERT_EQ(truth.lights().size(), 3u);
    for (size_t i = 0; i < 3; ++i) {
        const ShadowComparison &a = truth.lights()[i].comparison, &b = fresh.lights()[i].comparison;
        EXPECT_EQ(truth.lights()[i].light, fresh.lights()[i].light);
        EXPECT_EQ(a.coveredPixels, b.coveredPixels) << truth.lights()[i].name;
        EXPECT_EQ(a.falseShadow, b.falseShadow) << truth.lights()[i].name;
        EXPECT_EQ(a.falseLit, b.falseLit) << truth.lights()[i].name;
    }
    EXPECT_EQ(truth.overlay().rgba, fresh.overlay().rgba);
    EXPECT_GT(truth.lights()[1].comparison.coveredPixels, 0);
    NodeId pillar = scene->find("Pillar Left");
    ASSERT_NE(pillar, kNoNode);
    scene->node(pillar).local.translation.z += 0.2f;
    ASSERT_TRUE(truth.update(*scene, view, renderer, width, height, lights));
    EXPECT_EQ(truth.recomputedLights(), 3) << "an object moved: every light's shadow may change";
}

// The editor outlines the selected light before the truth view renders: the outline's state
// (no depth writes) once left the debug render's depth uncleared, and nothing was compared.
TEST(TruthView, WhatWasDrawnBeforeDoesNotChangeTheCounts) {
    TruthScene s("shadow-resting-spot");
    Renderer renderer(s.assets);
    RenderTarget target(s.width, s.height);
    renderer.render(*s.scene, s.view, target);
    TruthView plain;
    plain.compute(*s.scene, s.view, renderer, s.width, s.height, {s.light});
    renderer.render(*s.scene, s.view, target);
    NodeId cube = kNoNode;
    for (NodeId id = 0; id < s.scene->nodes.size(); ++id)
        if (!s.scene->node(id).renderers.empty()) cube = id;
    renderer.drawOutline(*s.scene, s.view, target, cube, glm::vec4(1.0f));
    TruthView outlined;
    outlined.compute(*s.scene, s.view, renderer, s.width, s.height, {s.light});
    const ShadowComparison &a = plain.lights()[0].comparison, &b = outlined.lights()[0].comparison;
    EXPECT_GT(a.coveredPixels, 10000);
    EXPECT_EQ(b.coveredPixels, a.coveredPixels);
    EXPECT_EQ(b.falseShadow, a.falseShadow);
    EXPECT_EQ(b.falseLit, a.falseLit);
}

TEST(TruthView, ShadowsSwitchedOffShowAsFalseLight) {
    TruthScene s("shadow-resting-spot");
    Renderer renderer(s.assets);
    TruthView truth;
    truth.compute(*s.scene, s.view, renderer, s.width, s.height, {s.light});
    const long leaksBefore = truth.lights()[0].comparison.falseLit;
    setGlobalKeyword("SHADOW", false);  // as a game's code does, or a behaviour in Play
    EXPECT_TRUE(truth.update(*s.scene, s.view, renderer, s.width, s.height, {s.light}));
    clearGlobalKeyword("SHADOW");
    const ShadowComparison& c = truth.lights()[0].comparison;
    EXPECT_GT(c.falseLit, leaksBefore + 3000) << "every shadow is a leak: " << describe(c);
    EXPECT_EQ(c.falseShadow, 0) << describe(c);
}

}  // namespace
}  // namespace loom
