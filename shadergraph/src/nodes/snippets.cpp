#include "nodes/snippets.h"

#include <cctype>
#include <cstdio>

namespace loom::sg {
namespace {

bool nameChar(char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == ' ' || c == '_' || c == '-';
}

}  // namespace

std::vector<Placeholder> placeholders(std::string_view text) {
    std::vector<Placeholder> found;
    for (size_t i = 0; i < text.size(); ++i) {
        if (text[i] != '{') continue;
        size_t j = i + 1;
        while (j < text.size() && nameChar(text[j])) ++j;
        if (j == i + 1 || !std::isalpha(static_cast<unsigned char>(text[i + 1]))) continue;
        Placeholder p{std::string(text.substr(i + 1, j - i - 1)), false, i, 0};
        if (text.substr(j, 5) == ".type") {
            p.typeOf = true;
            j += 5;
        }
        if (j >= text.size() || text[j] != '}') continue;
        p.end = j + 1;
        found.push_back(std::move(p));
        i = j;
    }
    return found;
}

std::vector<std::string> builtinReferences(std::string_view text) {
    std::vector<std::string> names;
    for (size_t i = 0; i < text.size(); ++i) {
        if (text[i] != '$') continue;
        size_t j = i + 1;
        while (j < text.size() &&
               (std::isalnum(static_cast<unsigned char>(text[j])) || text[j] == '_')) {
            ++j;
        }
        names.emplace_back(text.substr(i + 1, j - i - 1));
        i = j - 1;
    }
    return names;
}

std::string glslDirectiveIn(std::string_view code) {
    for (const char* word : {"#include", "#version", "#extension", "#pragma", "#line"}) {
        if (code.find(word) != std::string_view::npos) return word;
    }
    return "";
}

std::string settingText(const Value& value) {
    if (auto* s = std::get_if<std::string>(&value)) return *s;
    if (auto* b = std::get_if<bool>(&value)) return *b ? "true" : "false";
    if (auto* d = std::get_if<double>(&value)) {
        char buffer[32];
        std::snprintf(buffer, sizeof buffer, "%.9g", *d);
        return buffer;
    }
    return formatValue(value);
}

std::string substituteSettings(std::string_view text, const Settings& settings) {
    std::string out;
    size_t at = 0;
    for (const auto& p : placeholders(text)) {
        auto it = settings.find(p.name);
        if (it == settings.end() || p.typeOf) continue;
        out.append(text.substr(at, p.begin - at));
        out += settingText(it->second);
        at = p.end;
    }
    out.append(text.substr(at));
    return out;
}

}  // namespace loom::sg
