#include "engine/content_file.h"

#include <unistd.h>

#include <atomic>
#include <fstream>

namespace loom {
namespace fs = std::filesystem;

bool writeFileAtomically(const fs::path& path, std::string_view text) {
    static std::atomic<unsigned> calls{0};
    fs::path temporary = path;
    temporary += ".tmp" + std::to_string(getpid()) + "-" + std::to_string(++calls);
    {
        std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
        if (!out.write(text.data(), std::streamsize(text.size())) || !out.flush()) {
            std::error_code ignored;
            fs::remove(temporary, ignored);
            return false;
        }
    }
    std::error_code ec;
    fs::rename(temporary, path, ec);
    return !ec;
}

std::optional<std::string> readContentFile(const fs::path& path, size_t maxBytes,
                                           std::string_view what,
                                           std::vector<Diagnostic>& problems) {
    auto fail = [&](DiagnosticCode code, std::string message) {
        problems.push_back(
            makeDiagnostic(code, Severity::Error, path.string(), {}, 0, 0, std::move(message)));
        return std::nullopt;
    };
    std::error_code ec;
    if (!fs::exists(path, ec))
        return fail(DiagnosticCode::FileNotFound, "no such " + std::string(what));
    if (!fs::is_regular_file(path, ec))
        return fail(DiagnosticCode::FileUnreadable, "the " + std::string(what) + " is not a file");
    uintmax_t size = fs::file_size(path, ec);
    if (!ec && size > maxBytes)
        return fail(DiagnosticCode::LimitFileSize,
                    "the " + std::string(what) + " is " + std::to_string(size >> 20) +
                        " MiB; the limit is " + std::to_string(maxBytes >> 20) + " MiB");
    std::ifstream in(path, std::ios::binary);
    if (ec || !in)
        return fail(DiagnosticCode::FileUnreadable, "cannot read the " + std::string(what));
    std::string bytes(size_t(size), '\0');
    in.read(bytes.data(), std::streamsize(size));
    if (in.bad())
        return fail(DiagnosticCode::FileUnreadable, "cannot read the " + std::string(what));
    bytes.resize(size_t(in.gcount()));
    return bytes;
}

std::optional<TextPosition> jsonTooDeep(std::string_view text, int maxDepth) {
    TextPosition at;
    int depth = 0;
    bool inString = false, escaped = false;
    for (char c : text) {
        if (inString) {
            inString = escaped || c != '"';
            escaped = !escaped && c == '\\';
        } else if (c == '"') {
            inString = true;
        } else if (c == '[' || c == '{') {
            if (++depth > maxDepth) return at;
        } else if (c == ']' || c == '}') {
            --depth;
        }
        if (c == '\n') {
            ++at.line;
            at.column = 1;
        } else {
            ++at.column;
        }
    }
    return std::nullopt;
}

}  // namespace loom
