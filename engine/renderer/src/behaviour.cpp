#include "engine/behaviour.h"

#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>
#include <map>

#include "engine/variants.h"

namespace loom {

// [SECTION] Built-in behaviours
namespace {

glm::vec3 vec3Param(const nlohmann::json& p, const char* name, glm::vec3 fallback) {
    auto it = p.find(name);
    if (it == p.end() || !it->is_array() || it->size() != 3) return fallback;
    for (const auto& v : *it)
        if (!v.is_number()) return fallback;
    return {(*it)[0].get<float>(), (*it)[1].get<float>(), (*it)[2].get<float>()};
}

float floatParam(const nlohmann::json& p, const char* name, float fallback) {
    auto it = p.find(name);
    return it != p.end() && it->is_number() ? it->get<float>() : fallback;
}

// Parameters come from a stranger's scene: a value of another type is the default, never an
// exception in the middle of Play.
std::string stringParam(const nlohmann::json& p, const char* name, const std::string& fallback) {
    auto it = p.find(name);
    return it != p.end() && it->is_string() ? it->get<std::string>() : fallback;
}

glm::vec3 directionParam(const nlohmann::json& p, const char* name, glm::vec3 fallback) {
    glm::vec3 v = vec3Param(p, name, fallback);
    float length = glm::length(v);
    return std::isfinite(length) && length > 1e-6f ? v / length : fallback;
}

// Spins its node about a local axis.
struct Rotate : Behaviour {
    glm::vec3 axis;
    float degreesPerSecond;
    explicit Rotate(const nlohmann::json& p)
        : axis(directionParam(p, "axis", {0, 1, 0})),
          degreesPerSecond(floatParam(p, "degreesPerSecond", 45.0f)) {}
    void update(Scene& scene, NodeId self, float dt) override {
        Transform& t = scene.node(self).local;
        t.rotation =
            glm::normalize(t.rotation * glm::angleAxis(glm::radians(degreesPerSecond * dt), axis));
    }
};

// Switches a global keyword (SHADOW by default) every `period` seconds: game code that
// play-tests the lighting with and without it. Play mode puts the keyword back at Stop.
struct ToggleKeyword : Behaviour {
    std::string keyword;
    float period;
    float elapsed = 0.0f;
    explicit ToggleKeyword(const nlohmann::json& p)
        : keyword(stringParam(p, "keyword", "SHADOW")),
          period(std::max(floatParam(p, "period", 1.0f), 0.01f)) {}
    void update(Scene&, NodeId, float dt) override {
        elapsed += dt;
        while (elapsed >= period) {
            elapsed -= period;
            auto it = globalKeywords().find(keyword);
            bool on =
                it == globalKeywords().end() || it->second;  // unset: the engine's default, on
            setGlobalKeyword(keyword, !on);
        }
    }
};

// Varies a light's intensity like a flame: a sum of two sines, `amount` of the intensity.
struct Flicker : Behaviour {
    float amount, speed, time = 0.0f, base = -1.0f;
    explicit Flicker(const nlohmann::json& p)
        : amount(floatParam(p, "amount", 0.3f)), speed(floatParam(p, "speed", 8.0f)) {}
    void update(Scene& scene, NodeId self, float dt) override {
        auto& light = scene.node(self).light;
        if (!light) return;
        if (base < 0.0f) base = light->intensity;
        time += dt;
        float wave = 0.6f * std::sin(time * speed) + 0.4f * std::sin(time * speed * 2.7f + 1.3f);
        light->intensity = base * (1.0f + amount * wave);
    }
};

std::map<std::string, BehaviourFactory>& registry() {
    static std::map<std::string, BehaviourFactory> types = {
        {"Rotate", [](const nlohmann::json& p) { return std::make_unique<Rotate>(p); }},
        {"ToggleKeyword",
         [](const nlohmann::json& p) { return std::make_unique<ToggleKeyword>(p); }},
        {"Flicker", [](const nlohmann::json& p) { return std::make_unique<Flicker>(p); }},
    };
    return types;
}

}  // namespace

void registerBehaviour(const std::string& type, BehaviourFactory factory) {
    registry()[type] = std::move(factory);
}

std::vector<std::string> behaviourTypes() {
    std::vector<std::string> names;
    for (const auto& [name, factory] : registry()) names.push_back(name);
    return names;
}

// [SECTION] Runner
BehaviourRunner::BehaviourRunner(Scene& scene, std::vector<Diagnostic>& problems) : mScene(scene) {
    for (NodeId id = 0; id < scene.nodes.size(); ++id)
        for (const BehaviourSpec& spec : scene.node(id).behaviours) {
            auto it = registry().find(spec.type);
            if (it == registry().end()) {
                problems.push_back(makeDiagnostic(
                    DiagnosticCode::GltfBadExtras, Severity::Warning, scene.path, "", 0, 0,
                    "node '" + scene.node(id).name + "': unknown behaviour type '" + spec.type +
                        "'"));
                continue;
            }
            attach(id, it->second(spec.parameters));
        }
}

void BehaviourRunner::attach(NodeId node, std::unique_ptr<Behaviour> behaviour) {
    behaviour->start(mScene, node);
    mBehaviours.emplace_back(node, std::move(behaviour));
}

void BehaviourRunner::update(float dt) {
    mTime += dt;
    for (auto& [node, behaviour] : mBehaviours) behaviour->update(mScene, node, dt);
}

// [SECTION] Play mode
void PlayMode::play(std::vector<Diagnostic>& problems) {
    if (mRunner) return;
    mBefore = mScene.nodes;
    mKeywordsBefore = globalKeywords();
    mRunner = std::make_unique<BehaviourRunner>(mScene, problems);
}

void PlayMode::stop() {
    if (!mRunner) return;
    mRunner.reset();
    mScene.nodes = mBefore;
    // Game code may have switched global keywords: they go back too.
    KeywordSwitches now = globalKeywords();
    for (const auto& [keyword, on] : now) clearGlobalKeyword(keyword);
    for (const auto& [keyword, on] : mKeywordsBefore) setGlobalKeyword(keyword, on);
}

void PlayMode::update(float dt) {
    if (mRunner) mRunner->update(dt);
}

}  // namespace loom
