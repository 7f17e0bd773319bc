#include "engine/project.h"

#include <algorithm>
#include <mutex>

namespace loom {
namespace fs = std::filesystem;

namespace {

std::mutex gRootMutex;
fs::path gRootOverride;

// Where the system takes `path`: symlinks followed before any `..` after them is applied
// (`links/etc/../x` is `/x` when `links/etc` leads to /etc, not `links/x`).
fs::path resolved(const fs::path& path) {
    std::error_code ec;
    fs::path absolute = fs::absolute(path, ec);
    fs::path canonical = fs::weakly_canonical(absolute, ec);
    return ec ? absolute.lexically_normal() : canonical;
}

bool within(const fs::path& path, const fs::path& root) {
    fs::path relative = path.lexically_relative(root);
    return !relative.empty() && *relative.begin() != "..";
}

bool isAbsolute(std::string_view target) {
    bool drive = target.size() > 1 && target[1] == ':' &&
                 ((target[0] >= 'A' && target[0] <= 'Z') || (target[0] >= 'a' && target[0] <= 'z'));
    return target[0] == '/' || target[0] == '\\' || drive;
}

// The reference as a message may quote it: it comes from the referring file, inside the root.
std::string quoted(std::string_view target) {
    std::string text(target.substr(0, 200));
    for (char& c : text)
        if (static_cast<unsigned char>(c) < 32) c = '?';
    return "'" + text + (target.size() > 200 ? "...'" : "'");
}

// For a root that is only the referring file's folder: how to make a bigger project.
std::string markerHint(const fs::path& root) {
    std::error_code ec;
    {
        std::lock_guard<std::mutex> lock(gRootMutex);
        if (!gRootOverride.empty()) return "";
    }
    if (fs::exists(root / kProjectMarker, ec)) return "";
    return " (no " + std::string(kProjectMarker) +
           " above the file, so its folder is the root: put one in the project's top folder)";
}

ResolvedReference refuse(DiagnosticCode code, std::string why) {
    return {{}, code, std::move(why)};
}

}  // namespace

void setProjectRoot(const fs::path& root) {
    std::lock_guard<std::mutex> lock(gRootMutex);
    gRootOverride = root.empty() ? fs::path() : resolved(root);
}

fs::path projectRootOf(const fs::path& file) {
    {
        std::lock_guard<std::mutex> lock(gRootMutex);
        if (!gRootOverride.empty()) return gRootOverride;
    }
    std::error_code ec;
    fs::path folder = fs::absolute(file, ec).lexically_normal().parent_path();
    for (fs::path at = folder; !at.empty(); at = at.parent_path()) {
        if (fs::exists(at / kProjectMarker, ec)) return resolved(at);
        if (at == at.parent_path()) break;
    }
    return resolved(folder);
}

bool insideRoot(const fs::path& path, const fs::path& root) {
    return within(resolved(path), root);
}

std::string pathInProject(const fs::path& file) {
    fs::path path = resolved(file);
    fs::path root = projectRootOf(file);
    return within(path, root) ? path.lexically_relative(root).generic_string()
                              : path.filename().string();
}

ResolvedReference resolveReference(std::string_view target, const fs::path& referrer) {
    if (target.empty()) return {};
    if (std::any_of(target.begin(), target.end(),
                    [](char c) { return static_cast<unsigned char>(c) < 32; }))
        return refuse(DiagnosticCode::PathInvalid,
                      quoted(target) + " has a control character in its path");
    if (isAbsolute(target))
        return refuse(DiagnosticCode::PathAbsolute,
                      quoted(target) +
                          " is an absolute path: references are relative to the "
                          "referring file, inside the project");
    fs::path root = projectRootOf(referrer);
    fs::path path = (referrer.parent_path() / fs::path(target)).lexically_normal();
    if (insideRoot(path, root)) return {path.string(), std::nullopt, {}};
    std::error_code ec;
    bool symlink = within(fs::absolute(path, ec).lexically_normal(), root);
    return refuse(DiagnosticCode::PathOutsideProject,
                  quoted(target) + (symlink ? " is a symlink that leads out of" : " leaves") +
                      " the project root " + root.string() + markerHint(root));
}

bool checkOpenedFile(const std::string& path, std::vector<Diagnostic>& problems) {
    fs::path root = projectRootOf(path);
    if (insideRoot(path, root)) return true;
    problems.push_back(makeDiagnostic(DiagnosticCode::PathOutsideProject, Severity::Error, path, {},
                                      0, 0,
                                      "the file lies outside the project root " + root.string() +
                                          " (a symlink out of it, or --root elsewhere)"));
    return false;
}

TextSpot findString(std::string_view document, std::string_view text) {
    // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on `"\"" + std::string(text)`.
    std::string needle = "\"";
    needle.append(text).append("\"");
    size_t at = document.find(needle);
    if (at == std::string_view::npos) return {};
    size_t lineStart = document.rfind('\n', at);
    lineStart = lineStart == std::string_view::npos ? 0 : lineStart + 1;
    return {1 + int(std::count(document.begin(), document.begin() + long(at), '\n')),
            int(at - lineStart) + 2};
}

}  // namespace loom
