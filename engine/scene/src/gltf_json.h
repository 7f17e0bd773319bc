#pragma once
// glTF JSON as Loom reads it back and writes it (docs/scene-files.md): keys in the source's
// order, and every number with a fraction or an exponent kept as the text it was read from,
// so that a document written unchanged is the source byte for byte.
//
// Such a number lives in the tree as a *number text* (a binary value of subtype
// kNumberText: glTF JSON has no binary values, so nothing else looks like one). Read it
// with numberValue(); write a changed float with floatNumber().
//
//     std::string why;
//     auto doc = loom::gltfjson::parse(text, why);
//     (*doc)["nodes"][0]["translation"][0] = loom::gltfjson::floatNumber(2.5f);
//     std::optional<std::string> out = loom::gltfjson::write(*doc, why);
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace loom::gltfjson {

using Json = nlohmann::ordered_json;

constexpr std::uint64_t kNumberText = 0x4e;  // 'N'

// The document, or nullopt with `why` (not JSON; nested deeper than `maxDepth`).
std::optional<Json> parse(std::string_view text, std::string& why, int maxDepth = 64);

// The canonical layout: one-space indents, `"key": value`, one member or element a line;
// an array of numbers only on one line as `[1.0, 2, 3.5]`; empty ones as `[]` and `{}`;
// strings as UTF-8 with only `"`, `\` and control characters escaped; a newline at the end.
// nullopt with `why` (naming the JSON pointer) for a value JSON cannot hold: a non-finite
// number, a string that is not UTF-8.
std::optional<std::string> write(const Json& document, std::string& why);

// The shortest text that reads back as `value` (a float32), laid out as make_scenes.py's
// Python lays out numbers: "0.5", "2.0", "1e-05", "1.5e+20".
std::string floatText(float value);
Json floatNumber(float value);

// A number, or a number text; nullopt for anything else.
std::optional<double> numberValue(const Json& value);
bool isNumber(const Json& value);

// `value` when it is a whole number from 0 up, else -1: what a glTF index is.
long long indexValue(const Json& value);

}  // namespace loom::gltfjson
