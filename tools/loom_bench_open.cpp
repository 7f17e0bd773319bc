// `loom bench open`: from process start to the editor's first frame, and to the first frame
// in which every object draws with its own programs (nothing pending), with the parts
// (docs/benchmarks.md). Each run is a new `loom edit --startup-report` process, timed from
// just before it is started (LOOM_START_NS); cold runs have an empty Mesa shader cache.
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>

#include <engine/assets.h>
#include <engine/scene_edit.h>
#include <nlohmann/json.hpp>

#include "commands.h"

namespace loom::tools {

namespace {

namespace fs = std::filesystem;

// A copy of the content with a scene of `count` spheres in rows, each with a generated graph
// material of its own (writeGeneratedMaterials) or, with `instances`, its own instance of one
// graph material (writeGeneratedInstances), lit by a point light with shadows and a
// directional one.
fs::path makeGeneratedScene(const fs::path& dir, int count, bool instances, std::string& error) {
    fs::copy(contentPath(""), dir / "content", fs::copy_options::recursive);
    fs::remove_all(dir / "content" / ".loom");
    fs::path folder = dir / "content" / "materials" / "generated";
    if (instances)
        writeGeneratedInstances(dir / "content", folder, count);
    else
        writeGeneratedMaterials(dir / "content", folder, count);
    // Saving writes into a source scene (docs/scene-files.md): an empty one, the nodes added.
    fs::path file = dir / "content" / "scenes" / "generated.gltf";
    std::ofstream(file)
        << R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": []}], )"
        << R"("nodes": []})" << '\n';
    AssetCache assets;
    Scene scene;
    scene.path = file.string();
    int side = int(std::ceil(std::sqrt(double(count))));
    for (int i = 0; i < count; ++i) {
        glm::vec3 at(float(i % side) * 1.5f - side * 0.75f, 0.5f,
                     float(i / side) * 1.5f - side * 0.75f);
        NodeId node = createNode(scene, assets, CreateKind::Sphere, at);
        char name[32];
        std::snprintf(name, sizeof name, instances ? "i%03d.mat" : "m%03d.mat", i);
        for (MeshRenderer& r : scene.node(node).renderers)
            r.material = assets.material((folder / name).string());
    }
    createNode(scene, assets, CreateKind::Plane, glm::vec3(0.0f));
    NodeId point = createNode(scene, assets, CreateKind::PointLight, glm::vec3(0.0f, 4.0f, 0.0f));
    scene.node(point).light->castShadows = true;
    scene.node(point).light->range = float(side) * 2.0f + 4.0f;
    createNode(scene, assets, CreateKind::DirectionalLight, glm::vec3(0.0f, 6.0f, 0.0f));
    std::vector<Diagnostic> problems;
    if (!saveGltfScene(scene, file.string(), problems)) {
        error = problems.empty() ? "cannot save the generated scene" : problems.front().format();
        return {};
    }
    return file;
}

uint64_t monotonicNs() {
    timespec t{};
    clock_gettime(CLOCK_MONOTONIC, &t);
    return uint64_t(t.tv_sec) * 1000000000ull + uint64_t(t.tv_nsec);
}

// One editor process: its start-up report, or {"error": ...}.
nlohmann::json runOnce(const OpenBench& o, const fs::path& scene, const fs::path& mesaCache,
                       const fs::path& report) {
    fs::remove(report);
    std::string width = std::to_string(o.width), height = std::to_string(o.height);
    uint64_t start = monotonicNs();
    pid_t child = fork();
    if (child == 0) {
        setenv("LOOM_START_NS", std::to_string(start).c_str(), 1);
        setenv("MESA_SHADER_CACHE_DIR", mesaCache.c_str(), 1);
        execl("/proc/self/exe", "loom", "edit", scene.c_str(), "--width", width.c_str(), "--height",
              height.c_str(), "--startup-report", report.c_str(), nullptr);
        _exit(127);
    }
    int status = 0;
    waitpid(child, &status, 0);
    std::ifstream in(report);
    auto parsed = nlohmann::json::parse(in, nullptr, false);
    if (!parsed.is_discarded() && !parsed.value("error", std::string()).empty())
        return {{"error", parsed["error"]}};
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || parsed.is_discarded())
        return {{"error", "the editor process failed (status " + std::to_string(status) + ")"}};
    parsed.erase("error");
    return parsed;
}

// The run with the median final_ms of `runs`, with every run's figures beside it.
nlohmann::json medianRun(std::vector<nlohmann::json> runs, bool cold) {
    for (const auto& r : runs)
        if (r.contains("error")) return r;
    std::sort(runs.begin(), runs.end(), [](const auto& a, const auto& b) {
        return a["final_ms"].template get<double>() < b["final_ms"].template get<double>();
    });
    nlohmann::json out = runs[runs.size() / 2];
    std::vector<double> firsts, finals;
    for (const auto& r : runs) {
        firsts.push_back(r["first_frame_ms"]);
        finals.push_back(r["final_ms"]);
    }
    std::sort(firsts.begin(), firsts.end());
    out["first_frame_ms"] = firsts[firsts.size() / 2];  // the median of each
    out["cold"] = cold;
    out["runs"] = runs.size();
    out["first_frame_ms_all"] = firsts;
    out["final_ms_all"] = finals;
    return out;
}

void printRun(const char* name, const nlohmann::json& r) {
    if (r.contains("error")) {
        std::printf("%s: failed: %s\n", name, r["error"].get<std::string>().c_str());
        return;
    }
    std::printf("%s (median of %d): first frame %.0f ms, final frame %.0f ms (%d frames); parts:",
                name, r["runs"].get<int>(), r["first_frame_ms"].get<double>(),
                r["final_ms"].get<double>(), r["frames"].get<int>());
    for (const auto& [part, ms] : r["parts"].items())
        std::printf(" %s %.0f", part.c_str(), ms.get<double>());
    std::printf(" ms\n");
}

}  // namespace

int benchOpen(const OpenBench& o) {
    if (!std::getenv("DISPLAY")) {
        std::cerr << "loom bench open: needs a display (the editor's window): run it under Xvfb\n";
        return 1;
    }
    fs::path dir = fs::temp_directory_path() / ("loom-bench-open-" + std::to_string(getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    fs::path scene = fs::path(o.scene.empty() ? contentPath("scenes/entrance.gltf") : o.scene);
    std::string error;
    int generated = o.generateInstances > 0 ? o.generateInstances : o.generateMaterials;
    if (generated > 0) scene = makeGeneratedScene(dir, generated, o.generateInstances > 0, error);
    nlohmann::json result = {{"scene", generated > 0 ? "generated" : scene.string()},
                             {"materials", o.generateMaterials},
                             {"instances", o.generateInstances},
                             {"width", o.width},
                             {"height", o.height}};
    if (!error.empty()) {
        std::cerr << "loom bench open: " << error << '\n';
        fs::remove_all(dir);
        return 1;
    }
    fs::path report = dir / "startup.json";
    const bool cold = !o.warmOnly, warm = !o.coldOnly;
    std::vector<nlohmann::json> coldRuns, warmRuns;
    for (int i = 0; i < o.runs; ++i) {
        if (cold) {  // an empty Mesa cache each time: every program built from its source
            fs::path mesa = dir / ("mesa-cold-" + std::to_string(i));
            coldRuns.push_back(runOnce(o, scene, mesa, report));
        }
        if (warm) {
            fs::path mesa = dir / "mesa-warm";
            // Two runs fill the cache: Mesa writes it from a queue, and what a process that
            // closes at its final frame had not written yet, the next run builds and writes.
            for (int fill = 0; i == 0 && fill < 2; ++fill) runOnce(o, scene, mesa, report);
            warmRuns.push_back(runOnce(o, scene, mesa, report));
        }
    }
    if (cold) result["cold_run"] = medianRun(coldRuns, true);
    if (warm) result["warm_run"] = medianRun(warmRuns, false);
    std::error_code ec;
    fs::remove_all(dir, ec);
    if (o.json) {
        // One object: the warm run's figures at the top (cold when only cold was asked).
        nlohmann::json top = warm ? result["warm_run"] : result["cold_run"];
        for (const auto& key : {"first_frame_ms", "final_ms", "cold", "parts"})
            if (top.contains(key)) result[key] = top[key];
        std::cout << result.dump() << '\n';
    } else {
        if (cold) printRun("cold", result["cold_run"]);
        if (warm) printRun("warm", result["warm_run"]);
    }
    bool failed = (cold && result["cold_run"].contains("error")) ||
                  (warm && result["warm_run"].contains("error"));
    return failed ? 1 : 0;
}

}  // namespace loom::tools
