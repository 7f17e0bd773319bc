#pragma once
// Optimisation of the compile graph before emission: transforms that cancel are removed,
// nodes whose inputs are all constants fold into a constant, and nodes that compute the same
// thing from the same inputs are shared. Readers are rewired; the nodes left behind are simply
// not reached from the root any more.
#include <optional>
#include <vector>

#include "shadergraph/compile_graph.h"

namespace loom::sg {

struct OptimiseReport {
    int cancelledTransforms = 0;
    int foldedNodes = 0;
    int sharedNodes = 0;
};

OptimiseReport optimise(CompileGraph& graph);

// The value of a constant node's output, if `type` with these constant inputs folds (an
// explicit table of the math, channel and input nodes). Exposed for tests.
std::optional<std::vector<double>> foldOutput(const CompileNode& node, const std::string& output);

}  // namespace loom::sg
