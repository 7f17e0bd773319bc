// `loom bench edit`: in the running editor on the entrance scene, the time from a graph edit
// to the first frame drawn entirely with programs built from the edited graph
// (docs/benchmarks.md, docs/architecture.md). The editor runs on a copy of the scene's
// content folder (it saves every edit); an EditRun, called once a frame by the editor's
// script hook, makes the edits — alternately a connection change and a published constant —
// and times each one.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include <engine/editor.h>
#include <plugin/graph_plugin.h>
#include <plugin/graph_session.h>
#include <shadergraph/compile_graph.h>
#include <nlohmann/json.hpp>

#include "commands.h"

namespace loom::tools {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr int kMaxFrames = 20000;  // then the run has hung: "timed out"
constexpr int kOpenFrames = 10;    // for the selected node's graph material to open
constexpr int kSettleFrames = 3;   // after an edit has been drawn, before the next one

double ms(Clock::duration d) {
    return std::chrono::duration<double, std::milli>(d).count();
}

double percentile(std::vector<double> v, double p) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    size_t i = std::min(v.size() - 1, size_t(p * double(v.size() - 1) + 0.5));
    return v[i];
}

// [SECTION] The edits
enum class EditKind {
    Connection,  // a lighting node's color input wired to another source: a recompile
    Constant,    // a published number changed: a uniform, no recompile
};

struct Sample {
    EditKind kind = EditKind::Connection;
    int editFrame = 0, seenFrame = -1;
    double totalMs = 0, glslangMs = 0, glMs = 0;
};

// The bench's script, one method a phase: Opening (find what to edit, add a second color),
// then Idle (make the next edit) and Waiting (until a frame has been drawn with it) in turn.
class EditRun {
public:
    EditRun(std::string node, int samplesPerKind)
        : mNode(std::move(node)), mTotal(samplesPerKind * 2) {}

    // Called before each frame is drawn; false closes the editor.
    bool step(int frame);
    const std::vector<Sample>& samples() const { return mSamples; }
    const std::string& error() const { return mError; }

private:
    enum class Phase { Opening, Idle, Waiting };
    bool open(plugin::GraphEditorPlugin& plugin);
    bool edit(plugin::GraphEditorPlugin& plugin, int frame);
    void waitForFrame(plugin::GraphEditorPlugin& plugin, int frame);
    bool findTargets(const plugin::GraphSession& session);
    void changeConnection(plugin::GraphSession& session);
    void changeConstant(plugin::GraphSession& session);
    void toIdle();

    std::string mNode;  // the scene node whose graph material is edited
    int mTotal = 0, mIndex = 0, mSettle = 0;
    Phase mPhase = Phase::Opening;
    sg::SlotRef mInput;               // the lighting node's wired color input
    sg::SlotRef mSource;              // what drove it at first
    sg::NodeId mColor = sg::kNoNode;  // the second color, added for the bench
    sg::SlotRef mPublished;           // a published number
    Clock::time_point mStart;
    std::uint64_t mTarget = 0;  // the revision of the edit being waited for
    std::vector<Sample> mSamples;
    std::string mError;
};

bool EditRun::step(int frame) {
    auto* plugin = plugin::GraphEditorPlugin::instance();
    if (frame > kMaxFrames) {
        mError = "timed out";
        return false;
    }
    if (!plugin || !plugin->session()) {
        if (frame > kOpenFrames) mError = "no graph material on '" + mNode + "'";
        return frame <= kOpenFrames;
    }
    switch (mPhase) {
        case Phase::Opening: return open(*plugin);
        case Phase::Idle: return edit(*plugin, frame);
        case Phase::Waiting: waitForFrame(*plugin, frame); return true;
    }
    return true;
}

void EditRun::toIdle() {
    mPhase = Phase::Idle;
    mSettle = 0;
}

bool EditRun::open(plugin::GraphEditorPlugin& plugin) {
    if (!plugin.upToDate()) return true;
    plugin::GraphSession& session = *plugin.session();
    if (!findTargets(session)) {
        mError = "the graph needs a lighting node with a wired color and a published number";
        return false;
    }
    auto added = session.apply(sg::makeAddNode(session.library(), "Color", sg::kNoNode, {0, 600}));
    mColor = added.created.front();
    toIdle();
    return true;
}

// The lighting node, what drives its first color input, and a published number to change.
bool EditRun::findTargets(const plugin::GraphSession& session) {
    sg::NodeId lighting = sg::kNoNode;
    for (const auto& node : session.document().graph.nodes) {
        const sg::NodeDefinition* d = session.library().find(node.type);
        if (!d || d->category != "Lighting") continue;
        lighting = node.id;
        for (const auto& slot : node.inputs) {
            if (slot.connection && slot.type == sg::SlotType::Color) {
                mInput = {node.id, slot.name};
                break;
            }
        }
    }
    for (const auto& p : sg::materialProperties(session.document().graph)) {
        if (p.kind == sg::PropertyKind::Float || p.kind == sg::PropertyKind::Range) {
            mPublished = p.slot;
            break;
        }
    }
    return lighting != sg::kNoNode && mInput.node != sg::kNoNode && mPublished.node != sg::kNoNode;
}

bool EditRun::edit(plugin::GraphEditorPlugin& plugin, int frame) {
    // The setup edit (or the last one) built, and a few quiet frames.
    if (!plugin.upToDate() || ++mSettle < kSettleFrames) return true;
    if (mIndex == mTotal) return false;
    mStart = Clock::now();
    EditKind kind = mIndex % 2 == 0 ? EditKind::Connection : EditKind::Constant;
    plugin::GraphSession& session = *plugin.session();
    if (kind == EditKind::Connection)
        changeConnection(session);
    else
        changeConstant(session);
    mTarget = session.revision();
    mSamples.push_back({kind, frame});
    mPhase = Phase::Waiting;
    return true;
}

// Alternately the new color and the original source into the same input.
void EditRun::changeConnection(plugin::GraphSession& session) {
    const sg::Slot* slot =
        sg::findNode(session.document().graph, mInput.node)->findSlot(mInput.slot);
    bool toColor = slot->connection && slot->connection->source.node != mColor;
    if (toColor) mSource = slot->connection->source;
    session.apply(sg::op::Connect{toColor ? sg::SlotRef{mColor, "Out"} : mSource, mInput});
}

// Halves a number above 0.2, doubles one below.
void EditRun::changeConstant(plugin::GraphSession& session) {
    const sg::Slot* slot =
        sg::findNode(session.document().graph, mPublished.node)->findSlot(mPublished.slot);
    double value = std::get_if<double>(&slot->value) ? std::get<double>(slot->value) : 0.1;
    session.apply(sg::op::SetValue{mPublished, value > 0.2 ? value * 0.5 : value * 2.0});
}

void EditRun::waitForFrame(plugin::GraphEditorPlugin& plugin, int frame) {
    bool drawn = plugin.upToDate();
    Sample& s = mSamples.back();
    bool constant = s.kind == EditKind::Constant;
    // This call comes before the frame is drawn: a frame has been drawn with the new shader
    // when it was there at the previous call. A constant change is live (a uniform, no
    // recompile) in the very frame it is made.
    bool ready = constant || plugin.drawnRevision() >= mTarget;
    if (s.totalMs == 0.0 && ready) {
        if (s.seenFrame < 0) s.seenFrame = constant ? s.editFrame : frame;
        if (frame > s.seenFrame) {
            s.totalMs = ms(Clock::now() - mStart);
            if (!constant) {
                s.glslangMs = plugin.lastGlslangMs();
                s.glMs = ms(Clock::now() - plugin.drawnSince());
            }
        }
    }
    if (s.totalMs > 0.0 && drawn) {
        ++mIndex;
        toIdle();
    }
}

// [SECTION] The run and its results
// A copy of the scene's content folder in the temporary folder, removed with this object.
class ContentCopy {
public:
    explicit ContentCopy(const std::string& scene) {
        fs::path file = fs::absolute(scene), content = file.parent_path().parent_path();
        mFolder = fs::temp_directory_path() / ("loom-bench-edit-" + std::to_string(::getpid()));
        fs::remove_all(mFolder);  // left by an earlier run that had this process id
        fs::create_directories(mFolder);
        fs::copy(content, mFolder / content.filename(), fs::copy_options::recursive);
        mScene = (mFolder / content.filename() / file.parent_path().filename() / file.filename())
                     .string();
    }
    ~ContentCopy() {
        std::error_code ec;
        fs::remove_all(mFolder, ec);
    }
    ContentCopy(const ContentCopy&) = delete;
    ContentCopy& operator=(const ContentCopy&) = delete;
    const std::string& scene() const { return mScene; }

private:
    fs::path mFolder;  // the folder this made, and all it holds
    std::string mScene;
};

// The editor on a copy of the content, closed by `run`; its exit status.
int runEdits(const EditBench& o, EditRun& run) {
    ContentCopy copy(o.scene);
    EditorOptions options;
    options.scene = copy.scene();
    options.width = o.width;
    options.height = o.height;
    options.select = o.node;
    options.script = [&run](EditorContext&, EditorInput&, int frame) { return run.step(frame); };
    return runEditor(options);
}

struct Timings {
    std::vector<double> all, connection, constant, glslang, gl;
};

Timings timingsOf(const std::vector<Sample>& samples) {
    Timings t;
    for (const Sample& s : samples) {
        t.all.push_back(s.totalMs);
        bool connection = s.kind == EditKind::Connection;
        (connection ? t.connection : t.constant).push_back(s.totalMs);
        if (connection) {
            t.glslang.push_back(s.glslangMs);
            t.gl.push_back(s.glMs);
        }
    }
    return t;
}

void printJson(const EditBench& o, const Timings& t) {
    nlohmann::json out = {
        {"scene", o.scene},
        {"width", o.width},
        {"height", o.height},
        {"samples", t.all.size()},
        {"p50_ms", percentile(t.all, 0.5)},
        {"p95_ms", percentile(t.all, 0.95)},
        {"glslang_ms_p50", percentile(t.glslang, 0.5)},
        {"first_pixel_ms_p50", percentile(t.all, 0.5)},
        {"gl_ms_p50", percentile(t.gl, 0.5)},
        {"connection",
         {{"p50_ms", percentile(t.connection, 0.5)}, {"p95_ms", percentile(t.connection, 0.95)}}},
        {"constant",
         {{"p50_ms", percentile(t.constant, 0.5)}, {"p95_ms", percentile(t.constant, 0.95)}}}};
    std::cout << out.dump() << '\n';
}

void printText(const EditBench& o, const Timings& t) {
    std::printf("%zu edits of '%s' in %s at %dx%d\n", t.all.size(), o.node.c_str(), o.scene.c_str(),
                o.width, o.height);
    std::printf("edit -> first frame with the new shader: p50 %.0f ms, p95 %.0f ms\n",
                percentile(t.all, 0.5), percentile(t.all, 0.95));
    std::printf(
        "  connection changes: p50 %.0f ms (glslang %.0f ms, GL program builds and the "
        "frame %.0f ms)\n",
        percentile(t.connection, 0.5), percentile(t.glslang, 0.5), percentile(t.gl, 0.5));
    std::printf("  constant changes (published values, no recompile): p50 %.0f ms\n",
                percentile(t.constant, 0.5));
}

}  // namespace

int benchEdit(const EditBench& o) {
    if (!std::getenv("DISPLAY")) {
        std::cerr << "loom bench edit: needs a display (the editor's window): run it under Xvfb\n";
        return 1;
    }
    plugin::registerGraphEditor();
    EditRun run(o.node, o.samples);
    int status = runEdits(o, run);
    if (status != 0 || !run.error().empty()) {
        std::cerr << "loom bench edit: "
                  << (run.error().empty() ? "the editor failed" : run.error()) << '\n';
        return 1;
    }
    Timings timings = timingsOf(run.samples());
    if (o.json)
        printJson(o, timings);
    else
        printText(o, timings);
    return 0;
}

}  // namespace loom::tools
