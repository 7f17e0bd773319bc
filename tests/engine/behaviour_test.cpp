// Game code: behaviours from glTF extras, updated per frame; and a real window (under the
// Xvfb that tools/test.sh starts) showing the same renderer.
#include <engine/behaviour.h>
#include <gtest/gtest.h>

#include <glm/gtc/quaternion.hpp>

#include <cmath>
#include <cstdlib>

#include "render_support.h"

namespace loom {
namespace {

using namespace loom::test;

TEST(Behaviours, RotateSpinsItsNodeAtTheGivenRate) {
    Scene scene;
    Node spinner;
    spinner.name = "Spinner";
    spinner.behaviours.push_back({"Rotate", {{"axis", {0, 1, 0}}, {"degreesPerSecond", 90}}});
    NodeId id = scene.add(spinner);
    std::vector<Diagnostic> problems;
    BehaviourRunner runner(scene, problems);
    EXPECT_TRUE(problems.empty());
    for (int i = 0; i < 10; ++i) runner.update(0.1f);  // one second
    glm::vec3 x = scene.node(id).local.rotation * glm::vec3(1, 0, 0);
    EXPECT_NEAR(x.x, 0.0f, 1e-4f);
    EXPECT_NEAR(x.z, -1.0f, 1e-4f);  // +X turned 90 degrees about +Y
    EXPECT_NEAR(runner.time(), 1.0f, 1e-5f);
}

TEST(Behaviours, UnknownTypeIsReportedAndSkipped) {
    Scene scene;
    Node node;
    node.name = "Lamp";
    node.behaviours.push_back({"Flicker9000", nlohmann::json::object()});
    scene.add(node);
    std::vector<Diagnostic> problems;
    BehaviourRunner runner(scene, problems);
    ASSERT_EQ(problems.size(), 1u);
    EXPECT_EQ(problems[0].severity, Severity::Warning);
    EXPECT_NE(problems[0].message.find("Flicker9000"), std::string::npos);
    runner.update(0.1f);
}

// Parameters from a stranger's scene: values of other types, a zero axis. Play runs with the
// defaults instead of throwing (nlohmann's type_error) or spinning about a NaN axis.
TEST(Behaviours, ParametersOfTheWrongTypeFallBackToTheirDefaults) {
    Scene scene;
    Node spinner, toggler;
    spinner.name = "Spinner";
    spinner.behaviours.push_back({"Rotate", {{"axis", {0, 0, 0}}, {"degreesPerSecond", "fast"}}});
    toggler.name = "Toggler";
    toggler.behaviours.push_back({"ToggleKeyword", {{"keyword", 5}, {"period", {1}}}});
    NodeId id = scene.add(spinner);
    scene.add(toggler);
    std::vector<Diagnostic> problems;
    BehaviourRunner runner(scene, problems);
    EXPECT_TRUE(problems.empty());
    for (int i = 0; i < 20; ++i) runner.update(0.1f);  // two seconds at 45 degrees a second
    glm::quat r = scene.node(id).local.rotation;
    EXPECT_TRUE(std::isfinite(r.w) && std::isfinite(r.y));
    EXPECT_NEAR(glm::degrees(glm::angle(r)), 90.0f, 1e-2f);  // about the default axis, +Y
    EXPECT_NEAR(glm::axis(r).y, 1.0f, 1e-4f);
}

struct Counter : Behaviour {
    int* updates;
    explicit Counter(int* u) : updates(u) {}
    void update(Scene& scene, NodeId self, float) override {
        ++*updates;
        scene.node(self).local.translation.y += 1.0f;
    }
};

TEST(Behaviours, GameCodeRegistersItsOwnTypes) {
    static int updates = 0;
    registerBehaviour("Counter",
                      [](const nlohmann::json&) { return std::make_unique<Counter>(&updates); });
    Scene scene;
    Node node;
    node.behaviours.push_back({"Counter", {}});
    NodeId id = scene.add(node);
    std::vector<Diagnostic> problems;
    BehaviourRunner runner(scene, problems);
    runner.update(0.016f);
    runner.update(0.016f);
    EXPECT_EQ(updates, 2);
    EXPECT_FLOAT_EQ(scene.node(id).local.translation.y, 2.0f);
}

TEST(Window, TheDemoSceneDrawsInARealWindow) {
    if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no X display (tools/test.sh starts Xvfb)";
    std::string error;
    auto window = GpuContext::createWindow(320, 180, "Loom test", error);
    ASSERT_TRUE(window) << error;
    AssetCache assets;
    std::vector<Diagnostic> problems;
    auto scene = loadGltfScene(sourcePath("content/scenes/lights.gltf"), assets, problems);
    ASSERT_TRUE(scene);
    Renderer renderer(assets);
    RenderTarget target;
    int w = 0, h = 0;
    window->framebufferSize(w, h);
    ASSERT_GT(w, 0);
    target.resize(w, h);
    renderer.render(*scene, sceneCameraView(*scene, scene->firstCamera(), float(w) / h), target);
    Image image = target.readPixels();
    window->swapBuffers();
    // The floor is lit: the image's center is far from black.
    glm::u8vec4 center = pixel(image, w / 2, h * 3 / 4);
    EXPECT_GT(int(center.r) + center.g + center.b, 60);
    EXPECT_TRUE(renderer.problems().empty());
}

}  // namespace
}  // namespace loom

namespace loom {
namespace {

TEST(PlayModeTest, StopRestoresEveryNodeButKeepsMaterialEdits) {
    Scene scene;
    Node spinner;
    spinner.name = "Spinner";
    spinner.local.translation = {1, 2, 3};
    spinner.behaviours.push_back({"Rotate", {{"degreesPerSecond", 90}}});
    auto material = std::make_shared<Material>();
    spinner.renderers.push_back({nullptr, material});
    NodeId id = scene.add(spinner);
    Node lamp;
    lamp.name = "Lamp";
    lamp.light = Light{};
    NodeId lampId = scene.add(lamp);
    Scene before = scene;

    PlayMode play(scene);
    std::vector<Diagnostic> problems;
    play.play(problems);
    EXPECT_TRUE(play.playing());
    play.update(0.5f);
    EXPECT_GT(std::abs(glm::angle(scene.node(id).local.rotation)), 0.5f);
    // Game code and the designer change things while playing.
    scene.node(lampId).light->castShadows = false;
    scene.node(id).local.translation.x = 40.0f;
    material->setKeyword("SHADOW", false);
    play.stop();
    EXPECT_FALSE(play.playing());
    EXPECT_EQ(scene.node(id).local.rotation, before.node(id).local.rotation);
    EXPECT_EQ(scene.node(id).local.translation, before.node(id).local.translation);
    EXPECT_TRUE(scene.node(lampId).light->castShadows);
    EXPECT_EQ(material->keywords.at("SHADOW"), false);  // the material asset's edit stays
    EXPECT_EQ(play.time(), 0.0f);
}

}  // namespace
}  // namespace loom
