#include <engine/variants.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <set>

#include "commands.h"

namespace loom::tools {

namespace {

struct VariantRow {
    std::string pass;  // LightMode
    std::string name;  // the pass's Name, may be empty
    std::vector<std::string> keywords;
    int vertexInstructions = 0, fragmentInstructions = 0, interpolatorSlots = 0;
    bool ok = false;
};

struct VariantReport {
    std::string file;
    std::string instance;  // what the material is an instance of, or empty
    uint64_t variants = 0, uniqueVertex = 0, uniqueFragment = 0;
    double compileMs = 0.0;
    std::vector<VariantRow> rows;
};

std::optional<VariantReport> analyse(const std::string& file) {
    std::vector<Diagnostic> problems;
    std::function<void(Diagnostic&)> explain;
    std::optional<Effect> effect = loadEffectOrMaterial(file, problems, explain);
    if (printProblems(problems) || !effect || effect->subShaders.empty()) return std::nullopt;
    VariantReport report;
    report.file = file;
    // An instance draws with its parent's variants: those are the ones listed.
    if (std::optional<InstanceChain> chain = instanceChain(file))
        report.instance = chain->text +
                          "; it compiles nothing of its own: these are its parent's variants, "
                          "which it draws with";
    VariantCompiler compiler(true);
    CompileStats stats = compiler.compileAll(*effect);
    report.variants = stats.variants;
    report.compileMs = stats.seconds * 1000.0;
    std::set<const StageProgram*> vertex, fragment;
    const auto& passes = effect->subShaders.front().passes;
    for (size_t p = 0; p < passes.size(); ++p) {
        PassVariants variants(passes[p]);
        for (VariantKey k = 0; k < variants.count(); ++k) {
            CompiledVariant v = compiler.compile(*effect, p, variants, k);
            vertex.insert(v.vertex.get());
            fragment.insert(v.fragment.get());
            report.rows.push_back({lightModeName(passes[p].lightMode), passes[p].name,
                                   variants.keywords(k), v.vertex->instructions,
                                   v.fragment->instructions, v.vertex->interpolatorSlots, v.ok()});
            if (!v.ok()) {
                for (auto* stage : {v.vertex.get(), v.fragment.get()}) {
                    std::vector<Diagnostic> found = stage->problems;
                    if (explain)
                        for (Diagnostic& d : found) explain(d);
                    printProblems(found);
                }
            }
        }
    }
    report.uniqueVertex = vertex.size();
    report.uniqueFragment = fragment.size();
    return report;
}

nlohmann::json toJson(const VariantReport& r) {
    nlohmann::json passes = nlohmann::json::array();
    for (const VariantRow& row : r.rows)
        passes.push_back({{"pass", row.pass},
                          {"name", row.name},
                          {"keywords", row.keywords},
                          {"vertex_instructions", row.vertexInstructions},
                          {"fragment_instructions", row.fragmentInstructions},
                          {"interpolator_slots", row.interpolatorSlots},
                          {"ok", row.ok}});
    nlohmann::json out = {{"file", r.file},
                          {"variants", r.variants},
                          {"unique_vertex", r.uniqueVertex},
                          {"unique_fragment", r.uniqueFragment},
                          {"compile_ms", r.compileMs},
                          {"passes", passes}};
    if (!r.instance.empty()) out["instance"] = r.instance;
    return out;
}

std::string joined(const std::vector<std::string>& words) {
    std::string out;
    for (const std::string& w : words) out += (out.empty() ? "" : " ") + w;
    return out.empty() ? "-" : out;
}

void printText(const VariantReport& r) {
    if (!r.instance.empty()) std::printf("%s: %s\n", r.file.c_str(), r.instance.c_str());
    std::printf(
        "%s: %llu variants; distinct stage programs: %llu vertex, %llu fragment; "
        "compiled in %.1f ms\n",
        r.file.c_str(), (unsigned long long)r.variants, (unsigned long long)r.uniqueVertex,
        (unsigned long long)r.uniqueFragment, r.compileMs);
    std::printf("%-8s %6s %6s %5s  %s\n", "pass", "vert", "frag", "slots", "keywords");
    for (const VariantRow& row : r.rows)
        std::printf("%-8s %6d %6d %5d  %s%s\n", row.pass.c_str(), row.vertexInstructions,
                    row.fragmentInstructions, row.interpolatorSlots, joined(row.keywords).c_str(),
                    row.ok ? "" : "  (FAILED)");
}

// Rows of `a` matched with rows of `b` by pass and keywords; ratios are a / b.
int compare(const VariantReport& a, const VariantReport& b, bool json) {
    std::map<std::pair<std::string, std::vector<std::string>>, const VariantRow*> index;
    for (const VariantRow& row : b.rows) index[{row.pass, row.keywords}] = &row;
    nlohmann::json rows = nlohmann::json::array();
    if (!json)
        std::printf("%-8s %13s %13s %7s %7s  %s\n", "pass", "vert a/b", "frag a/b", "vert x",
                    "frag x", "keywords");
    auto ratio = [](int x, int y) { return y ? double(x) / y : 0.0; };
    for (const VariantRow& row : a.rows) {
        auto it = index.find({row.pass, row.keywords});
        if (it == index.end()) continue;
        const VariantRow& other = *it->second;
        double rv = ratio(row.vertexInstructions, other.vertexInstructions);
        double rf = ratio(row.fragmentInstructions, other.fragmentInstructions);
        if (json)
            rows.push_back({{"pass", row.pass},
                            {"keywords", row.keywords},
                            {"vertex", {row.vertexInstructions, other.vertexInstructions}},
                            {"fragment", {row.fragmentInstructions, other.fragmentInstructions}},
                            {"vertex_ratio", rv},
                            {"fragment_ratio", rf}});
        else
            std::printf("%-8s %6d/%-6d %6d/%-6d %7.2f %7.2f  %s%s\n", row.pass.c_str(),
                        row.vertexInstructions, other.vertexInstructions, row.fragmentInstructions,
                        other.fragmentInstructions, rv, rf, joined(row.keywords).c_str(),
                        row.ok && other.ok ? "" : "  (FAILED)");
    }
    if (json) {
        nlohmann::json out = toJson(a);
        out["compare"] = {{"file", b.file}, {"rows", rows}};
        std::cout << out.dump() << '\n';
    }
    return 0;
}

}  // namespace

Run addVariants(CLI::App& app) {
    struct Options {
        std::string file, other;
        bool json = false;
    };
    auto o = std::make_shared<Options>();
    auto* cmd = app.add_subcommand(
        "variants",
        "List every pass x keyword combination of an effect with its vertex and "
        "fragment SPIR-V instruction counts (after spirv-opt -O) and interpolator "
        "slots; the distinct stage programs compiled; the compile time.");
    cmd->add_option("file", o->file, ".shader file, or a graph .mat")
        ->required()
        ->check(CLI::ExistingFile);
    cmd->add_flag("--json", o->json, "one JSON object on standard output");
    cmd->add_option("--compare", o->other,
                    "another .shader or graph .mat: print both side by side with ratios (a/b)")
        ->check(CLI::ExistingFile);
    return [o] {
        std::optional<VariantReport> report = analyse(o->file);
        if (!report) return 1;
        bool failed = false;
        for (const VariantRow& row : report->rows) failed |= !row.ok;
        if (!o->other.empty()) {
            std::optional<VariantReport> other = analyse(o->other);
            if (!other) return 1;
            compare(*report, *other, o->json);
        } else if (o->json) {
            std::cout << toJson(*report).dump() << '\n';
        } else {
            printText(*report);
        }
        return failed ? 1 : 0;
    };
}

}  // namespace loom::tools
