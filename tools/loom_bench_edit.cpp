// `loom bench edit`: in the running editor on the entrance scene, the time from a graph edit
// to the first frame drawn entirely with programs built from the edited graph (DESIGN.md §9).
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <chrono>
#include <cstdio>
#include <iostream>

#include <engine/editor.h>
#include <nlohmann/json.hpp>
#include <plugin/graph_plugin.h>

#include "commands.h"

namespace loom::tools {

namespace {

using Clock = std::chrono::steady_clock;

double ms(Clock::duration d) {
    return std::chrono::duration<double, std::milli>(d).count();
}

double percentile(std::vector<double> v, double p) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    size_t i = std::min(v.size() - 1, size_t(p * double(v.size() - 1) + 0.5));
    return v[i];
}

struct Sample {
    std::string kind;  // "connection" or "constant"
    int editFrame = 0, seenFrame = -1;
    double totalMs = 0, glslangMs = 0, glMs = 0;
};

// The bench edits a copy of the scene's content folder: the editor saves every edit.
std::string copyOfContent(const std::string& scene) {
    namespace fs = std::filesystem;
    fs::path file = fs::absolute(scene), content = file.parent_path().parent_path();
    fs::path copy = fs::temp_directory_path() / ("loom-bench-edit-" + std::to_string(::getpid()));
    fs::remove_all(copy);
    fs::create_directories(copy);
    fs::copy(content, copy / content.filename(), fs::copy_options::recursive);
    return (copy / content.filename() / file.parent_path().filename() / file.filename()).string();
}

}  // namespace

int benchEdit(const EditBench& o) {
    if (!std::getenv("DISPLAY")) {
        std::cerr << "loom bench edit: needs a display (the editor's window): run it under Xvfb\n";
        return 1;
    }
    plugin::registerGraphEditor();
    EditorOptions options;
    options.scene = copyOfContent(o.scene);
    options.width = o.width;
    options.height = o.height;
    options.select = o.node;
    std::vector<Sample> samples;
    enum class Phase { Opening, Idle, Waiting } phase = Phase::Opening;
    sg::NodeId brdf = sg::kNoNode, colorNode = sg::kNoNode;
    sg::SlotRef original, published;
    Clock::time_point start;
    std::uint64_t target = 0;
    int index = 0, total = o.samples * 2, settle = 0;
    std::string error;
    options.script = [&](EditorContext&, EditorInput&, int frame) {
        auto* plugin = plugin::GraphEditorPlugin::instance();
        if (frame > 20000) {
            error = "timed out";
            return false;
        }
        if (!plugin || !plugin->session()) {
            if (frame > 10) error = "no graph material on '" + o.node + "'";
            return frame <= 10;
        }
        plugin::GraphSession& session = *plugin->session();
        bool drawn = plugin->upToDate();
        switch (phase) {
            case Phase::Opening: {
                if (!drawn) return true;
                // The lighting node, what drives its first color input, a second color to
                // connect instead, and a published number to change.
                for (const auto& node : session.document().graph.nodes) {
                    const sg::NodeDefinition* d = session.library().find(node.type);
                    if (!d || d->category != "Lighting") continue;
                    brdf = node.id;
                    for (const auto& slot : node.inputs) {
                        if (slot.connection && slot.type == sg::SlotType::Color) {
                            original = {node.id, slot.name};
                            break;
                        }
                    }
                }
                for (const auto& p : sg::materialProperties(session.document().graph)) {
                    if (p.kind == sg::PropertyKind::Float || p.kind == sg::PropertyKind::Range) {
                        published = p.slot;
                        break;
                    }
                }
                if (brdf == sg::kNoNode || original.node == sg::kNoNode || published.node == sg::kNoNode) {
                    error = "the graph needs a lighting node with a wired color and a published number";
                    return false;
                }
                auto added = session.apply(sg::makeAddNode(session.library(), "Color", sg::kNoNode, {0, 600}));
                colorNode = added.created.front();
                phase = Phase::Idle;
                settle = 0;
                return true;
            }
            case Phase::Idle: {
                if (!drawn || ++settle < 3) return true;  // the setup edit built, two quiet frames
                if (index == total) return false;
                start = Clock::now();
                bool connection = index % 2 == 0;
                if (connection) {
                    // Alternately the new color and the original source into the same input.
                    const sg::Slot* slot = sg::findNode(session.document().graph, original.node)->findSlot(original.slot);
                    bool toConstant = slot->connection && slot->connection->source.node != colorNode;
                    static sg::SlotRef first;
                    if (toConstant) first = slot->connection->source;
                    session.apply(sg::op::Connect{toConstant ? sg::SlotRef{colorNode, "Out"} : first, original});
                } else {
                    const sg::Slot* slot = sg::findNode(session.document().graph, published.node)->findSlot(published.slot);
                    double value = std::get_if<double>(&slot->value) ? std::get<double>(slot->value) : 0.1;
                    session.apply(sg::op::SetValue{published, value > 0.2 ? value * 0.5 : value * 2.0});
                }
                target = session.revision();
                samples.push_back({connection ? "connection" : "constant", frame});
                phase = Phase::Waiting;
                return true;
            }
            case Phase::Waiting: {
                Sample& s = samples.back();
                // This call comes before the frame is drawn: a frame has been drawn with the
                // new shader when it was there at the previous call. A constant change is live
                // (a uniform, no recompile) in the very frame it is made.
                bool ready = s.kind == "constant" || plugin->drawnRevision() >= target;
                if (s.totalMs == 0.0 && ready) {
                    if (s.seenFrame < 0) s.seenFrame = s.kind == "constant" ? s.editFrame : frame;
                    if (frame > s.seenFrame) {
                        s.totalMs = ms(Clock::now() - start);
                        if (s.kind == "connection") {
                            s.glslangMs = plugin->lastBuild()->glslangMs;
                            s.glMs = ms(Clock::now() - plugin->drawnSince());
                        }
                    }
                }
                if (s.totalMs > 0.0 && drawn) {
                    ++index;
                    phase = Phase::Idle;
                    settle = 0;
                }
                return true;
            }
        }
        return true;
    };
    int status = runEditor(options);
    std::filesystem::remove_all(std::filesystem::path(options.scene).parent_path().parent_path().parent_path());
    if (status != 0 || !error.empty()) {
        std::cerr << "loom bench edit: " << (error.empty() ? "the editor failed" : error) << '\n';
        return 1;
    }
    std::vector<double> all, connection, constant, glslang, gl;
    for (const Sample& s : samples) {
        all.push_back(s.totalMs);
        (s.kind == "connection" ? connection : constant).push_back(s.totalMs);
        if (s.kind == "connection") {
            glslang.push_back(s.glslangMs);
            gl.push_back(s.glMs);
        }
    }
    nlohmann::json out = {
        {"scene", o.scene}, {"width", o.width}, {"height", o.height}, {"samples", all.size()},
        {"p50_ms", percentile(all, 0.5)}, {"p95_ms", percentile(all, 0.95)},
        {"glslang_ms_p50", percentile(glslang, 0.5)},
        {"first_pixel_ms_p50", percentile(all, 0.5)},
        {"gl_ms_p50", percentile(gl, 0.5)},
        {"connection", {{"p50_ms", percentile(connection, 0.5)}, {"p95_ms", percentile(connection, 0.95)}}},
        {"constant", {{"p50_ms", percentile(constant, 0.5)}, {"p95_ms", percentile(constant, 0.95)}}}};
    if (o.json) {
        std::cout << out.dump() << '\n';
    } else {
        std::printf("%zu edits of '%s' in %s at %dx%d\n", all.size(), o.node.c_str(), o.scene.c_str(), o.width,
                    o.height);
        std::printf("edit -> first frame with the new shader: p50 %.0f ms, p95 %.0f ms\n", percentile(all, 0.5),
                    percentile(all, 0.95));
        std::printf("  connection changes: p50 %.0f ms (glslang %.0f ms, GL program builds and the frame %.0f ms)\n",
                    percentile(connection, 0.5), percentile(glslang, 0.5), percentile(gl, 0.5));
        std::printf("  constant changes (published values, no recompile): p50 %.0f ms\n", percentile(constant, 0.5));
    }
    return 0;
}

}  // namespace loom::tools
