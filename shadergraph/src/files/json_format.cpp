// Canonical JSON text: the same value always gives the same bytes. Objects and arrays that
// hold little (nesting depth <= 2) and fit in 100 columns stay on one line; the rest open
// one entry per line, so a graph's node is a block and a change to it a small diff.
#include <nlohmann/json.hpp>

#include "shadergraph/material_file.h"

namespace loom::sg {
namespace {

using Json = nlohmann::ordered_json;
constexpr size_t kWidth = 100;

int depth(const Json& value) {
    if (!value.is_structured()) return 0;
    int deepest = 0;
    for (const auto& child : value) deepest = std::max(deepest, depth(child));
    return deepest + 1;
}

std::string compact(const Json& value) {
    if (!value.is_structured()) return value.dump();
    bool object = value.is_object();
    std::string out = object ? "{" : "[";
    bool first = true;
    for (auto it = value.begin(); it != value.end(); ++it) {
        if (!first) out += ", ";
        first = false;
        if (object) out += Json(it.key()).dump() + ": ";
        out += compact(*it);
    }
    return out + (object ? "}" : "]");
}

void write(const Json& value, size_t indent, size_t used, std::string& out) {
    if (!value.is_structured() || value.empty()) {
        out += compact(value);
        return;
    }
    if (depth(value) <= 2) {
        std::string line = compact(value);
        if (used + line.size() <= kWidth) {
            out += line;
            return;
        }
    }
    bool object = value.is_object();
    std::string pad(indent + 2, ' ');
    out += object ? "{\n" : "[\n";
    size_t i = 0;
    for (auto it = value.begin(); it != value.end(); ++it, ++i) {
        out += pad;
        size_t start = out.size();
        if (object) out += Json(it.key()).dump() + ": ";
        write(*it, indent + 2, pad.size() + (out.size() - start) + 1, out);
        out += i + 1 < value.size() ? ",\n" : "\n";
    }
    out += std::string(indent, ' ') + (object ? "}" : "]");
}

}  // namespace

std::string formatJson(const nlohmann::ordered_json& value) {
    std::string out;
    write(value, 0, 0, out);
    return out + "\n";
}

}  // namespace loom::sg
