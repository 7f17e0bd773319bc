#pragma once
// The placeholder syntax of GLSL snippets ({Port}, {Port.type}, {Setting}, $builtin).
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "shadergraph/library.h"

namespace loom::sg {

// Every "{name}" or "{name.type}" in `text` whose name looks like a port or setting name
// (letters, digits, spaces, '_' and '-'), in order. Other braces are GLSL.
struct Placeholder {
    std::string name;
    bool typeOf = false;  // {name.type}
    size_t begin = 0;     // of the '{'
    size_t end = 0;       // past the '}'
};
std::vector<Placeholder> placeholders(std::string_view text);

// Every "$name" in `text`.
std::vector<std::string> builtinReferences(std::string_view text);

// The first preprocessor directive (#include, #version, ...) in user GLSL, or "".
std::string glslDirectiveIn(std::string_view code);

// The text of a setting's value as snippets see it.
std::string settingText(const Value& value);
// `text` with every {Setting} of `settings` replaced by its text.
std::string substituteSettings(std::string_view text, const Settings& settings);

}  // namespace loom::sg
