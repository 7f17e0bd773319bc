#include "engine/diagnostics.h"

#include <algorithm>

namespace loom {

std::string_view codeName(DiagnosticCode code) {
    switch (code) {
#define LOOM_X(name, text) \
    case DiagnosticCode::name: return text;
        LOOM_DIAGNOSTIC_CODES(LOOM_X)
#undef LOOM_X
    }
    return "unknown";
}

bool hasErrors(const std::vector<Diagnostic>& diagnostics) {
    return std::any_of(diagnostics.begin(), diagnostics.end(),
                       [](const Diagnostic& d) { return d.severity == Severity::Error; });
}

std::string_view severityName(Severity s) {
    switch (s) {
        case Severity::Error: return "error";
        case Severity::Warning: return "warning";
        case Severity::Note: return "note";
    }
    return "error";
}

// "node 7 'Multiply' slot 'A': ", as the shader graph says it (its title added), or "".
static std::string originPrefix(const DiagnosticOrigin& origin) {
    std::string out;
    if (origin.node != 0) out += "node " + std::to_string(origin.node) + " ";
    if (origin.node != 0 && !origin.nodeTitle.empty()) out += "'" + origin.nodeTitle + "' ";
    if (!origin.slot.empty()) out += "slot '" + origin.slot + "' ";
    if (!out.empty()) out.replace(out.size() - 1, 1, ": ");
    return out;
}

std::string Diagnostic::format() const {
    std::string out = where.file.empty() ? std::string("<input>") : where.file;
    // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on `":" + std::to_string(n)`.
    if (where.line > 0) out.append(":").append(std::to_string(where.line));
    if (where.line > 0 && where.column > 0) out.append(":").append(std::to_string(where.column));
    out += ": ";
    out += severityName(severity);
    out += ": " + originPrefix(origin) + message;
    if (!origin.code.empty()) out += " [" + origin.code + "]";
    out += " [" + std::string(codeName(code)) + "]";
    if (!sourceLine.empty()) {
        std::string caret(where.column > 1 ? where.column - 1 : 0, ' ');
        // Keep tabs so the caret lines up under the quoted text.
        for (size_t i = 0; i < caret.size() && i < sourceLine.size(); ++i)
            if (sourceLine[i] == '\t') caret[i] = '\t';
        out += "\n    " + sourceLine + "\n    " + caret + "^";
    }
    return out;
}

Diagnostic makeDiagnostic(DiagnosticCode code, Severity severity, std::string_view file,
                          std::string_view text, int line, int column, std::string message) {
    Diagnostic d{code, severity, {std::string(file), line, column}, std::move(message), {}};
    if (line <= 0) return d;
    size_t start = 0;
    for (int l = 1; l < line && start != std::string_view::npos; ++l) {
        start = text.find('\n', start);
        if (start != std::string_view::npos) ++start;
    }
    if (start == std::string_view::npos || start > text.size()) return d;
    size_t end = text.find('\n', start);
    std::string_view quoted = text.substr(start, end == std::string_view::npos ? end : end - start);
    if (!quoted.empty() && quoted.back() == '\r') quoted.remove_suffix(1);
    d.sourceLine = std::string(quoted.substr(0, 200));
    return d;
}

}  // namespace loom
