// The forward renderer against closed-form lighting, keyword switching between frames,
// error shaders, hot reload, light culling and draw order.
#include <gtest/gtest.h>

#include <thread>

#include "render_support.h"

namespace loom {
namespace {

using namespace loom::test;
namespace fs = std::filesystem;

constexpr int kSize = 256;
constexpr float kHalf = 2.0f;
constexpr float kPi = 3.14159265f;

// [SECTION] Analytic light tests: one light over a white Lambert floor, ambient off
struct LitFloor {
    AssetCache assets;
    Scene scene;
    NodeId camera;
    LitFloor() {
        gpu();
        scene.ambient = glm::vec3(0.0f);
        auto material = std::make_shared<Material>();
        material->effect = assets.builtinEffect("Default");
        addMeshNode(scene, "Floor", floorMesh(kHalf), material);
        camera = addTopCamera(scene, kHalf);
    }
    Image render() {
        Renderer renderer(assets);
        RenderTarget target(kSize, kSize);
        renderer.render(scene, sceneCameraView(scene, camera, 1.0f), target);
        EXPECT_TRUE(renderer.problems().empty()) << renderer.problems().front().format();
        Image image = target.readPixels();
        if (std::getenv("LOOM_TEST_IMAGES"))  // look at what a test compared
            writePng(std::string(std::getenv("LOOM_TEST_IMAGES")) + "/" +
                         testing::UnitTest::GetInstance()->current_test_info()->name() + ".png",
                     image);
        return image;
    }
    static glm::vec3 worldAt(int column, int row) {
        return {-kHalf + 2 * kHalf * (column + 0.5f) / kSize, 0.0f,
                -kHalf + 2 * kHalf * (row + 0.5f) / kSize};
    }
};

// glTF KHR_lights_punctual: inverse square windowed by range, smooth cone falloff.
float rangeAttenuation(float d, float range) {
    float att = 1.0f / (d * d);
    if (range <= 0.0f) return att;
    float w = std::clamp(1.0f - std::pow(d / range, 4.0f), 0.0f, 1.0f);
    return w * w * att;
}

enum class Region { Any, InsideCone, Penumbra, OutsideCone, PastRange };

struct Check {
    int compared = 0, worst = 0;
    std::map<Region, int> seen;
};

// Compares every 4th pixel of `image` with `expected(world point)` (linear radiance) and
// `region` (for counting), within 2/255 after sRGB encoding.
template <typename Expected, typename Classify>
Check compareWithClosedForm(const Image& image, Expected expected, Classify region) {
    Check c;
    for (int row = 1; row < kSize; row += 4)
        for (int column = 2; column < kSize; column += 4) {
            glm::vec3 p = LitFloor::worldAt(column, row);
            float want = srgbEncode(expected(p)) * 255.0f;
            glm::u8vec4 got = pixel(image, column, row);
            Region r = region(p);
            ++c.seen[r];
            if (r == Region::PastRange || r == Region::OutsideCone) {
                // Exactly black: the light adds nothing, not "almost nothing".
                EXPECT_EQ(int(got.r), 0) << "at " << column << "," << row;
            }
            for (int ch = 0; ch < 3; ++ch) {
                int diff = int(std::lround(std::abs(got[ch] - want)));
                c.worst = std::max(c.worst, diff);
                EXPECT_LE(std::abs(got[ch] - want), 2.0f)
                    << "pixel " << column << "," << row << " channel " << ch;
            }
            ++c.compared;
        }
    return c;
}

TEST(RenderAnalytic, PointLightFollowsTheGltfFalloffAndIsZeroPastRange) {
    LitFloor f;
    Light light;
    light.type = LightType::Point;
    light.intensity = 2.0f;
    light.range = 2.2f;
    glm::vec3 at(0.3f, 0.8f, -0.2f);
    addLight(f.scene, light, at, {0, -1, 0});
    Image image = f.render();
    Check c = compareWithClosedForm(
        image,
        [&](glm::vec3 p) {
            float d = glm::length(at - p);
            float nl = at.y / d;
            return light.intensity * rangeAttenuation(d, light.range) * nl / kPi;
        },
        [&](glm::vec3 p) {
            return glm::length(at - p) >= light.range ? Region::PastRange : Region::Any;
        });
    EXPECT_GT(c.seen[Region::PastRange], 100);
    EXPECT_GT(c.seen[Region::Any], 1000);
}

TEST(RenderAnalytic, SpotLightInsidePenumbraAndOutsideTheCone) {
    LitFloor f;
    Light light;
    light.type = LightType::Spot;
    light.intensity = 3.0f;
    light.innerConeAngle = 0.35f;
    light.outerConeAngle = 0.6f;
    glm::vec3 at(-0.2f, 1.5f, 0.1f);
    glm::vec3 dir = glm::normalize(glm::vec3(0.1f, -1.0f, 0.05f));
    addLight(f.scene, light, at, dir);
    Image image = f.render();
    float cosInner = std::cos(light.innerConeAngle), cosOuter = std::cos(light.outerConeAngle);
    auto cd = [&](glm::vec3 p) { return glm::dot(dir, glm::normalize(p - at)); };
    Check c = compareWithClosedForm(
        image,
        [&](glm::vec3 p) {
            float d = glm::length(at - p);
            float t = std::clamp((cd(p) - cosOuter) / (cosInner - cosOuter), 0.0f, 1.0f);
            return light.intensity * t * t / (d * d) * (at.y / d) / kPi;
        },
        [&](glm::vec3 p) {
            float cosine = cd(p);
            if (cosine >= cosInner) return Region::InsideCone;
            if (cosine > cosOuter + 1e-3f) return Region::Penumbra;
            return cosine < cosOuter - 1e-3f ? Region::OutsideCone : Region::Any;
        });
    EXPECT_GT(c.seen[Region::InsideCone], 100);
    EXPECT_GT(c.seen[Region::Penumbra], 100);
    EXPECT_GT(c.seen[Region::OutsideCone], 100);
}

TEST(RenderAnalytic, DirectionalLightIsUniformAndFollowsTheCosineLaw) {
    LitFloor f;
    Light light;
    light.type = LightType::Directional;
    light.intensity = 1.7f;
    light.color = {1.0f, 0.8f, 0.5f};
    glm::vec3 dir = glm::normalize(glm::vec3(0.4f, -1.0f, -0.3f));
    addLight(f.scene, light, {0, 3, 0}, dir);
    Image image = f.render();
    float nl = -dir.y;
    for (int ch = 0; ch < 3; ++ch) {
        float want = srgbEncode(light.intensity * light.color[ch] * nl / kPi) * 255.0f;
        for (int row = 3; row < kSize; row += 17)
            for (int column = 5; column < kSize; column += 17)
                ASSERT_LE(std::abs(pixel(image, column, row)[ch] - want), 2.0f) << ch;
    }
}

// [SECTION] Keyword switching between frames
const char* kKeywordEffect = R"(Shader "Test/Keywords" {
    SubShader {
        Pass {
            Tags { "LightMode" = "Base" }
            GLSLPROGRAM
            #pragma multi_compile _ TINT
            #include "Loom.glsl"
            #ifdef VERTEX
            void main() { gl_Position = loom_worldToClip(loom_objectToWorld(loom_Position)); }
            #endif
            #ifdef FRAGMENT
            out vec4 c;
            void main() {
            #ifdef TINT
                c = vec4(0.0, 0.0, 1.0, 1.0);
            #else
                c = vec4(0.0, 0.0, 0.0, 1.0);
            #endif
            }
            #endif
            ENDGLSL
        }
        Pass {
            Tags { "LightMode" = "Light" }
            GLSLPROGRAM
            #pragma multi_compile POINT SPOT DIRECTIONAL
            #pragma multi_compile SHADOW NOSHADOW
            #include "Loom.glsl"
            #ifdef VERTEX
            void main() { gl_Position = loom_worldToClip(loom_objectToWorld(loom_Position)); }
            #endif
            #ifdef FRAGMENT
            out vec4 c;
            void main() {
            #ifdef SHADOW
                c = vec4(1.0, 0.0, 0.0, 0.0);
            #else
                c = vec4(0.0, 1.0, 0.0, 0.0);
            #endif
            }
            #endif
            ENDGLSL
        }
    }
}
)";

struct KeywordScene {
    GpuContext& context = gpu();  // first: the members below need a GL context
    fs::path dir = scratchDir("keywords");
    AssetCache assets;
    Scene scene;
    std::shared_ptr<Material> material = std::make_shared<Material>();
    NodeId camera, light;
    Renderer renderer{assets};
    RenderTarget target{64, 64};
    KeywordScene() {
        gpu();
        writeFile(dir / "keywords.shader", kKeywordEffect);
        material->effect = assets.effect((dir / "keywords.shader").string());
        addMeshNode(scene, "Floor", floorMesh(kHalf), material);
        camera = addTopCamera(scene, kHalf);
        Light sun;
        sun.type = LightType::Directional;
        light = addLight(scene, sun, {0, 3, 0}, {0, -1, 0});
        renderer.recordDraws = true;
    }
    ~KeywordScene() {
        clearGlobalKeyword("SHADOW");
        clearGlobalKeyword("NOSHADOW");
    }
    glm::u8vec4 frame() {
        renderer.render(scene, sceneCameraView(scene, camera, 1.0f), target);
        return pixel(target.readPixels(), 32, 32);
    }
    std::vector<std::string> lightKeywords() const {
        for (const DrawRecord& d : renderer.draws())
            if (d.pass == "Light") return d.keywords;
        return {};
    }
};

TEST(RenderKeywords, MaterialShadowSwitchTakesEffectOnTheNextFrame) {
    KeywordScene k;
    EXPECT_EQ(k.frame(), glm::u8vec4(255, 0, 0, 255));  // light casts, floor receives: SHADOW
    EXPECT_EQ(k.lightKeywords(), (std::vector<std::string>{"DIRECTIONAL", "SHADOW"}));
    k.material->setKeyword("SHADOW", false);
    EXPECT_EQ(k.frame(), glm::u8vec4(0, 255, 0, 255));
    EXPECT_EQ(k.lightKeywords(), (std::vector<std::string>{"DIRECTIONAL", "NOSHADOW"}));
    k.material->clearKeyword("SHADOW");
    EXPECT_EQ(k.frame(), glm::u8vec4(255, 0, 0, 255));
}

TEST(RenderKeywords, GlobalSwitchAppliesUnlessTheMaterialOverridesIt) {
    KeywordScene k;
    setGlobalKeyword("NOSHADOW", true);
    EXPECT_EQ(k.frame(), glm::u8vec4(0, 255, 0, 255));
    k.material->setKeyword("SHADOW", true);  // material beats global
    EXPECT_EQ(k.frame(), glm::u8vec4(255, 0, 0, 255));
    k.material->clearKeyword("SHADOW");
    clearGlobalKeyword("NOSHADOW");
    setGlobalKeyword("SHADOW", false);
    EXPECT_EQ(k.frame(), glm::u8vec4(0, 255, 0, 255));
}

TEST(RenderKeywords, EngineSetsNoShadowWhenTheLightDoesNotCast) {
    KeywordScene k;
    k.scene.node(k.light).light->castShadows = false;
    EXPECT_EQ(k.frame(), glm::u8vec4(0, 255, 0, 255));
    k.scene.node(k.light).light->castShadows = true;
    EXPECT_EQ(k.frame(), glm::u8vec4(255, 0, 0, 255));
    k.scene.node(0).renderers[0].receiveShadows = false;
    EXPECT_EQ(k.frame(), glm::u8vec4(0, 255, 0, 255));
}

TEST(RenderKeywords, BasePassKeywordFromTheMaterial) {
    KeywordScene k;
    k.scene.node(k.light).light->intensity = 0.0f;
    k.scene.nodes.erase(k.scene.nodes.begin() + k.light);  // no light: Base pass only
    EXPECT_EQ(k.frame(), glm::u8vec4(0, 0, 0, 255));
    k.material->setKeyword("TINT", true);
    EXPECT_EQ(k.frame(), glm::u8vec4(0, 0, 255, 255));
}

// [SECTION] Errors and hot reload
const char* kSolidEffect = R"(Shader "Test/Solid" {
    SubShader {
        Pass {
            Tags { "LightMode" = "Base" }
            GLSLPROGRAM
            #include "Loom.glsl"
            #ifdef VERTEX
            void main() { gl_Position = loom_worldToClip(loom_objectToWorld(loom_Position)); }
            #endif
            #ifdef FRAGMENT
            out vec4 c;
            void main() { c = vec4(COLOR, 1.0); }
            #endif
            ENDGLSL
        }
    }
}
)";

std::string solidEffect(const std::string& color) {
    std::string text = kSolidEffect;
    return text.replace(text.find("COLOR"), 5, color);
}

struct SolidScene {
    GpuContext& context = gpu();  // first: the members below need a GL context
    fs::path dir;
    AssetCache assets;
    Scene scene;
    NodeId camera;
    Renderer renderer{assets};
    RenderTarget target{32, 32};
    explicit SolidScene(const std::string& name, const std::string& effectText,
                        const std::string& materialText = R"({"shader": "solid.shader"})")
        : dir(scratchDir(name)) {
        gpu();
        writeFile(dir / "solid.shader", effectText);
        writeFile(dir / "solid.mat", materialText);
        addMeshNode(scene, "Floor", floorMesh(kHalf),
                    assets.material((dir / "solid.mat").string()));
        camera = addTopCamera(scene, kHalf);
    }
    glm::u8vec4 frame() {
        renderer.render(scene, sceneCameraView(scene, camera, 1.0f), target);
        return pixel(target.readPixels(), 16, 16);
    }
    // Rewrites a file so that its modification time surely changes, then waits past the
    // asset cache's polling interval.
    void edit(const std::string& file, const std::string& text) {
        auto before = fs::last_write_time(dir / file);
        writeFile(dir / file, text);
        fs::last_write_time(dir / file, before + std::chrono::seconds(1));
        std::this_thread::sleep_for(std::chrono::milliseconds(300));
    }
};

TEST(RenderErrors, AFailingVariantDrawsTheErrorShaderAndNamesTheLine) {
    SolidScene s("glsl_error", solidEffect("undefinedColor"));
    EXPECT_EQ(s.frame(), glm::u8vec4(255, 0, 255, 255));
    ASSERT_FALSE(s.renderer.problems().empty());
    const Diagnostic& d = s.renderer.problems()[0];
    EXPECT_EQ(d.code, DiagnosticCode::GlslError);
    EXPECT_EQ(fs::path(d.where.file).filename(), "solid.shader");
    EXPECT_EQ(d.where.line, 12);
}

// An object whose material or effect never loaded stays visible, in the error color (as
// Unity's magenta), rather than vanishing from the scene.
TEST(RenderErrors, AnEffectThatNeverParsedDrawsTheErrorShader) {
    SolidScene s("never_parsed", solidEffect("vec3(1.0, 0.0, 0.0)").substr(0, 60));
    EXPECT_EQ(s.frame(), glm::u8vec4(255, 0, 255, 255));
}

TEST(RenderErrors, AMaterialThatDoesNotLoadDrawsTheErrorShader) {
    SolidScene s("material_broken", solidEffect("vec3(1.0, 0.0, 0.0)"), R"({"shader": )");
    EXPECT_EQ(s.frame(), glm::u8vec4(255, 0, 255, 255));
    s.edit("solid.mat", R"({"shader": "solid.shader"})");  // fixed: drawn with its effect
    EXPECT_EQ(s.frame(), glm::u8vec4(255, 0, 0, 255));
}

TEST(RenderHotReload, EditedEffectShowsWithinASecond) {
    SolidScene s("reload_effect", solidEffect("vec3(1.0, 0.0, 0.0)"));
    EXPECT_EQ(s.frame(), glm::u8vec4(255, 0, 0, 255));
    s.edit("solid.shader", solidEffect("vec3(0.0, 1.0, 0.0)"));
    EXPECT_EQ(s.frame(), glm::u8vec4(0, 255, 0, 255));
}

TEST(RenderHotReload, BrokenEditKeepsTheLastGoodShaderDrawing) {
    SolidScene s("reload_broken", solidEffect("vec3(1.0, 0.0, 0.0)"));
    EXPECT_EQ(s.frame(), glm::u8vec4(255, 0, 0, 255));
    s.edit("solid.shader", solidEffect("vec3(1.0, 0.0, 0.0)").substr(0, 60));  // truncated
    EXPECT_EQ(s.frame(), glm::u8vec4(255, 0, 0, 255));
    auto effect = s.assets.effect((s.dir / "solid.shader").string());
    EXPECT_TRUE(hasErrors(effect->problems));
    s.edit("solid.shader", solidEffect("nope"));  // parses, but the GLSL fails
    EXPECT_EQ(s.frame(), glm::u8vec4(255, 0, 0, 255));
    EXPECT_FALSE(s.renderer.problems().empty());
    s.edit("solid.shader", solidEffect("vec3(0.0, 0.0, 1.0)"));
    EXPECT_EQ(s.frame(), glm::u8vec4(0, 0, 255, 255));
}

TEST(RenderHotReload, EditedMaterialShowsWithinASecond) {
    std::string effect = solidEffect("_Color.rgb");
    effect.insert(effect.find("SubShader"),
                  "Properties { _Color (\"Color\", Color) = (1, 1, 1, 1) }\n    ");
    effect.insert(effect.find("#ifdef VERTEX"), "uniform vec4 _Color;\n            ");
    SolidScene s("reload_material", effect);
    EXPECT_EQ(s.frame(), glm::u8vec4(255, 255, 255, 255));
    s.edit("solid.mat", R"({"shader": "solid.shader", "properties": {"_Color": [0, 0, 1, 1]}})");
    EXPECT_EQ(s.frame(), glm::u8vec4(0, 0, 255, 255));
}

// [SECTION] Background builds (Renderer::buildInBackground, the editor's fast start)
// Frames until nothing is pending (at most 10 s); the last frame's center pixel.
glm::u8vec4 frameWhenBuilt(SolidScene& s) {
    auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (std::chrono::steady_clock::now() < until) {
        FrameStats stats =
            s.renderer.render(s.scene, sceneCameraView(s.scene, s.camera, 1.0f), s.target);
        if (stats.pending == 0) return pixel(s.target.readPixels(), 16, 16);
        s.renderer.waitForPrograms(std::chrono::milliseconds(100));
    }
    ADD_FAILURE() << "still pending after 10 s";
    return {};
}

TEST(RenderBackground, AProgramBuildsBehindThePlaceholderThenDraws) {
    SolidScene s("background_first", solidEffect("vec3(1.0, 0.0, 0.0)"));
    s.renderer.buildInBackground = true;
    View view = sceneCameraView(s.scene, s.camera, 1.0f);
    EXPECT_GT(s.renderer.render(s.scene, view, s.target).pending, 0);
    glm::u8vec4 placeholder = pixel(s.target.readPixels(), 16, 16);
    EXPECT_TRUE(placeholder.r == placeholder.g && placeholder.g == placeholder.b)
        << "the placeholder is grey";
    EXPECT_EQ(frameWhenBuilt(s), glm::u8vec4(255, 0, 0, 255));
    EXPECT_TRUE(s.renderer.problems().empty());
}

TEST(RenderBackground, AnEditedEffectDrawsItsOldProgramUntilTheNewOneIsBuilt) {
    SolidScene s("background_edit", solidEffect("vec3(1.0, 0.0, 0.0)"));
    s.renderer.buildInBackground = true;
    EXPECT_EQ(frameWhenBuilt(s), glm::u8vec4(255, 0, 0, 255));
    s.edit("solid.shader", solidEffect("vec3(0.0, 1.0, 0.0)"));
    // The frame that sees the edit starts the new build and draws the old program meanwhile.
    View view = sceneCameraView(s.scene, s.camera, 1.0f);
    EXPECT_GT(s.renderer.render(s.scene, view, s.target).pending, 0);
    EXPECT_EQ(pixel(s.target.readPixels(), 16, 16), glm::u8vec4(255, 0, 0, 255));
    EXPECT_EQ(frameWhenBuilt(s), glm::u8vec4(0, 255, 0, 255));
}

TEST(RenderBackground, AVariantThatFailsInTheBackgroundDrawsTheErrorShader) {
    SolidScene s("background_error", solidEffect("undefinedColor"));
    s.renderer.buildInBackground = true;
    EXPECT_EQ(frameWhenBuilt(s), glm::u8vec4(255, 0, 255, 255));
    ASSERT_FALSE(s.renderer.problems().empty());
    EXPECT_EQ(s.renderer.problems()[0].code, DiagnosticCode::GlslError);
    EXPECT_EQ(s.renderer.problems()[0].where.line, 12);
}

// [SECTION] Light culling and draw order
TEST(RenderPasses, ALightDrawsOnlyObjectsItsRangeReaches) {
    LitFloor f;
    Light light;
    light.type = LightType::Point;
    light.range = 1.0f;
    NodeId l = addLight(f.scene, light, {5.0f, 0.5f, 0.0f}, {0, -1, 0});
    Renderer renderer(f.assets);
    RenderTarget target(32, 32);
    View view = sceneCameraView(f.scene, f.camera, 1.0f);
    EXPECT_EQ(renderer.render(f.scene, view, target).lightPasses, 0);
    f.scene.node(l).light->range = 4.0f;
    EXPECT_EQ(renderer.render(f.scene, view, target).lightPasses, 1);
    f.scene.node(l).light->type = LightType::Spot;  // pointing down, away from the floor's part
    f.scene.node(l).light->outerConeAngle = 0.2f;
    EXPECT_EQ(renderer.render(f.scene, view, target).lightPasses, 0);
}

// Renders with and without light volumes: the same image, and the pixels Light passes shade.
struct VolumeRun {
    Image image;
    int64_t samples = 0;
    int volumes = 0;
};
static VolumeRun renderWithVolumes(LitFloor& f, bool volumes) {
    Renderer renderer(f.assets);
    renderer.stencilLights = volumes;
    renderer.countLightSamples = true;
    RenderTarget target(kSize, kSize);
    FrameStats stats = renderer.render(f.scene, sceneCameraView(f.scene, f.camera, 1.0f), target);
    return {target.readPixels(), stats.lightSamples, stats.lightVolumes};
}

TEST(RenderPasses, LightVolumesShadeOnlyThePixelsASpotLightReaches) {
    LitFloor f;
    Light light;
    light.type = LightType::Spot;
    light.range = 10.0f;  // the range alone reaches the whole floor
    light.intensity = 20.0f;
    light.outerConeAngle = 0.2f;
    light.innerConeAngle = 0.1f;
    light.castShadows = false;
    addLight(f.scene, light, {0.5f, 3.0f, 0.0f}, {0, -1, 0});
    VolumeRun without = renderWithVolumes(f, false), with = renderWithVolumes(f, true);
    EXPECT_EQ(without.volumes, 0);
    EXPECT_EQ(with.volumes, 1);
    EXPECT_LE(maxChannelDifference(with.image, without.image), 1);
    // The cone meets the floor in a disc of radius 3 tan(0.2) = 0.61 (1.2 of the floor's 16
    // square units): the whole floor without the volume, under a tenth of it with.
    EXPECT_EQ(without.samples, int64_t(kSize) * kSize);
    EXPECT_LT(with.samples, without.samples / 10);
    EXPECT_GT(with.samples, 0);
}

TEST(RenderPasses, LightVolumesHoldWithTheCameraInsideThem) {
    LitFloor f;  // the camera is 5 units above the floor
    Light light;
    light.type = LightType::Point;
    light.range = 8.0f;
    light.castShadows = false;
    NodeId l = addLight(f.scene, light, {0.0f, 1.0f, 0.0f}, {0, -1, 0});
    VolumeRun without = renderWithVolumes(f, false), with = renderWithVolumes(f, true);
    EXPECT_EQ(with.volumes, 1);
    EXPECT_LE(maxChannelDifference(with.image, without.image), 1);
    EXPECT_EQ(with.samples, without.samples);
    Light& spot = *f.scene.node(l).light;  // a wide spot above the camera, pointing down
    spot.type = LightType::Spot;
    spot.outerConeAngle = 0.9f;
    f.scene.node(l).local.translation = {0.0f, 7.0f, 0.0f};
    without = renderWithVolumes(f, false), with = renderWithVolumes(f, true);
    EXPECT_LE(maxChannelDifference(with.image, without.image), 1);
    EXPECT_EQ(with.samples, without.samples);
}

TEST(RenderPasses, OpaqueFrontToBackThenTransparentBackToFront) {
    gpu();
    AssetCache assets;
    Scene scene;
    auto opaque = std::make_shared<Material>();
    opaque->effect = assets.builtinEffect("Default");
    auto glass = std::make_shared<Material>();
    glass->effect = assets.builtinEffect("DefaultTransparent");
    NodeId camera = addTopCamera(scene, kHalf);  // at y = 5 looking down
    NodeId low = addMeshNode(scene, "Low", floorMesh(1), opaque, {0, 0, 0});
    NodeId high = addMeshNode(scene, "High", floorMesh(1), opaque, {0, 2, 0});
    NodeId glassLow = addMeshNode(scene, "GlassLow", floorMesh(1), glass, {0, 1, 0});
    NodeId glassHigh = addMeshNode(scene, "GlassHigh", floorMesh(1), glass, {0, 3, 0});
    Renderer renderer(assets);
    renderer.recordDraws = true;
    RenderTarget target(32, 32);
    renderer.render(scene, sceneCameraView(scene, camera, 1.0f), target);
    std::vector<NodeId> order;
    for (const DrawRecord& d : renderer.draws()) order.push_back(d.node);
    EXPECT_EQ(order, (std::vector<NodeId>{high, low, glassLow, glassHigh}));
}

// [SECTION] Where the vertex stage puts the vertices (the shader graph previews' framing)
TEST(RenderVertices, DrawnVerticesAreWhereTheVertexStageMovesThem) {
    gpu();
    AssetCache assets;
    auto swell = std::make_shared<Material>();
    const std::string swellText = R"(Shader "Test/Swell" {
    Properties { _Swell ("Swell", Float) = 2.0 }
    SubShader {
        Pass {
            Tags { "LightMode" = "Base" }
            GLSLPROGRAM
            #include "Loom.glsl"
            uniform float _Swell;
            #ifdef VERTEX
            void main() {
                vec3 p = loom_Position * vec3(_Swell, 1.0, 1.0) + vec3(0.0, 0.5, 0.0);
                gl_Position = loom_worldToClip(loom_objectToWorld(p));
            }
            #endif
            #ifdef FRAGMENT
            out vec4 fragColor;
            void main() { fragColor = vec4(1.0); }
            #endif
            ENDGLSL
        }
    }
})";
    swell->effect = assets.generatedEffect("swell.shader", swellText);
    std::shared_ptr<Mesh> sphere = makeSphere(1.0f, 8, 12);
    Renderer renderer(assets);
    glm::mat4 world = glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 0.0f, 10.0f));
    auto boundsOf = [](const std::vector<glm::vec3>& points) {
        Bounds b{glm::vec3(1e30f), glm::vec3(-1e30f)};
        for (const glm::vec3& p : points) b.min = glm::min(b.min, p), b.max = glm::max(b.max, p);
        return b;
    };
    std::vector<glm::vec3> drawn = renderer.drawnVertices(*sphere, *swell, world);
    ASSERT_EQ(drawn.size(), sphere->vertices.size());
    Bounds b = boundsOf(drawn);
    EXPECT_NEAR(b.min.x, -2.0f, 1e-4f);  // the default _Swell
    EXPECT_NEAR(b.max.x, 2.0f, 1e-4f);
    EXPECT_NEAR(b.min.y, -0.5f, 1e-4f);
    EXPECT_NEAR(b.max.y, 1.5f, 1e-4f);
    EXPECT_NEAR(b.min.z, 9.0f, 1e-4f);  // and the object's transform
    EXPECT_NEAR(b.max.z, 11.0f, 1e-4f);
    // The material's own value, as it draws with it; the vertex stage is the same, so its
    // program is not linked again.
    EXPECT_EQ(renderer.positionFeedbackLinks(), 1);
    swell->setFloat("_Swell", 4.0f);
    EXPECT_NEAR(boundsOf(renderer.drawnVertices(*sphere, *swell, world)).max.x, 4.0f, 1e-4f);
    EXPECT_EQ(renderer.positionFeedbackLinks(), 1);
    // Another effect whose vertex stage is the same (only its fragment side differs, as after a
    // graph edit of the colour): still no link.
    auto tinted = std::make_shared<Material>();
    std::string text = swellText;
    text.replace(text.find("fragColor = vec4(1.0);"), 22, "fragColor = vec4(0.5, 0.2, 0.1, 1.0);");
    tinted->effect = assets.generatedEffect("tinted.shader", text);
    EXPECT_NEAR(boundsOf(renderer.drawnVertices(*sphere, *tinted, world)).max.x, 2.0f, 1e-4f)
        << "its own _Swell (the default), not the other material's";
    EXPECT_EQ(renderer.positionFeedbackLinks(), 1);
    // A vertex stage that does not move the mesh gives its own vertices back, moved by world.
    auto plain = std::make_shared<Material>();
    plain->effect = assets.builtinEffect("Default");
    Bounds still = boundsOf(renderer.drawnVertices(*sphere, *plain, world));
    EXPECT_NEAR(still.max.x, 1.0f, 1e-4f);
    EXPECT_NEAR(still.max.z, 11.0f, 1e-4f);
    EXPECT_EQ(renderer.positionFeedbackLinks(), 2) << "another vertex stage";
    EXPECT_TRUE(renderer.problems().empty());
}

}  // namespace
}  // namespace loom
