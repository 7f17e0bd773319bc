// The build worker: a graph -> effect text -> every variant validated with glslang (the build
// the scene waits for) -> every variant optimized and counted (the cost color and the variant
// list, which may come later). Takes graph copies; gives GraphBuild and GraphCounts values.
#include "graph_compiler.h"

#include <algorithm>
#include <chrono>
#include <set>
#include <sstream>

#include "plugin/graph_materials.h"

namespace loom::plugin {

namespace {

double millisecondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
        .count();
}

// Green / yellow / red by what the shader costs per pixel and between the stages (thesis §5.1).
GraphView::Cost costOf(int fragmentInstructions, int interpolatorSlots) {
    if (fragmentInstructions <= 256 && interpolatorSlots <= 8) return GraphView::Cost::Low;
    if (fragmentInstructions <= 512 && interpolatorSlots <= 12) return GraphView::Cost::Medium;
    return GraphView::Cost::High;
}

std::string joined(const std::vector<std::string>& words) {
    std::string out;
    for (const auto& w : words) out += (out.empty() ? "" : " ") + w;
    return out.empty() ? "-" : out;
}

std::optional<Effect> parseBuilt(const sg::CompiledEffect& compiled, const std::string& key,
                                 std::vector<Diagnostic>& problems) {
    std::optional<Effect> effect =
        parseEffect(compiled.text, key, defaultIncludeResolver(), problems);
    if (effect && effect->subShaders.empty()) effect.reset();
    return effect;
}

// Every variant's stages, from the compiler that compiled them all: their problems.
void addStageProblems(VariantCompiler& compiler, const Effect& effect,
                      std::vector<Diagnostic>& problems) {
    const auto& passes = effect.subShaders.front().passes;
    for (size_t p = 0; p < passes.size(); ++p) {
        PassVariants variants(passes[p]);
        for (VariantKey k = 0; k < variants.count(); ++k) {
            CompiledVariant v = compiler.compile(effect, p, variants, k);
            for (const auto* stage : {v.vertex.get(), v.fragment.get()})
                problems.insert(problems.end(), stage->problems.begin(), stage->problems.end());
        }
    }
}

// The parser's and glslang's errors and warnings, each once, said on their nodes.
void addNodeProblems(GraphBuild& build, const std::vector<Diagnostic>& problems) {
    std::set<std::string> seen;
    for (const Diagnostic& d : problems) {
        if (!seen.insert(d.format()).second) continue;
        if (d.severity == Severity::Error || d.severity == Severity::Warning)
            build.problems.push_back(nodeDiagnostic(d, build.effect, build.graph));
    }
}

}  // namespace

ValidatedEffect validateEffect(const sg::CompiledEffect& effect, const std::string& key,
                               unsigned threads) {
    ValidatedEffect out;
    std::optional<Effect> parsed = parseBuilt(effect, key, out.problems);
    auto glslang = std::chrono::steady_clock::now();
    if (parsed) {
        auto shared = std::make_shared<const Effect>(std::move(*parsed));
        auto compiler = std::make_shared<VariantCompiler>(false);
        compiler->compileAll(*shared, threads);
        addStageProblems(*compiler, *shared, out.problems);
        out.compiled = std::move(compiler);
        out.parsed = std::move(shared);
    }
    out.glslangMs = millisecondsSince(glslang);
    return out;
}

// [SECTION] The worker thread
GraphCompiler::GraphCompiler() : mThread([this] { run(); }) {}

GraphCompiler::~GraphCompiler() {
    {
        std::lock_guard<std::mutex> lock(mMutex);
        mStop = true;
    }
    mWake.notify_all();
    mThread.join();
}

void GraphCompiler::request(std::uint64_t generation, std::uint64_t revision,
                            const sg::Graph& graph, const sg::NodeLibrary& library,
                            std::string name) {
    {
        std::lock_guard<std::mutex> lock(mMutex);
        mJob = Job{generation, revision, graph, &library, std::move(name)};
    }
    mWake.notify_one();
}

std::optional<GraphBuild> GraphCompiler::take() {
    std::lock_guard<std::mutex> lock(mMutex);
    std::optional<GraphBuild> done = std::move(mDone);
    mDone.reset();
    return done;
}

std::optional<GraphCounts> GraphCompiler::takeCounts() {
    std::lock_guard<std::mutex> lock(mMutex);
    std::optional<GraphCounts> counted = std::move(mCounted);
    mCounted.reset();
    return counted;
}

bool GraphCompiler::busy() const {
    std::lock_guard<std::mutex> lock(mMutex);
    return mWorking || mJob.has_value();
}

void GraphCompiler::run() {
    for (;;) {
        Job job;
        {
            std::unique_lock<std::mutex> lock(mMutex);
            mWake.wait(lock, [&] { return mStop || mJob.has_value(); });
            if (mStop) return;
            job = std::move(*mJob);
            mJob.reset();
            mWorking = true;
        }
        GraphBuild build = validate(job.revision, job.graph, *job.library, job.name);
        build.generation = job.generation;
        bool countIt = build.ok();
        GraphBuild kept = countIt ? build : GraphBuild{};
        {
            std::lock_guard<std::mutex> lock(mMutex);
            if (!mDone || mDone->generation < build.generation ||
                (mDone->generation == build.generation && mDone->revision < build.revision)) {
                mDone = std::move(build);
            }
            // A newer edit waiting goes first: its counts are the ones that will be shown.
            countIt = countIt && !mJob && !mStop;
            if (!countIt) mWorking = false;
        }
        if (!countIt) continue;
        std::optional<GraphCounts> counts = count(kept, [this] {
            std::lock_guard<std::mutex> lock(mMutex);
            return mJob.has_value() || mStop;
        });
        std::lock_guard<std::mutex> lock(mMutex);
        if (counts) mCounted = std::move(*counts);
        mWorking = false;
    }
}

// [SECTION] The work, on any thread
void GraphCompiler::apply(GraphBuild& build, const GraphCounts& counts) {
    build.cost = counts.cost;
    build.variants = counts.variants;
    build.maxFragmentInstructions = counts.maxFragmentInstructions;
    build.maxInterpolatorSlots = counts.maxInterpolatorSlots;
    build.counted = true;
}

GraphBuild GraphCompiler::build(std::uint64_t revision, const sg::Graph& graph,
                                const sg::NodeLibrary& library, const std::string& name) {
    GraphBuild build = validate(revision, graph, library, name);
    if (build.ok()) apply(build, *count(build));
    return build;
}

GraphBuild GraphCompiler::validate(std::uint64_t revision, const sg::Graph& graph,
                                   const sg::NodeLibrary& library, const std::string& name) {
    auto start = std::chrono::steady_clock::now();
    GraphBuild build;
    build.revision = revision;
    build.graph = graph;
    sg::CompilerOptions options;
    options.name = name;
    build.effect = sg::compileGraph(graph, library, options);
    build.problems = build.effect.diagnostics;
    if (build.effect.ok()) {
        ValidatedEffect validated = validateEffect(build.effect, name + ".mat#graph");
        build.compiled = std::move(validated.compiled);
        build.parsed = std::move(validated.parsed);
        build.glslangMs = validated.glslangMs;
        addNodeProblems(build, validated.problems);
    }
    build.compileMs = millisecondsSince(start);
    return build;
}

std::optional<GraphCounts> GraphCompiler::count(const GraphBuild& build,
                                                const std::function<bool()>& stop) {
    GraphCounts counts;
    counts.generation = build.generation;
    counts.revision = build.revision;
    std::vector<Diagnostic> problems;
    std::optional<Effect> effect = parseBuilt(build.effect, "counted.mat#graph", problems);
    if (!effect) return counts;
    // One variant after another (not compileAll's threads), so that a newer edit waiting
    // stops it between two: its own counts are the ones that will be shown.
    VariantCompiler compiler(true);
    std::ostringstream list;
    const auto& passes = effect->subShaders.front().passes;
    for (size_t p = 0; p < passes.size(); ++p) {
        PassVariants variants(passes[p]);
        for (VariantKey k = 0; k < variants.count(); ++k) {
            if (stop && stop()) return std::nullopt;
            CompiledVariant v = compiler.compile(*effect, p, variants, k);
            counts.maxFragmentInstructions =
                std::max(counts.maxFragmentInstructions, v.fragment->instructions);
            counts.maxInterpolatorSlots =
                std::max(counts.maxInterpolatorSlots, v.vertex->interpolatorSlots);
            list << lightModeName(passes[p].lightMode) << "  " << joined(variants.keywords(k))
                 << ": " << v.vertex->instructions << " vertex / " << v.fragment->instructions
                 << " fragment instructions, " << v.vertex->interpolatorSlots << " slots\n";
        }
    }
    counts.variants = list.str();
    counts.cost = costOf(counts.maxFragmentInstructions, counts.maxInterpolatorSlots);
    return counts;
}

}  // namespace loom::plugin
