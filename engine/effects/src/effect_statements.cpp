// The one-line statements inside an effect file's blocks (effect_parser.h): render states
// (Blend, Cull, ZWrite, ZTest, ColorMask, Offset) and property lines, each checked against the
// words of the format (effect_vocabulary.h). A bad value is reported where it stands and the
// rest of its line skipped.
#include <algorithm>
#include <cstdint>
#include <string>

#include "effect_parser.h"
#include "effect_vocabulary.h"

namespace loom::effect_detail {

// [SECTION] Parser: render states
bool Parser::renderState(RenderState& s) {
    const Token& key = peek();
    if (key.kind != TokenKind::Ident || !isOneOf(key.text, kStateNames)) return false;
    next();
    if (iequals(key.text, "Blend")) {
        blend(key, s);
    } else if (iequals(key.text, "Cull")) {
        if (auto v = wordState(key, kCullModes)) s.cull = v;
    } else if (iequals(key.text, "ZWrite")) {
        if (auto v = wordState(key, kOnOff)) s.zWrite = v;
    } else if (iequals(key.text, "ZTest")) {
        if (auto v = wordState(key, kCompareFuncs)) s.zTest = v;
    } else if (iequals(key.text, "ColorMask")) {
        colorMask(key, s);
    } else {
        offset(key, s);
    }
    return true;
}

// The value after a state keyword, on the keyword's line.
const Token* Parser::stateValue(const Token& key, std::string_view expected) {
    const Token& v = peek();
    bool word = v.kind == TokenKind::Ident || v.kind == TokenKind::Number;
    if (word && v.line == key.line) return &next();
    error(DiagnosticCode::EffectBadStateValue, here(key.line),
          std::string(key.text) + " needs " + std::string(expected));
    skipStatement(key.line);
    return nullptr;
}

template <class T, size_t N>
std::optional<T> Parser::wordState(const Token& key, const Named<T> (&table)[N]) {
    std::string names = listNames(table);
    const Token* v = stateValue(key, "one of " + names);
    if (!v) return std::nullopt;
    std::optional<T> value = lookup(table, v->text);
    if (!value) {
        error(DiagnosticCode::EffectBadStateValue, *v,
              quote(v->text) + " is not a " + std::string(key.text) + " value; expected " + names);
        skipStatement(key.line);
    }
    return value;
}

// `Blend Off` or `Blend <src> <dst>`.
void Parser::blend(const Token& key, RenderState& s) {
    const Token* src = stateValue(key, "Off or two blend factors");
    if (!src) return;
    if (iequals(src->text, "Off")) {
        s.blend = BlendMode{};
        return;
    }
    std::optional<BlendFactor> from = blendFactor(key, *src);
    const Token* dst = from ? stateValue(key, "two blend factors: Blend <src> <dst>") : nullptr;
    std::optional<BlendFactor> to = dst ? blendFactor(key, *dst) : std::nullopt;
    if (from && to) s.blend = BlendMode{true, *from, *to};
}

std::optional<BlendFactor> Parser::blendFactor(const Token& key, const Token& t) {
    std::optional<BlendFactor> f = lookup(kBlendFactors, t.text);
    if (f) return f;
    error(DiagnosticCode::EffectBadStateValue, t,
          quote(t.text) + " is not a blend factor; expected " + listNames(kBlendFactors));
    skipStatement(key.line);
    return std::nullopt;
}

// `ColorMask 0` or any of the letters R G B A, once each.
void Parser::colorMask(const Token& key, RenderState& s) {
    const Token* v = stateValue(key, "0 or channel letters such as RGB");
    if (!v) return;
    uint8_t mask = 0;
    bool ok = v->text == "0";
    for (size_t i = 0; !ok && i < v->text.size(); ++i) {
        size_t bit = std::string_view("rgba").find(lowerAscii(v->text[i]));
        if (bit == std::string_view::npos || (mask & (1u << bit))) break;
        mask = uint8_t(mask | (1u << bit));
        ok = i + 1 == v->text.size();
    }
    if (ok) {
        s.colorMask = mask;
        return;
    }
    error(DiagnosticCode::EffectBadStateValue, *v,
          quote(v->text) + " is not a ColorMask; expected 0 or letters from RGBA, each once");
    skipStatement(key.line);
}

// `Offset <factor>, <units>`.
void Parser::offset(const Token& key, RenderState& s) {
    const Token* factor = take(TokenKind::Number, key.line);
    const Token* units =
        factor && take(',', key.line) ? take(TokenKind::Number, key.line) : nullptr;
    std::optional<float> f = factor ? toFloat(factor->text) : std::nullopt;
    std::optional<float> u = units ? toFloat(units->text) : std::nullopt;
    if (f && u) {
        s.offset = glm::vec2(*f, *u);
        return;
    }
    error(DiagnosticCode::EffectBadStateValue, here(key.line),
          "Offset needs two numbers: Offset <factor>, <units>");
    skipStatement(key.line);
}

// [SECTION] Parser: property lines
void Parser::property(Effect& fx) {
    int line = peek().line;
    std::optional<Property> p = propertyLine();
    if (p && peek().line == line && !peek().is('}') && peek().kind != TokenKind::End) {
        error(DiagnosticCode::EffectBadProperty, peek(), "unexpected text after the property");
        p.reset();
    }
    skipStatement(line);
    if (!p) return;
    if (fx.findProperty(p->name)) {
        return error(DiagnosticCode::EffectDuplicateProperty, p->where,
                     "property " + quote(p->name) + " is declared twice");
    }
    fx.properties.push_back(std::move(*p));
}

// `_Name ("Display Name", Type) = default`, on one line.
std::optional<Property> Parser::propertyLine() {
    const Token& name = next();
    int line = name.line;
    if (name.kind != TokenKind::Ident || isDigit(name.text[0]))
        return malformed(line,
                         "expected a property such as _Color (\"Color\", Color) = (1, 1, 1, 1)");
    Property p;
    p.name = name.text;
    p.where = where(name);
    if (!take('(', line)) return malformed(line, "expected '(' after the property name");
    const Token* display = take(TokenKind::String, line);
    if (!display) return malformed(line, "expected the display name in quotes");
    p.displayName = display->text;
    if (!take(',', line)) return malformed(line, "expected ',' after the display name");
    if (!propertyType(p, line)) return std::nullopt;
    if (!take(')', line)) return malformed(line, "expected ')' after the property type");
    if (!take('=', line)) return malformed(line, "expected '=' and a default value");
    if (!propertyDefault(p, line)) return std::nullopt;
    return p;
}

std::optional<Property> Parser::malformed(int line, std::string message) {
    error(DiagnosticCode::EffectBadProperty, here(line), std::move(message));
    return std::nullopt;
}

bool Parser::propertyType(Property& p, int line) {
    const Token* t = take(TokenKind::Ident, line);
    std::optional<PropertyType> type = t ? lookup(kPropertyTypes, t->text) : std::nullopt;
    if (!type) {
        std::string what =
            t ? "unknown property type " + quote(t->text) : "expected a property type";
        error(DiagnosticCode::EffectBadPropertyType, t ? *t : here(line),
              what + "; expected Float, Int, Range(min, max), Color, Vector, 2D or Cube");
        return false;
    }
    p.type = *type;
    return p.type != PropertyType::Range || rangeArguments(p, *t, line);
}

bool Parser::rangeArguments(Property& p, const Token& type, int line) {
    const Token* lo = take('(', line) ? take(TokenKind::Number, line) : nullptr;
    const Token* hi = lo && take(',', line) ? take(TokenKind::Number, line) : nullptr;
    std::optional<float> a = lo ? toFloat(lo->text) : std::nullopt;
    std::optional<float> b = hi ? toFloat(hi->text) : std::nullopt;
    if (!a || !b || !take(')', line) || *a > *b) {
        error(DiagnosticCode::EffectBadPropertyType, type,
              "Range needs two numbers, the smaller first: Range(min, max)");
        return false;
    }
    p.rangeMin = *a;
    p.rangeMax = *b;
    return true;
}

bool Parser::propertyDefault(Property& p, int line) {
    switch (p.type) {
        case PropertyType::Float:
        case PropertyType::Range: return numberDefault(p, line);
        case PropertyType::Color: return tupleDefault(p, line, 3, 4);
        case PropertyType::Vector: return tupleDefault(p, line, 2, 4);
        case PropertyType::Texture2D:
        case PropertyType::Cube: return textureDefault(p, line);
    }
    return false;
}

bool Parser::numberDefault(Property& p, int line) {
    const Token* t = take(TokenKind::Number, line);
    std::optional<float> v = t ? toFloat(t->text) : std::nullopt;
    if (!v) {
        error(DiagnosticCode::EffectBadPropertyDefault, t ? *t : here(line),
              "property " + quote(p.name) + " needs a number as its default");
        return false;
    }
    p.value = glm::vec4(*v, 0.0f, 0.0f, 0.0f);
    return true;
}

// `(x, y[, z[, w]])`; a Color without alpha gets alpha 1, a Vector's missing parts are 0.
bool Parser::tupleDefault(Property& p, int line, size_t fewest, size_t most) {
    const Token* open = take('(', line);
    std::vector<float> values;
    for (bool more = open != nullptr; more; more = take(',', line) != nullptr) {
        const Token* t = take(TokenKind::Number, line);
        std::optional<float> v = t ? toFloat(t->text) : std::nullopt;
        if (!v) {
            error(DiagnosticCode::EffectBadPropertyDefault, here(line),
                  "expected a number in the default of " + quote(p.name));
            return false;
        }
        values.push_back(*v);
    }
    if (!open || !take(')', line) || values.size() < fewest || values.size() > most) {
        error(DiagnosticCode::EffectBadPropertyDefault, open ? *open : here(line),
              "the default of " + quote(p.name) + " is " + std::to_string(fewest) + " to " +
                  std::to_string(most) + " numbers in parentheses, e.g. (1, 1, 1, 1)");
        return false;
    }
    p.value = glm::vec4(0.0f, 0.0f, 0.0f, p.type == PropertyType::Color ? 1.0f : 0.0f);
    for (size_t i = 0; i < values.size(); ++i) p.value[int(i)] = values[i];
    return true;
}

// `"white"`, `"black"`, `"gray"` or `"bump"`, optionally followed by `{}`.
bool Parser::textureDefault(Property& p, int line) {
    const Token* t = take(TokenKind::String, line);
    bool known = t && std::find(std::begin(kTextureDefaults), std::end(kTextureDefaults),
                                t->text) != std::end(kTextureDefaults);
    if (!known) {
        error(DiagnosticCode::EffectBadPropertyDefault, t ? *t : here(line),
              "texture " + quote(p.name) + " needs \"white\", \"black\", \"gray\" or \"bump\"");
        return false;
    }
    p.texture = t->text;
    if (const Token* open = take('{', line)) skipBlock(*open);
    return true;
}

}  // namespace loom::effect_detail
