// Thousands of random edit sequences. After every step: the model's invariants hold, the
// graph breaks no rule, resolution is stable, a refused edit changed nothing, and the edit's
// inverse gives back the identical document (and the inverse's inverse redoes it).
//
// LOOM_SG_RANDOM_SEQUENCES=N runs N sequences (default 4000 in optimised builds, about 3 s;
// 300 in debug builds, which run under the sanitizers); LOOM_SG_RANDOM_SEED=S picks the seed
// (default 4), which failures print.
#include <gtest/gtest.h>

#include <cstdlib>
#include <random>

#include "sg_test_util.h"
#include "shadergraph/material_file.h"

using namespace loom::sg;
using loom::sg::test::Editor;
using loom::test::describe;

namespace {

int envInt(const char* name, int fallback) {
    const char* text = std::getenv(name);
    return text ? std::atoi(text) : fallback;
}

struct Random {
    std::mt19937 rng;
    int below(int n) { return n <= 0 ? 0 : std::uniform_int_distribution<int>(0, n - 1)(rng); }
    bool chance(int percent) { return below(100) < percent; }
    template <typename T>
    const T& pick(const std::vector<T>& items) {
        return items[static_cast<size_t>(below(static_cast<int>(items.size())))];
    }
};

// Where wires can go in one scope.
struct Scope {
    NodeId id = kNoNode;
    std::vector<SlotRef> sources, targets, inputs, published;
    std::vector<NodeId> nodes, groups;
};

std::vector<Scope> scopes(const Graph& graph) {
    std::vector<Scope> all;
    std::vector<std::pair<NodeId, const std::vector<Node>*>> pending = {{kNoNode, &graph.nodes}};
    while (!pending.empty()) {
        auto [id, siblings] = pending.back();
        pending.pop_back();
        Scope scope;
        scope.id = id;
        if (const Node* owner = findNode(graph, id)) {
            for (const auto& slot : owner->inputs) scope.sources.push_back({id, slot.name});
            for (const auto& slot : owner->outputs) scope.targets.push_back({id, slot.name});
        }
        for (const auto& node : *siblings) {
            scope.nodes.push_back(node.id);
            if (node.isGroup()) {
                scope.groups.push_back(node.id);
                pending.push_back({node.id, &node.children});
            }
            for (const auto& slot : node.outputs) {
                scope.sources.push_back({node.id, slot.name});
                if (slot.published) scope.published.push_back({node.id, slot.name});
            }
            for (const auto& slot : node.inputs) {
                scope.targets.push_back({node.id, slot.name});
                scope.inputs.push_back({node.id, slot.name});
                if (slot.published) scope.published.push_back({node.id, slot.name});
            }
        }
        all.push_back(std::move(scope));
    }
    return all;
}

Value randomValue(Random& r) {
    switch (r.below(7)) {
        case 0: return static_cast<double>(r.below(9)) / 4.0;
        case 1: return std::vector<double>{0.5, 0.25};
        case 2: return std::vector<double>{1.0, 0.5, 0.0};
        case 3: return std::vector<double>{1.0, 0.0, 0.0, 1.0};
        case 4: return std::string("../textures/stone.png");
        case 5: return 1e12;
        default: return Value{};
    }
}

Value randomSetting(Random& r, const SettingDefinition& setting) {
    if (!setting.options.empty()) return r.pick(setting.options);
    if (std::holds_alternative<bool>(setting.defaultValue)) return r.chance(50);
    static const std::vector<std::string> masks = {"x",   "xy",   "xyz", "zyx",
                                                   "rgb", "xxxx", "w",   "q"};
    static const std::vector<std::string> ports = {"In: vec3", "A: float, B: float",
                                                   "In: vec3, Scale: float = 2", "X: vec2", "bad"};
    static const std::vector<std::string> outs = {"Out: vec3", "Out: float", "M: mat3, Out: vec3"};
    if (setting.name == "Mask") return r.pick(masks);
    if (setting.name == "Inputs") return r.pick(ports);
    if (setting.name == "Outputs") return r.pick(outs);
    if (setting.name == "Code") return std::string("{Out} = vec3(1.0);");
    return std::string();
}

struct Generator {
    Random& r;
    const NodeLibrary& lib;
    std::vector<std::string> types;

    Operation next(const Document& doc) {
        std::vector<Scope> all = scopes(doc.graph);
        const Scope& scope = all[static_cast<size_t>(r.below(static_cast<int>(all.size())))];
        int kind = r.below(100);
        if (scope.nodes.empty() || kind < 22) return add(scope);
        if (kind < 52 && !scope.sources.empty() && !scope.targets.empty()) {
            return op::Connect{r.pick(scope.sources), r.pick(scope.targets), r.chance(5)};
        }
        if (kind < 58 && !scope.targets.empty()) return op::Disconnect{r.pick(scope.targets)};
        if (kind < 63) return op::RemoveNodes{{r.pick(scope.nodes)}};
        if (kind < 68 && !scope.inputs.empty()) {
            return op::SetValue{r.pick(scope.inputs), randomValue(r)};
        }
        if (kind < 75) return setting(doc, scope);
        if (kind < 80) return op::Group{{r.pick(scope.nodes), r.pick(scope.nodes)}, "G"};
        if (kind < 83 && !scope.groups.empty()) return op::Ungroup{r.pick(scope.groups)};
        if (kind < 89 && !scope.targets.empty()) {
            std::optional<Range> range;
            if (r.chance(30)) range = Range{0, 2};
            bool input = !scope.inputs.empty() && (scope.sources.empty() || r.chance(70));
            SlotRef slot = input                   ? r.pick(scope.inputs)
                           : scope.sources.empty() ? r.pick(scope.targets)
                                                   : r.pick(scope.sources);
            return op::Publish{slot, "P" + std::to_string(r.below(3)), range};
        }
        if (kind < 92 && !scope.published.empty()) return op::Unpublish{r.pick(scope.published)};
        if (kind < 94) {
            return op::SetLayout{r.pick(scope.nodes),
                                 {{double(r.below(500)), double(r.below(500))},
                                  WindowMode(r.below(3)),
                                  r.chance(50)}};
        }
        if (kind < 96) return op::Rename{r.pick(scope.nodes), "N" + std::to_string(r.below(10))};
        if (kind < 98) return op::SetStage{r.pick(scope.nodes), Stage(r.below(3))};  // groups too
        return op::Batch{{next(doc), next(doc)}};
    }

    Operation add(const Scope& scope) {
        return makeAddNode(lib, r.pick(types), scope.id,
                           {double(r.below(800)), double(r.below(600))});
    }

    Operation setting(const Document& doc, const Scope& scope) {
        const Node* node = findNode(doc.graph, r.pick(scope.nodes));
        const NodeDefinition* definition = node ? lib.find(node->type) : nullptr;
        if (!definition || definition->settings.empty()) {
            return op::Move{node ? node->id : 0, {1, 1}};
        }
        const SettingDefinition& s = r.pick(definition->settings);
        return op::SetSetting{node->id, s.name, randomSetting(r, s)};
    }
};

struct Checker {
    Editor& e;
    int seed;
    int sequence;
    int step = 0;

    std::string where() const {
        return "seed " + std::to_string(seed) + " sequence " + std::to_string(sequence) + " step " +
               std::to_string(step);
    }

    // False when something is wrong (reported), so the sequence stops.
    bool run(const Operation& operation) {
        Document before = e.doc;
        EditResult result = e.apply(operation);
        if (!result.applied) {
            if (e.doc == before) return true;
            ADD_FAILURE() << where() << ": refused " << describe(operation)
                          << " changed the document";
            return false;
        }
        Document after = e.doc;
        if (!invariantsHold(operation)) return false;
        EditResult undone = e.apply(result.inverse);
        if (!undone.applied || !(e.doc == before)) {
            ADD_FAILURE() << where() << ": undo of " << describe(operation)
                          << " gave another document\n"
                          << describe(undone.diagnostics) << "before:\n"
                          << test::dump(before) << "after undo:\n"
                          << test::dump(e.doc);
            return false;
        }
        EditResult redone = e.apply(undone.inverse);
        if (!redone.applied || !(e.doc == after)) {
            ADD_FAILURE() << where() << ": redo of " << describe(operation)
                          << " gave another document\n"
                          << describe(redone.diagnostics);
            return false;
        }
        return true;
    }

    // Saving then loading gives the same document, and saving that gives the same bytes.
    bool savesAndLoads() {
        std::string text = formatJson(graphToJson(e.doc));
        Diagnostics problems;
        Document loaded = graphFromJson(nlohmann::ordered_json::parse(text), e.lib, {}, problems);
        if (problems.empty() && loaded == e.doc && formatJson(graphToJson(loaded)) == text) {
            return true;
        }
        ADD_FAILURE() << where() << ": save and load changed the document\n"
                      << describe(problems) << "saved:\n"
                      << test::dump(e.doc) << "loaded:\n"
                      << test::dump(loaded);
        return false;
    }

    bool invariantsHold(const Operation& operation) {
        auto violations = invariantViolations(e.doc);
        Diagnostics problems = validateGraph(e.doc.graph);
        Graph resolved = e.doc.graph;
        resolveGraph(resolved);
        if (violations.empty() && problems.empty() && resolved == e.doc.graph) return true;
        std::string text;
        for (const auto& v : violations) text += v + "\n";
        ADD_FAILURE() << where() << ": after " << describe(operation) << "\n"
                      << text << describe(problems)
                      << (resolved == e.doc.graph ? "" : "resolution is not stable\n");
        return false;
    }
};

TEST(RandomEdits, EveryEditKeepsTheModelSoundAndUndoesExactly) {
    int seed = envInt("LOOM_SG_RANDOM_SEED", 4);
#ifdef NDEBUG
    int sequences = envInt("LOOM_SG_RANDOM_SEQUENCES", 4000);
#else
    int sequences = envInt("LOOM_SG_RANDOM_SEQUENCES", 300);
#endif
    Random random{std::mt19937(static_cast<unsigned>(seed))};
    Generator generator{random, test::library(), {}};
    for (const auto& definition : test::library().definitions()) {
        generator.types.push_back(definition.type);
    }
    int applied = 0, total = 0;
    for (int sequence = 0; sequence < sequences; ++sequence) {
        Editor e;
        Checker checker{e, seed, sequence};
        for (checker.step = 0; checker.step < 24; ++checker.step) {
            Operation operation = generator.next(e.doc);
            Document before = e.doc;
            ASSERT_TRUE(checker.run(operation));
            if (checker.step % 6 == 5) {
                ASSERT_TRUE(checker.savesAndLoads());
            }
            ++total;
            if (!(e.doc == before)) ++applied;
        }
    }
    // The generator must exercise the model, not only be refused.
    EXPECT_GT(applied, total / 3) << applied << " of " << total << " edits applied";
}

}  // namespace
