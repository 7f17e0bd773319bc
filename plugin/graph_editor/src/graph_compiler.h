#pragma once
// The build worker (private to the plugin; tests reach it through plugin/graph_editor/src): it
// takes a copy of a graph and gives back a validated build — the graph compiled to effect text
// (sg::compileGraph), the text parsed and every variant validated with glslang — and then,
// off the critical path, the instruction counts of every variant (spirv-opt -O). The newest
// request wins: an older one not yet started is dropped, and counting gives way to a newer
// edit. Nothing here touches GL or the asset cache: the frame thread hands the build to the
// asset cache (graph_plugin.cpp), and the renderer links the GL programs when it draws.
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <engine/variants.h>
#include <shadergraph/compiler.h>

#include "plugin/graph_editor.h"

namespace loom::plugin {

// An effect's text parsed and every variant of it validated with glslang: the stages the
// renderer takes over (AssetCache::generatedEffect), and what the parser and glslang said.
struct ValidatedEffect {
    std::shared_ptr<VariantCompiler> compiled;  // none when the text did not parse
    std::shared_ptr<const Effect> parsed;
    std::vector<Diagnostic> problems;  // the parser's, then glslang's
    double glslangMs = 0.0;
};
// `key` names the effect as the asset cache will (its problems' file); `threads` as
// VariantCompiler::compileAll (0: all cores).
ValidatedEffect validateEffect(const sg::CompiledEffect& effect, const std::string& key,
                               unsigned threads = 0);

// What one compile of a graph gave.
struct GraphBuild {
    std::uint64_t generation = 0;  // which opened graph it is of (a new one each open)
    std::uint64_t revision = 0;
    sg::Graph graph;            // what was compiled (node titles for its diagnostics)
    sg::CompiledEffect effect;  // the text and the source map
    sg::Diagnostics problems;   // graph problems and glslang's, on their nodes
    GraphView::Cost cost = GraphView::Cost::Unknown;
    std::string variants;  // "pass keywords: vertex / fragment instructions, slots" lines
    int maxFragmentInstructions = 0, maxInterpolatorSlots = 0;
    double compileMs = 0.0, glslangMs = 0.0;  // until validated; its glslang part
    bool counted = false;                     // cost, variants and the counts are filled in
    // The validated stages and the parse they were compiled for, handed to the renderer.
    std::shared_ptr<VariantCompiler> compiled;
    std::shared_ptr<const Effect> parsed;
    bool ok() const { return !sg::hasErrors(problems); }
};

// The instruction counts of a validated build, which come after it (spirv-opt -O of every
// variant takes longer than validating them, and the scene need not wait for it).
struct GraphCounts {
    std::uint64_t generation = 0, revision = 0;
    GraphView::Cost cost = GraphView::Cost::Unknown;
    std::string variants;
    int maxFragmentInstructions = 0, maxInterpolatorSlots = 0;
};

// Compiles graphs on a worker thread; the newest request wins (older ones not yet started
// are dropped).
class GraphCompiler {
public:
    GraphCompiler();
    ~GraphCompiler();
    GraphCompiler(const GraphCompiler&) = delete;
    GraphCompiler& operator=(const GraphCompiler&) = delete;

    void request(std::uint64_t generation, std::uint64_t revision, const sg::Graph& graph,
                 const sg::NodeLibrary& library, std::string name);
    // The newest validated build not taken yet, and then its counts.
    std::optional<GraphBuild> take();
    std::optional<GraphCounts> takeCounts();
    bool busy() const;

    // The same work on the calling thread (tests, `loom compile`-like tools): validated and
    // counted.
    static GraphBuild build(std::uint64_t revision, const sg::Graph& graph,
                            const sg::NodeLibrary& library, const std::string& name);
    // The two halves: the graph compiled and every variant validated with glslang; then
    // every variant optimized and counted (nothing for a build with errors).
    static GraphBuild validate(std::uint64_t revision, const sg::Graph& graph,
                               const sg::NodeLibrary& library, const std::string& name);
    // `stop`, asked between variants, gives up (nullopt) when it says so.
    static std::optional<GraphCounts> count(const GraphBuild& build,
                                            const std::function<bool()>& stop = {});
    static void apply(GraphBuild& build, const GraphCounts& counts);

private:
    struct Job {
        std::uint64_t generation;
        std::uint64_t revision;
        sg::Graph graph;
        const sg::NodeLibrary* library;
        std::string name;
    };
    void run();
    mutable std::mutex mMutex;
    std::condition_variable mWake;
    std::optional<Job> mJob;
    std::optional<GraphBuild> mDone;
    std::optional<GraphCounts> mCounted;
    bool mWorking = false, mStop = false;
    std::thread mThread;
};

}  // namespace loom::plugin
