#pragma once
// Private to the effect parser (effect_parser.h): the words of the effect format (states,
// factors, queues, property types) and how values are read. docs/effect-files.md lists the
// same words.
#include <algorithm>
#include <charconv>
#include <optional>
#include <string>
#include <string_view>

#include "effect_lexer.h"
#include "effect_program.h"
#include "engine/effect.h"

namespace loom::effect_detail {

template <class T>
struct Named {
    std::string_view name;
    T value;
};

inline constexpr Named<BlendFactor> kBlendFactors[] = {
    {"Zero", BlendFactor::Zero},         {"One", BlendFactor::One},
    {"SrcColor", BlendFactor::SrcColor}, {"OneMinusSrcColor", BlendFactor::OneMinusSrcColor},
    {"SrcAlpha", BlendFactor::SrcAlpha}, {"OneMinusSrcAlpha", BlendFactor::OneMinusSrcAlpha},
    {"DstColor", BlendFactor::DstColor}, {"OneMinusDstColor", BlendFactor::OneMinusDstColor},
    {"DstAlpha", BlendFactor::DstAlpha}, {"OneMinusDstAlpha", BlendFactor::OneMinusDstAlpha},
};
inline constexpr Named<CullMode> kCullModes[] = {
    {"Back", CullMode::Back}, {"Front", CullMode::Front}, {"Off", CullMode::Off}};
inline constexpr Named<bool> kOnOff[] = {{"On", true}, {"Off", false}};
inline constexpr Named<CompareFunc> kCompareFuncs[] = {
    {"Less", CompareFunc::Less},       {"LEqual", CompareFunc::LEqual},
    {"Equal", CompareFunc::Equal},     {"GEqual", CompareFunc::GEqual},
    {"Greater", CompareFunc::Greater}, {"NotEqual", CompareFunc::NotEqual},
    {"Always", CompareFunc::Always},   {"Never", CompareFunc::Never},
};
inline constexpr Named<LightMode> kLightModes[] = {{"Always", LightMode::Always},
                                                   {"Base", LightMode::Base},
                                                   {"Light", LightMode::Light},
                                                   {"ShadowCaster", LightMode::ShadowCaster}};
inline constexpr Named<int> kQueues[] = {{"Background", 1000},
                                         {"Geometry", 2000},
                                         {"AlphaTest", 2450},
                                         {"Transparent", 3000},
                                         {"Overlay", 4000}};
inline constexpr Named<PropertyType> kPropertyTypes[] = {
    {"Float", PropertyType::Float},   {"Int", PropertyType::Float},
    {"Range", PropertyType::Range},   {"Color", PropertyType::Color},
    {"Vector", PropertyType::Vector}, {"2D", PropertyType::Texture2D},
    {"Cube", PropertyType::Cube},
};
inline constexpr std::string_view kTextureDefaults[] = {"white", "black", "gray", "bump"};
inline constexpr std::string_view kStateNames[] = {"Blend", "Cull",      "ZWrite",
                                                   "ZTest", "ColorMask", "Offset"};
inline constexpr std::string_view kBlockWords[] = {"Shader", "Properties", "Category", "SubShader",
                                                   "Pass",   "Fallback",   "Tags",     "Name"};

// Case-insensitive, as every keyword of the format.
template <class T, size_t N>
std::optional<T> lookup(const Named<T> (&table)[N], std::string_view word) {
    for (const Named<T>& n : table)
        if (iequals(n.name, word)) return n.value;
    return std::nullopt;
}

template <class T, size_t N>
std::string listNames(const Named<T> (&table)[N]) {
    std::string out;
    for (const Named<T>& n : table) out += (out.empty() ? "" : ", ") + std::string(n.name);
    return out;
}

template <size_t N>
bool isOneOf(std::string_view word, const std::string_view (&words)[N]) {
    return std::any_of(std::begin(words), std::end(words),
                       [&](std::string_view w) { return iequals(w, word); });
}

inline bool isWord(const Token& t, std::string_view word) {
    return t.kind == TokenKind::Ident && iequals(t.text, word);
}

// Built by appending: GCC 12 warns falsely (-Wrestrict) on "'" + std::string(s) when inlined.
inline std::string quote(std::string_view s) {
    std::string quoted;
    quoted.reserve(s.size() + 2);
    quoted += '\'';
    quoted += s;
    quoted += '\'';
    return quoted;
}

inline std::optional<float> toFloat(std::string_view text) {
    if (!text.empty() && text[0] == '+') text.remove_prefix(1);
    float value = 0.0f;
    auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
    return value;
}

// "Geometry", "Transparent+1", "Overlay - 10"; names are case-sensitive tag values.
inline std::optional<int> parseQueue(std::string_view value) {
    size_t nameEnd = 0;
    while (nameEnd < value.size() && isAsciiLetter(value[nameEnd])) ++nameEnd;
    auto base = std::find_if(std::begin(kQueues), std::end(kQueues), [&](const Named<int>& q) {
        return q.name == value.substr(0, nameEnd);
    });
    if (base == std::end(kQueues)) return std::nullopt;
    size_t i = skipBlanks(value, nameEnd);
    if (i == value.size()) return base->value;
    char sign = value[i];
    size_t digits = skipBlanks(value, i + 1), end = digits;
    while (end < value.size() && isDigit(value[end])) ++end;
    if ((sign != '+' && sign != '-') || end == digits || end - digits > 6 ||
        skipBlanks(value, end) != value.size())
        return std::nullopt;
    int offset = 0;
    std::from_chars(value.data() + digits, value.data() + end, offset);
    return base->value + (sign == '+' ? offset : -offset);
}

}  // namespace loom::effect_detail
