#pragma once
// Game code: behaviours attached to scene nodes, updated once per frame in play mode.
// A behaviour type is registered once by name; glTF nodes name theirs in
// `extras.behaviours` ([{"type": "Rotate", "axis": [0, 1, 0], "degreesPerSecond": 45}]).
//
//     struct Blink : loom::Behaviour {
//         void update(loom::Scene& scene, loom::NodeId self, float dt) override { ... }
//     };
//     loom::registerBehaviour("Blink", [](const nlohmann::json&) {
//         return std::make_unique<Blink>(); });
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "engine/diagnostics.h"
#include "engine/scene.h"

namespace loom {

class Behaviour {
public:
    virtual ~Behaviour() = default;
    virtual void start(Scene& /*scene*/, NodeId /*self*/) {}
    virtual void update(Scene& scene, NodeId self, float dt) = 0;
};

using BehaviourFactory = std::function<std::unique_ptr<Behaviour>(const nlohmann::json&)>;
void registerBehaviour(const std::string& type, BehaviourFactory factory);
std::vector<std::string> behaviourTypes();

// The behaviours of a scene, made from every node's BehaviourSpecs.
class BehaviourRunner {
public:
    // Unknown types are reported (and skipped) in `problems`.
    BehaviourRunner(Scene& scene, std::vector<Diagnostic>& problems);
    void attach(NodeId node, std::unique_ptr<Behaviour> behaviour);
    void update(float dt);
    float time() const { return mTime; }

private:
    Scene& mScene;
    std::vector<std::pair<NodeId, std::unique_ptr<Behaviour>>> mBehaviours;
    float mTime = 0.0f;
};

// Play mode (the editor's Play / Stop): runs the scene's behaviours; stop() puts every node
// back as it was at play() — transforms, lights, renderers — and the global keywords game
// code switched. Materials are shared assets, so
// edits made to them while playing stay (as in Unity).
class PlayMode {
public:
    explicit PlayMode(Scene& scene) : mScene(scene) {}
    bool playing() const { return mRunner != nullptr; }
    void play(std::vector<Diagnostic>& problems);  // no-op when playing
    void stop();                                   // no-op when stopped
    void update(float dt);
    float time() const { return mRunner ? mRunner->time() : 0.0f; }

private:
    Scene& mScene;
    std::vector<Node> mBefore;
    KeywordSwitches mKeywordsBefore;  // global keywords, put back at stop()
    std::unique_ptr<BehaviourRunner> mRunner;
};

}  // namespace loom
