// Stage placement and scheduling, the compiler's third phase (compiler.h): takes a built
// pass's ops (readers after what they read) and gives each its stage, whether the vertex
// stage, the fragment stage or both emit it, which values cross between them (and which of
// those a fragment reader renormalizes), and the keyword each op is emitted under.
// Placement::Exact puts a value per vertex only where interpolating it is exact;
// Placement::Thesis per vertex unless it reads a fragment-only value.
#include <algorithm>

#include "compiler/compiler_internal.h"

namespace loom::sg::compiler {
namespace {

// [SECTION] Placement
// Vectors, and matrices (a mat3 crosses as three vec3 columns, each interpolating linearly).
bool interpolates(SlotType type) {
    int n = componentCount(type);
    return (n >= 1 && n <= 4 && type != SlotType::Int) || type == SlotType::Mat3 ||
           type == SlotType::Mat4;
}

bool interpolable(const Op& op) {
    return std::all_of(op.variables.begin(), op.variables.end(),
                       [](const Variable& v) { return interpolates(v.type); });
}

// What an op reads, as placed so far.
struct Reads {
    bool fragment = false;  // a value computed per fragment
    int varying = 0;        // values computed per vertex
};

Stage stageOf(const Op& op, Reads reads, Placement placement) {
    if (op.attributes) return Stage::Vertex;
    // What it reads is computed per vertex for it (schedule()), even where that is not exact:
    // the thesis's per-vertex lighting, on request.
    if (op.forced == Stage::Vertex && op.canVertex) return Stage::Vertex;
    if (placement == Placement::Thesis && op.canVertex && op.forced != Stage::Fragment &&
        (reads.varying > 0 || reads.fragment) && interpolable(op)) {
        return Stage::Vertex;
    }
    if (op.fragmentOnly || reads.fragment) return Stage::Fragment;
    if (!interpolable(op)) {
        // A value that cannot cross (an int): computed per vertex for vertex readers, and
        // again from what it reads for fragment readers (schedule()).
        return op.forced == Stage::Fragment ? Stage::Fragment
               : reads.varying              ? Stage::Vertex
                                            : Stage::Either;
    }
    if (op.forced != Stage::Either) return op.forced;
    if (reads.varying == 0) return Stage::Either;
    if (placement == Placement::Thesis) return Stage::Vertex;
    if (op.builtin) return op.linear ? Stage::Vertex : Stage::Fragment;
    return op.linear && (reads.varying == 1 || op.additive) ? Stage::Vertex : Stage::Fragment;
}

Diagnostic stageConflictWarning(const Op& op) {
    return {Code::StageConflict,
            Severity::Warning,
            op.id,
            {},
            op.fragmentOnly ? "this node samples a texture or reads the light's "
                              "attenuation or shadow, which exist only per fragment: it "
                              "stays in the fragment stage"
                            : "this node reads values computed per fragment: it stays "
                              "in the fragment stage"};
}

// [SECTION] Scheduling
void needVertex(std::vector<Op>& ops, int index, Diagnostics& diagnostics) {
    Op& op = ops[static_cast<size_t>(index)];
    if (op.inVertex) return;
    op.inVertex = true;
    if (op.fragmentOnly) {
        diagnostics.push_back(
            {Code::StageConflict,
             Severity::Error,
             op.id,
             {},
             "this is needed per vertex (it moves the vertices, or is forced to the "
             "vertex stage) but reads a value that exists only per fragment: a texture, "
             "or the light's attenuation or shadow"});
    }
    for (int dep : op.deps) needVertex(ops, dep, diagnostics);
}

void needFragment(std::vector<Op>& ops, int index, Diagnostics& diagnostics) {
    Op& op = ops[static_cast<size_t>(index)];
    if (op.stage == Stage::Vertex && interpolable(op)) {
        op.interpolated = true;
        needVertex(ops, index, diagnostics);
        return;
    }
    if (op.inFragment) return;
    op.inFragment = true;
    for (int dep : op.deps) needFragment(ops, dep, diagnostics);
}

// Which keyword each op is emitted under, per stage: "" when any reader needs it always,
// a keyword K when it is read only by code that runs with K (a guarded built-in's inputs,
// and what only they read). Readers come after what they read, so one backward sweep.
void assignGuards(std::vector<Op>& ops, const std::vector<int>& fragmentRoots,
                  const std::vector<int>& vertexRoots) {
    const std::string kUnreached = "\x01";
    std::vector<std::string> fragment(ops.size(), kUnreached), vertex(ops.size(), kUnreached);
    auto meet = [&](std::string& into, const std::string& guard) {
        into = into == kUnreached || into == guard ? guard : std::string();
    };
    for (int r : fragmentRoots) meet(fragment[static_cast<size_t>(r)], "");
    for (int r : vertexRoots) meet(vertex[static_cast<size_t>(r)], "");
    for (int i = static_cast<int>(ops.size()) - 1; i >= 0; --i) {
        Op& op = ops[static_cast<size_t>(i)];
        std::string own = op.builtin && (op.light || !op.builtin->light) ? op.builtin->guard : "";
        auto passOn = [&](const std::string& g) { return g.empty() ? own : g; };
        std::string& f = fragment[static_cast<size_t>(i)];
        std::string& v = vertex[static_cast<size_t>(i)];
        // An interpolated value is written in the vertex stage when it is read.
        if (op.interpolated && f != kUnreached) meet(v, f);
        if (op.inFragment && f != kUnreached) {
            for (int dep : op.deps) meet(fragment[static_cast<size_t>(dep)], passOn(f));
        }
        if (op.inVertex && v != kUnreached) {
            for (int dep : op.deps) meet(vertex[static_cast<size_t>(dep)], passOn(v));
        }
    }
    for (size_t i = 0; i < ops.size(); ++i) {
        ops[i].fragmentGuard = fragment[i] == kUnreached ? "" : fragment[i];
        ops[i].vertexGuard = vertex[i] == kUnreached ? "" : vertex[i];
    }
}

// An interpolated unit vector is renormalized where a fragment reader wants it unit.
void markRenormalized(std::vector<Op>& ops) {
    for (const Op& reader : ops) {
        if (!reader.inFragment) continue;
        bool wantsUnit = !reader.builtin || reader.builtin->unitInputs;
        for (int dep : reader.deps) {
            Op& d = ops[static_cast<size_t>(dep)];
            if (d.interpolated && wantsUnit) d.renormalize = true;
        }
    }
}

}  // namespace

void place(std::vector<Op>& ops, Placement placement, Diagnostics& diagnostics) {
    for (Op& op : ops) {
        Reads reads;
        op.canVertex = !op.fragmentOnly;
        for (int dep : op.deps) {
            const Op& d = ops[static_cast<size_t>(dep)];
            if (d.stage == Stage::Fragment) reads.fragment = true;
            if (d.stage == Stage::Vertex) ++reads.varying;
            op.canVertex = op.canVertex && d.canVertex;
        }
        op.stage = stageOf(op, reads, placement);
        // Only a value that reads per-fragment work lands here with a forced vertex stage.
        if (op.stage == Stage::Fragment && op.forced == Stage::Vertex && op.node >= 0) {
            diagnostics.push_back(stageConflictWarning(op));
        }
    }
}

void schedule(BuiltPass& pass, Diagnostics& diagnostics) {
    for (int op : pass.vertexRoots) needVertex(pass.ops, op, diagnostics);
    if (pass.mode != Mode::ShadowCaster) {
        for (int op : pass.fragmentRoots) needFragment(pass.ops, op, diagnostics);
    }
    assignGuards(pass.ops, pass.fragmentRoots, pass.vertexRoots);
    markRenormalized(pass.ops);
}

}  // namespace loom::sg::compiler
