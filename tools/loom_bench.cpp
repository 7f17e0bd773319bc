#include <engine/variants.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <thread>

#include "commands.h"

namespace loom::tools {

namespace {

struct VariantBench {
    std::string file;
    bool json = false;
    bool noDedup = false;
    int repeat = 5;
    unsigned threads = 0;
};

// Validates every variant to SPIR-V with a fresh compiler `repeat` times (after one warm-up
// run that pays glslang's one-time start-up) and reports the median.
int benchVariants(const VariantBench& o) {
    std::vector<Diagnostic> problems;
    std::optional<Effect> effect = loadEffectFile(o.file, problems);
    if (printProblems(problems) || !effect) return 1;
    std::vector<CompileStats> runs;
    for (int i = 0; i <= o.repeat; ++i) {
        VariantCompiler compiler(false);
        CompileStats stats = compiler.compileAll(*effect, o.threads, !o.noDedup);
        if (i > 0) runs.push_back(stats);
    }
    std::sort(runs.begin(), runs.end(),
              [](const CompileStats& a, const CompileStats& b) { return a.seconds < b.seconds; });
    const CompileStats& median = runs[runs.size() / 2];
    unsigned threads = o.threads ? o.threads : std::max(1u, std::thread::hardware_concurrency());
    if (o.json) {
        nlohmann::json out = {{"file", o.file},
                              {"variants", median.variants},
                              {"stage_compiles", median.stageCompiles},
                              {"seconds", median.seconds},
                              {"seconds_min", runs.front().seconds},
                              {"seconds_max", runs.back().seconds},
                              {"runs", runs.size()},
                              {"threads", threads},
                              {"deduplicated", !o.noDedup}};
        std::cout << out.dump() << '\n';
    } else {
        std::printf("%s: %llu variants validated to SPIR-V with %llu stage compiles on %u "
                    "threads: median %.3f s (min %.3f, max %.3f, %zu runs)\n",
                    o.file.c_str(), (unsigned long long)median.variants,
                    (unsigned long long)median.stageCompiles, threads, median.seconds,
                    runs.front().seconds, runs.back().seconds, runs.size());
    }
    return 0;
}

}  // namespace

Run addBench(CLI::App& app) {
    auto* cmd = app.add_subcommand("bench", "Benchmarks that print figures (DESIGN.md §9).");
    cmd->require_subcommand(1);
    auto v = std::make_shared<VariantBench>();
    v->file = contentPath("shaders/table91.shader");
    auto* variants = cmd->add_subcommand(
        "variants", "Time to validate every variant of an effect to SPIR-V (default: the "
                    "thesis's table 9.1 Ward shader, 768 variants).");
    variants->add_option("file", v->file, ".shader file")->check(CLI::ExistingFile);
    variants->add_flag("--json", v->json, "one JSON object on standard output");
    variants->add_flag("--no-dedup", v->noDedup,
                       "compile both stages of every variant, as the thesis did");
    variants->add_option("--repeat", v->repeat, "timed runs (median reported)")
        ->check(CLI::Range(1, 100));
    variants->add_option("--threads", v->threads, "worker threads (default: all cores)");
    return [variants, v] {
        if (variants->parsed()) return benchVariants(*v);
        return 2;
    };
}

}  // namespace loom::tools
