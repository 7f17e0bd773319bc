#include "shadergraph/diagnostics.h"

#include <algorithm>
#include <array>

namespace loom::sg {
namespace {

constexpr std::array kCodeNames = {
#define LOOM_SG_X(name, text) std::string_view(text),
    LOOM_SG_DIAGNOSTIC_CODES(LOOM_SG_X)
#undef LOOM_SG_X
};

std::string_view severityName(Severity severity) {
    switch (severity) {
        case Severity::Error: return "error";
        case Severity::Warning: return "warning";
        case Severity::Note: return "note";
    }
    return "error";
}

}  // namespace

std::string_view codeName(Code code) {
    return kCodeNames[static_cast<size_t>(code)];
}

bool codeFromName(std::string_view name, Code& code) {
    auto it = std::find(kCodeNames.begin(), kCodeNames.end(), name);
    if (it == kCodeNames.end()) return false;
    code = static_cast<Code>(it - kCodeNames.begin());
    return true;
}

std::string Diagnostic::format() const {
    std::string out(severityName(severity));
    out += ": ";
    if (node != kNoNode) out += "node " + std::to_string(node) + " ";
    if (!slot.empty()) out += "slot '" + slot + "' ";
    if (node != kNoNode || !slot.empty()) out.replace(out.size() - 1, 1, ": ");
    out += message + " [" + std::string(codeName(code)) + "]";
    return out;
}

bool hasErrors(const Diagnostics& diagnostics) {
    return std::any_of(diagnostics.begin(), diagnostics.end(),
                       [](const Diagnostic& d) { return d.severity == Severity::Error; });
}

bool hasCode(const Diagnostics& diagnostics, Code code) {
    return std::any_of(diagnostics.begin(), diagnostics.end(),
                       [code](const Diagnostic& d) { return d.code == code; });
}

}  // namespace loom::sg
