// Interpolator packing, the compiler's fourth phase (compiler.h; thesis fig. 5.5): takes a
// scheduled pass and gives its interpolants (the values computed per vertex and read per
// fragment) with their vec4 slots, first fit, largest first, so values share a vec4 where
// they fit; a value never spans two slots. Matrices cross as they are (loom_m0, one slot per
// column) after the packed vectors (loom_v0 ...). More slots than fit between the stages is
// an error on every node that feeds them.
#include <algorithm>

#include "compiler/compiler_internal.h"

namespace loom::sg::compiler {
namespace {

// Returns the vec4 slots the vectors use; matrices get `slot` = their index among matrices.
int pack(std::vector<Interpolant>& values) {
    std::vector<size_t> order;
    int matrices = 0;
    for (size_t i = 0; i < values.size(); ++i) {
        if (isMatrix(values[i].type)) {
            values[i].slot = matrices++;
        } else {
            order.push_back(i);
        }
    }
    // Values under a keyword get slots of their own, after the others: a slot is declared
    // under one keyword or none.
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
        if (values[a].guard != values[b].guard) return values[a].guard < values[b].guard;
        return componentCount(values[a].type) > componentCount(values[b].type);
    });
    std::vector<int> fill;
    std::vector<std::string> guards;
    for (size_t i : order) {
        int n = componentCount(values[i].type);
        size_t slot = 0;
        while (slot < fill.size() && (fill[slot] + n > 4 || guards[slot] != values[i].guard)) {
            ++slot;
        }
        if (slot == fill.size()) guards.push_back(values[i].guard);
        if (slot == fill.size()) fill.push_back(0);
        values[i].slot = static_cast<int>(slot);
        values[i].offset = fill[slot];
        fill[slot] += n;
    }
    return static_cast<int>(fill.size());
}

std::vector<Interpolant> interpolantsOf(const std::vector<Op>& ops) {
    std::vector<Interpolant> interpolants;
    for (const Op& op : ops) {
        if (!op.interpolated) continue;
        for (const auto& v : op.variables) {
            interpolants.push_back(
                {v.name, v.type, v.normalized && op.renormalize, 0, 0, op.id, op.fragmentGuard});
        }
    }
    return interpolants;
}

void reportTooMany(const BuiltPass& pass, int maxInterpolators, Diagnostics& diagnostics) {
    std::set<NodeId> nodes;
    for (const auto& i : pass.interpolants) nodes.insert(i.node);
    for (NodeId node : nodes) {
        diagnostics.push_back(
            {Code::Interpolators,
             Severity::Error,
             node,
             {},
             std::to_string(pass.slots) +
                 " vec4 interpolators are needed between the vertex "
                 "and the fragment stage and " +
                 std::to_string(maxInterpolators) +
                 " fit: force some of the nodes that feed them to the fragment stage"});
    }
}

}  // namespace

void packInterpolants(BuiltPass& pass, int maxInterpolators, Diagnostics& diagnostics) {
    pass.interpolants = interpolantsOf(pass.ops);
    pass.vectorSlots = pack(pass.interpolants);
    pass.slots = pass.vectorSlots;
    for (const auto& i : pass.interpolants) {
        if (isMatrix(i.type)) pass.slots += i.type == SlotType::Mat3 ? 3 : 4;
    }
    if (pass.slots > maxInterpolators) reportTooMany(pass, maxInterpolators, diagnostics);
}

}  // namespace loom::sg::compiler
