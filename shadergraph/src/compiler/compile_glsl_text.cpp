// GLSL text helpers that more than one phase of the compiler writes with: number literals
// (pass building's constants, the writer's Properties block) and snippets cut into lines.
#include <cmath>
#include <cstdio>
#include <sstream>

#include "compiler/compiler_internal.h"

namespace loom::sg::compiler {

std::string number(double v) {
    if (v == std::floor(v) && std::abs(v) < 1e7) {
        char buffer[32];
        std::snprintf(buffer, sizeof buffer, "%.1f", v);
        return buffer;
    }
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.9g", v);
    std::string text = buffer;
    if (text.find_first_of(".e") == std::string::npos) text += ".0";
    return text;
}

std::vector<std::string> splitLines(const std::string& text) {
    std::vector<std::string> lines;
    std::stringstream stream(text);
    std::string line;
    while (std::getline(stream, line)) lines.push_back(line);
    return lines;
}

}  // namespace loom::sg::compiler
