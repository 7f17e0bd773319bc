// `loom bench browser`: the editor's asset browser on a folder of generated graph materials
// (docs/benchmarks.md): the first paint of the panel (placeholders), the time until every
// thumbnail is drawn — cold (no thumbnail cache, an empty Mesa shader cache) and warm (both
// kept from the cold run) — and the editor's frame time while thumbnails are made against
// after. Each run is its own process (a fork, before any GL), as a user starts the editor.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <engine/editor.h>
#include <plugin/graph_plugin.h>
#include <plugin/graph_session.h>
#include <nlohmann/json.hpp>

#include "commands.h"

namespace loom::tools {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr int kAfterFrames = 40;  // frames timed once every thumbnail is there

double ms(Clock::duration d) {
    return std::chrono::duration<double, std::milli>(d).count();
}

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

// [SECTION] The project
// A copy of the content with `count` graph materials in materials/generated: glossy-graph.mat
// with another constant color in each (not published, so each compiles to its own shader).
fs::path makeProject(int count) {
    fs::path dir = fs::temp_directory_path() / ("loom-bench-browser-" + std::to_string(getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    fs::copy(contentPath(""), dir / "content", fs::copy_options::recursive);
    fs::remove_all(dir / "content" / ".loom");
    writeGeneratedMaterials(dir / "content", dir / "content" / "materials" / "generated", count);
    return dir;
}

}  // namespace

void writeGeneratedMaterials(const fs::path& content, const fs::path& folder, int count) {
    fs::create_directories(folder);
    std::ifstream in(content / "materials" / "glossy-graph.mat");
    nlohmann::ordered_json base = nlohmann::ordered_json::parse(in);
    std::string texture =
        (fs::relative(content / "textures", folder) / "brick-color.png").generic_string();
    for (int i = 0; i < count; ++i) {
        nlohmann::ordered_json doc = base;
        for (auto& node : doc["graph"]["nodes"]) {
            if (node["type"] == "Texture 2D") node["inputs"]["Texture"]["value"] = texture;
            if (node["type"] != "Color") continue;
            float r = float(i % 10) / 9.0f, g = float(i / 10 % 10) / 9.0f,
                  b = float(i / 100 % 10) / 9.0f;
            node["inputs"]["Color"] = {{"value", {r, g, 1.0f - b}}};
        }
        char name[32];
        std::snprintf(name, sizeof name, "m%03d.mat", i);
        std::ofstream(folder / name) << doc.dump(2) << '\n';
    }
}

void writeGeneratedInstances(const fs::path& content, const fs::path& folder, int count) {
    fs::create_directories(folder);
    std::string parent =
        (fs::relative(content / "materials", folder) / "glossy-graph.mat").generic_string();
    for (int i = 0; i < count; ++i) {
        float r = float(i % 10) / 9.0f, g = float(i / 10 % 10) / 9.0f,
              b = float(i / 100 % 10) / 9.0f;
        nlohmann::ordered_json doc = {{"parent", parent},
                                      {"properties", {{"Main Color", {r, g, 1.0f - b}}}}};
        char name[32];
        std::snprintf(name, sizeof name, "i%03d.mat", i);
        std::ofstream(folder / name) << doc.dump(2) << '\n';
    }
}

namespace {

// [SECTION] Graph edits
// Once every thumbnail is there: a published color of the open graph (m000's) changed
// through its session, as the panel's inspector does, and the time until the browser shows
// the material's new thumbnail; three times, each color another.
class GraphEdits {
public:
    explicit GraphEdits(fs::path file) : mFile(std::move(file)) {}
    std::string file() const { return mFile.string(); }
    std::vector<double> times() const { return mTimes; }

    // One frame; false when done.
    bool step(EditorContext& e, Clock::time_point now) {
        const std::string item = "materials/generated/m000.mat";
        auto* plugin = plugin::GraphEditorPlugin::instance();
        if (!plugin || !plugin->session()) return ++mWaited < 200;
        int revision = e.browser.thumbnailRevision[item];
        if (mEdited != Clock::time_point{}) {
            if (revision == mRevision) return ms(now - mEdited) < 20000;
            mTimes.push_back(ms(now - mEdited));
            mEdited = {};
            return mTimes.size() < 3;
        }
        for (const auto& node : plugin->session()->document().graph.nodes)
            if (node.type == "Color" && node.findSlot("Color")) {
                double v = 0.3 * double(mTimes.size() + 1);
                plugin->session()->apply(
                    sg::op::SetValue{{node.id, "Color"}, std::vector<double>{v, 1.0 - v, 0.5}});
                break;
            }
        mRevision = revision;
        mEdited = now;
        return true;
    }

private:
    fs::path mFile;
    std::vector<double> mTimes;
    Clock::time_point mEdited{};
    int mRevision = 0, mWaited = 0;
};

// [SECTION] One run of the editor
struct RunResult {
    bool ok = false;
    std::string error;
    double firstPaintMs = 0;  // the panel's own draw in the frame it first showed the folder
    double firstPaintFromStartMs = 0;  // process start (runEditor) to that frame's end
    double allDrawnMs = 0;             // from the first paint until every thumbnail is shown
    int fromCache = 0, drawn = 0;
    double frameBusyMs = 0, frameAfterMs = 0;  // median frame times
    std::vector<double> editToThumbnailMs;     // a graph edit to its new thumbnail
};

RunResult runOnce(const fs::path& project, int count, int width, int height, bool paintOnly) {
    RunResult r;
    EditorOptions options;
    options.scene = (project / "content" / "scenes" / "entrance.gltf").string();
    options.width = width;
    options.height = height;
    options.fitScreen = false;
    options.browse = "materials/generated";
    auto start = Clock::now(), last = start;
    Clock::time_point painted{}, allShown{};
    std::vector<double> busy, after;
    GraphEdits edits(project / "content" / "materials" / "generated" / "m000.mat");
    options.open = edits.file();  // its graph, in the Shader Graph panel
    options.script = [&](EditorContext& e, EditorInput& in, int frame) {
        auto now = Clock::now();
        double frameMs = ms(now - last);
        last = now;
        in.mouse = e.viewOrigin + e.viewSize * 0.5f;  // nothing hovered but the scene
        const EditorContext::Browser& b = e.browser;
        bool showing = b.folder == "materials/generated" && int(b.items.size()) == count;
        if (showing && painted == Clock::time_point{}) {
            painted = now;
            r.firstPaintMs = b.panelMs;
            r.firstPaintFromStartMs = ms(now - start);
            return !paintOnly;
        }
        if (painted == Clock::time_point{}) return frame < 2000;
        bool done = b.thumbnailsShown == count && !b.thumbnailsBusy;
        if (!done) {
            busy.push_back(frameMs);
            return frame < 200000;
        }
        if (allShown == Clock::time_point{}) {
            allShown = now;
            r.allDrawnMs = ms(now - painted);
            r.fromCache = b.drawnFromCache;
            r.drawn = b.drawnAfresh;
            return true;
        }
        if (int(after.size()) < kAfterFrames) {
            after.push_back(frameMs);
            return true;
        }
        return edits.step(e, now);
    };
    if (runEditor(options) != 0) {
        r.error = "the editor did not open " + options.scene;
        return r;
    }
    if (paintOnly && painted != Clock::time_point{}) return r.ok = true, r;
    if (allShown == Clock::time_point{}) {
        r.error = "not every thumbnail was drawn";
        return r;
    }
    r.editToThumbnailMs = edits.times();
    r.frameBusyMs = median(busy);
    r.frameAfterMs = median(after);
    r.ok = true;
    return r;
}

nlohmann::json toJson(const RunResult& r) {
    return {{"ok", r.ok},
            {"error", r.error},
            {"first_paint_ms", r.firstPaintMs},
            {"first_paint_from_start_ms", r.firstPaintFromStartMs},
            {"all_thumbnails_ms", r.allDrawnMs},
            {"from_cache", r.fromCache},
            {"drawn", r.drawn},
            {"frame_ms_while_making", r.frameBusyMs},
            {"edit_to_thumbnail_ms", r.editToThumbnailMs},
            {"frame_ms_after", r.frameAfterMs},
            {"frame_ratio", r.frameAfterMs > 0 ? r.frameBusyMs / r.frameAfterMs : 0.0}};
}

// The run in a child process (fork before any GL): its result as one JSON line on a pipe.
nlohmann::json runInChild(const fs::path& project, const fs::path& mesaCache, int count, int width,
                          int height, bool paintOnly) {
    int pipeFds[2];
    if (pipe(pipeFds) != 0) return {{"ok", false}, {"error", "no pipe"}};
    pid_t child = fork();
    if (child == 0) {
        close(pipeFds[0]);
        setenv("MESA_SHADER_CACHE_DIR", mesaCache.c_str(), 1);
        plugin::registerGraphEditor();
        std::string line = toJson(runOnce(project, count, width, height, paintOnly)).dump() + "\n";
        ssize_t written = write(pipeFds[1], line.data(), line.size());
        _exit(written == ssize_t(line.size()) ? 0 : 1);
    }
    close(pipeFds[1]);
    std::string text;
    char buffer[4096];
    for (ssize_t n; (n = read(pipeFds[0], buffer, sizeof buffer)) > 0;) text.append(buffer, n);
    close(pipeFds[0]);
    int status = 0;
    waitpid(child, &status, 0);
    auto parsed = nlohmann::json::parse(text, nullptr, false);
    if (parsed.is_discarded()) return {{"ok", false}, {"error", "the editor process failed"}};
    return parsed;
}

void printRun(const char* name, const nlohmann::json& r) {
    if (!r.value("ok", false)) {
        std::printf("%s: failed: %s\n", name, r.value("error", std::string()).c_str());
        return;
    }
    std::printf(
        "%s: first paint %.1f ms (panel), every thumbnail after %.0f ms (%d drawn, %d from the "
        "cache); frame %.1f ms while making them, %.1f ms after (%.2fx); a graph edit's new "
        "thumbnail after %s ms\n",
        name, r["first_paint_ms"].get<double>(), r["all_thumbnails_ms"].get<double>(),
        r["drawn"].get<int>(), r["from_cache"].get<int>(), r["frame_ms_while_making"].get<double>(),
        r["frame_ms_after"].get<double>(), r["frame_ratio"].get<double>(),
        r["edit_to_thumbnail_ms"].dump().c_str());
}

}  // namespace

int benchBrowser(const BrowserBench& o) {
    if (!std::getenv("DISPLAY")) {
        std::cerr << "loom bench browser: needs a display (the editor's window): run it under "
                     "Xvfb\n";
        return 1;
    }
    fs::path project = makeProject(o.materials);
    fs::path mesaCache = project / "mesa-cache";  // empty: the cold run builds every program
    fs::create_directories(mesaCache);
    nlohmann::json cold =
        runInChild(project, mesaCache, o.materials, o.width, o.height, o.paintOnly);
    nlohmann::json warm =
        runInChild(project, mesaCache, o.materials, o.width, o.height, o.paintOnly);
    std::error_code ec;
    fs::remove_all(project, ec);
    if (o.json) {
        std::cout << nlohmann::json{{"materials", o.materials},
                                    {"width", o.width},
                                    {"height", o.height},
                                    {"cold", cold},
                                    {"warm", warm}}
                         .dump()
                  << '\n';
    } else {
        std::printf("asset browser on %d generated graph materials, editor at %dx%d\n", o.materials,
                    o.width, o.height);
        printRun("cold", cold);
        printRun("warm", warm);
    }
    return cold.value("ok", false) && warm.value("ok", false) ? 0 : 1;
}

}  // namespace loom::tools
