// Effect-file parser: a recursive-descent reader over on-demand tokens (effect_lexer.h), with
// programs expanded by effect_program.h. Every problem is collected; after one, the reader
// skips to the end of the line or the matching '}' and goes on.
#include <algorithm>
#include <deque>
#include <filesystem>

#include "engine/content_file.h"
#include "effect_lexer.h"
#include "effect_program.h"
#include "effect_vocabulary.h"
#include "engine/effect.h"
#include "engine/engine_files.h"
#include "engine/limits.h"
#include "engine/project.h"

namespace loom {

// [SECTION] Public helpers
RenderState RenderState::inheriting(const RenderState& outer) const {
    RenderState s = *this;
    if (!s.blend) s.blend = outer.blend;
    if (!s.cull) s.cull = outer.cull;
    if (!s.zWrite) s.zWrite = outer.zWrite;
    if (!s.zTest) s.zTest = outer.zTest;
    if (!s.colorMask) s.colorMask = outer.colorMask;
    if (!s.offset) s.offset = outer.offset;
    return s;
}

const Property* Effect::findProperty(std::string_view propertyName) const {
    for (const Property& p : properties)
        if (p.name == propertyName) return &p;
    return nullptr;
}

namespace effect_detail {
namespace {

// [SECTION] Parser
constexpr size_t kMaxNesting = 64;

enum class Scope { Shader, Properties, Category, SubShader, Pass, Tags };

std::string_view scopeName(Scope scope) {
    switch (scope) {
        case Scope::Shader: return "Shader";
        case Scope::Properties: return "Properties";
        case Scope::Category: return "Category";
        case Scope::SubShader: return "SubShader";
        case Scope::Pass: return "Pass";
        case Scope::Tags: return "Tags";
    }
    return "block";
}

// What each block holds; a statement that belongs only to an enclosing block means the
// current block's '}' is missing.
bool holds(Scope scope, const Token& t) {
    if (t.kind == TokenKind::Program) return scope == Scope::Pass;
    if (t.kind != TokenKind::Ident) return false;
    bool state = isOneOf(t.text, kStateNames);
    switch (scope) {
        case Scope::Shader:
            return isWord(t, "Properties") || isWord(t, "Category") || isWord(t, "SubShader") ||
                   isWord(t, "Fallback");
        case Scope::Category: return isWord(t, "SubShader") || isWord(t, "Tags") || state;
        case Scope::SubShader: return isWord(t, "Pass") || isWord(t, "Tags") || state;
        case Scope::Pass: return isWord(t, "Name") || isWord(t, "Tags") || state;
        case Scope::Properties:
        case Scope::Tags: return false;
    }
    return false;
}

struct TagValues {
    std::optional<LightMode> lightMode;
    std::optional<int> queue;
};

struct PassDraft {
    Pass pass;
    std::optional<int> queue;
    bool hasProgram = false;
};

struct SubShaderDraft {
    SubShader sub;
    RenderState state;
    std::optional<int> queue;  // from its own tags or a pass's
};

struct CategoryDraft {
    RenderState state;
    std::map<std::string, std::string> tags;
    std::optional<int> queue;
    std::vector<SubShaderDraft> subShaders;
};

class Parser {
public:
    Parser(const SourceFile& file, const IncludeResolver& includes, DiagnosticSink& sink)
        : mFile(file), mIncludes(includes), mSink(sink), mLexer(file, sink) {}

    std::optional<Effect> parse();

private:
    // [SECTION] Parser: tokens
    const Token& peek(size_t ahead = 0) {
        while (mTokens.size() <= mPos + ahead) {
            if (!mTokens.empty() && mTokens.back().kind == TokenKind::End) return mTokens.back();
            mTokens.push_back(mLexer.next());
        }
        return mTokens[mPos + ahead];
    }

    const Token& next() {
        const Token& t = peek();
        if (t.kind != TokenKind::End) ++mPos;
        return t;
    }

    // The next token if it is `c` on `line`.
    const Token* take(char c, int line) {
        const Token& t = peek();
        return t.is(c) && t.line == line ? &next() : nullptr;
    }

    const Token* take(TokenKind kind, int line) {
        const Token& t = peek();
        return t.kind == kind && t.line == line ? &next() : nullptr;
    }

    // Where to point at when something is missing on `line`: the next token if it is on
    // that line, else the last one read.
    const Token& here(int line) {
        const Token& t = peek();
        if ((t.line == line && t.kind != TokenKind::End) || mPos == 0) return t;
        return mTokens[mPos - 1];
    }

    SourceLocation where(const Token& t) const {
        return {std::string(mFile.path), t.line, t.column};
    }

    void error(DiagnosticCode code, const Token& at, std::string message) {
        mSink.error(code, mFile, at.line, at.column, std::move(message));
    }

    void error(DiagnosticCode code, const SourceLocation& at, std::string message) {
        mSink.error(code, mFile, at.line, at.column, std::move(message));
    }

    void skipStatement(int line);
    void skipBlock(const Token& open);

    // [SECTION] Parser: blocks
    template <class Statement>
    void parseBlock(Scope scope, const Token& open, Statement&& statement);
    bool endsImplicitly(const Token& t);
    void reportUnclosed(Scope scope, const Token& open);
    const Token* openBlock(const Token& keyword);
    void unknownStatement(bool statesAllowed);
    void misplaced(const Token& t);

    void shaderBody(Effect& fx);
    void shaderStatement(Effect& fx);
    bool afterShader(const Token& close);
    void fallback(Effect& fx);
    void category(Effect& fx);
    void categoryStatement(CategoryDraft& c);
    std::optional<SubShaderDraft> subShader();
    void subShaderStatement(SubShaderDraft& d);
    std::optional<PassDraft> pass();
    void passStatement(PassDraft& d);
    void passName(PassDraft& d);
    void program(PassDraft& d);
    void tags(std::map<std::string, std::string>& tags, TagValues& values);
    void tag(std::map<std::string, std::string>& tags, TagValues& values);
    void checkTag(const Token& key, const Token& value, TagValues& values);

    // [SECTION] Parser: render states
    bool renderState(RenderState& s);
    const Token* stateValue(const Token& key, std::string_view expected);
    template <class T, size_t N>
    std::optional<T> wordState(const Token& key, const Named<T> (&table)[N]);
    void blend(const Token& key, RenderState& s);
    std::optional<BlendFactor> blendFactor(const Token& key, const Token& t);
    void colorMask(const Token& key, RenderState& s);
    void offset(const Token& key, RenderState& s);

    // [SECTION] Parser: properties
    void properties(Effect& fx);
    void property(Effect& fx);
    std::optional<Property> propertyLine();
    std::optional<Property> malformed(int line, std::string message);
    bool propertyType(Property& p, int line);
    bool rangeArguments(Property& p, const Token& type, int line);
    bool propertyDefault(Property& p, int line);
    bool numberDefault(Property& p, int line);
    bool tupleDefault(Property& p, int line, size_t fewest, size_t most);
    bool textureDefault(Property& p, int line);

    const SourceFile& mFile;
    const IncludeResolver& mIncludes;
    DiagnosticSink& mSink;
    Lexer mLexer;
    std::deque<Token> mTokens;  // a deque: references to read tokens stay valid
    size_t mPos = 0;
    std::vector<Scope> mScopes;
    bool mReportedDepth = false;
};

// [SECTION] Parser: recovery
// Skips the rest of a statement on `line`, with any block it opens; stops before a '}'.
void Parser::skipStatement(int line) {
    while (true) {
        const Token& t = peek();
        if (t.kind == TokenKind::End || t.kind == TokenKind::Program || t.line != line || t.is('}'))
            return;
        next();
        if (t.is('{')) skipBlock(t);
    }
}

// Skips to the '}' matching `open` (already read), counting braces without recursing.
void Parser::skipBlock(const Token& open) {
    size_t depth = 1;
    while (depth > 0) {
        const Token& t = next();
        if (t.kind == TokenKind::End) {
            if (!mLexer.programUnclosed())
                error(DiagnosticCode::EffectUnclosedBlock, open, "this '{' is never closed");
            return;
        }
        if (t.is('}')) --depth;
        if (!t.is('{')) continue;
        if (++depth + mScopes.size() > kMaxNesting && !mReportedDepth) {
            mReportedDepth = true;
            error(DiagnosticCode::EffectSyntax, t,
                  "blocks nest deeper than " + std::to_string(kMaxNesting));
        }
    }
}

// [SECTION] Parser: blocks
template <class Statement>
void Parser::parseBlock(Scope scope, const Token& open, Statement&& statement) {
    mScopes.push_back(scope);
    while (true) {
        const Token& t = peek();
        if (t.kind == TokenKind::End) {
            if (!mLexer.programUnclosed()) reportUnclosed(scope, open);
            break;
        }
        if (t.is('}')) {
            next();
            break;
        }
        if (endsImplicitly(t)) {
            reportUnclosed(scope, open);
            break;
        }
        size_t before = mPos;
        statement();
        if (mPos == before) next();  // every statement reads at least one token
    }
    mScopes.pop_back();
}

bool Parser::endsImplicitly(const Token& t) {
    Scope scope = mScopes.back();
    if (holds(scope, t)) return false;
    if (scope == Scope::Properties && peek(1).is('(')) return false;  // a property's name
    for (size_t i = mScopes.size() - 1; i-- > 0;)
        if (holds(mScopes[i], t)) return true;
    return false;
}

void Parser::reportUnclosed(Scope scope, const Token& open) {
    error(DiagnosticCode::EffectUnclosedBlock, open,
          "this " + std::string(scopeName(scope)) + " block has no closing '}'");
}

// Reads the keyword and the '{' after it (on any line).
const Token* Parser::openBlock(const Token& keyword) {
    if (peek().is('{')) return &next();
    error(DiagnosticCode::EffectSyntax, here(keyword.line),
          "expected '{' after " + std::string(keyword.text));
    skipStatement(keyword.line);
    return nullptr;
}

void Parser::unknownStatement(bool statesAllowed) {
    const Token& t = next();
    if (t.is('{')) {
        error(DiagnosticCode::EffectSyntax, t, "unexpected '{'");
        return skipBlock(t);
    }
    if (t.kind == TokenKind::Program) {
        return error(DiagnosticCode::EffectSyntax, t, "GLSLPROGRAM belongs inside a Pass");
    }
    if (t.kind == TokenKind::Ident && isOneOf(t.text, kBlockWords)) return misplaced(t);
    if (t.kind == TokenKind::Ident && peek().is('{')) {
        error(DiagnosticCode::EffectUnknownBlock, t, "unknown block " + quote(t.text));
        return skipBlock(next());
    }
    if (t.kind == TokenKind::Ident && !statesAllowed && isOneOf(t.text, kStateNames)) {
        error(DiagnosticCode::EffectSyntax, t,
              quote(t.text) + " is a render state: it goes inside a Category, SubShader or Pass");
    } else if (t.kind == TokenKind::Ident && statesAllowed) {
        error(DiagnosticCode::EffectUnknownState, t,
              "unknown render state " + quote(t.text) +
                  "; expected Blend, Cull, ZWrite, ZTest, ColorMask or Offset");
    } else {
        std::string what = t.kind == TokenKind::String ? "string" : quote(t.text);
        error(DiagnosticCode::EffectSyntax, t,
              "unexpected " + what + " in " + std::string(scopeName(mScopes.back())));
    }
    skipStatement(t.line);
}

void Parser::misplaced(const Token& t) {
    error(DiagnosticCode::EffectSyntax, t,
          quote(t.text) + " is not allowed inside " + std::string(scopeName(mScopes.back())));
    if (peek().is('{')) return skipBlock(next());
    skipStatement(t.line);
}

// [SECTION] Parser: Shader
std::optional<Effect> Parser::parse() {
    const Token& keyword = peek();
    if (!isWord(keyword, "Shader")) {
        error(DiagnosticCode::EffectSyntax, keyword,
              "an effect file starts with Shader \"name\" {");
        return std::nullopt;
    }
    next();
    Effect fx;
    fx.path = std::string(mFile.path);
    if (const Token* name = take(TokenKind::String, keyword.line)) fx.name = name->text;
    if (fx.name.empty())
        error(DiagnosticCode::EffectMissingName, here(keyword.line),
              "the shader needs a name: Shader \"Group/Name\" {");
    if (!peek().is('{')) {
        error(DiagnosticCode::EffectSyntax, here(keyword.line),
              "expected '{' after the shader name");
        return std::nullopt;
    }
    const Token& open = next();
    do {
        parseBlock(Scope::Shader, open, [&] { shaderStatement(fx); });
    } while (afterShader(mTokens[mPos - 1]));
    if (fx.subShaders.empty())
        error(DiagnosticCode::EffectNoSubShader, keyword, "the shader has no SubShader");
    return fx;
}

// After the Shader's '}': true when more Shader content follows, so that '}' was a stray one
// and the body goes on.
bool Parser::afterShader(const Token& close) {
    while (peek().is('}')) error(DiagnosticCode::EffectUnexpectedBrace, next(), "'}' without '{'");
    const Token& t = peek();
    if (t.kind == TokenKind::End) return false;
    if (close.is('}') && holds(Scope::Shader, t)) {
        error(DiagnosticCode::EffectUnexpectedBrace, close,
              "this '}' ends the Shader, but Shader content follows");
        return true;
    }
    error(DiagnosticCode::EffectSyntax, t, "unexpected text after the end of the Shader");
    while (peek().kind != TokenKind::End) next();
    return false;
}

void Parser::shaderStatement(Effect& fx) {
    const Token& t = peek();
    if (isWord(t, "Properties")) return properties(fx);
    if (isWord(t, "Category")) return category(fx);
    if (isWord(t, "Fallback")) return fallback(fx);
    if (isWord(t, "SubShader")) {
        if (std::optional<SubShaderDraft> d = subShader()) fx.subShaders.push_back(d->sub);
        return;
    }
    unknownStatement(false);
}

// `Fallback "Name"`, `Fallback Off`, either with an optional trailing `, 0`.
void Parser::fallback(Effect& fx) {
    const Token& keyword = next();
    int line = keyword.line;
    if (const Token* name = take(TokenKind::String, line)) {
        fx.fallback = name->text;
    } else if (isWord(peek(), "Off") && peek().line == line) {
        next();
        fx.fallback.clear();
    } else {
        error(DiagnosticCode::EffectSyntax, here(line),
              "Fallback needs a shader name in quotes, or Off");
        return skipStatement(line);
    }
    if (take(',', line) && !take(TokenKind::Number, line)) {
        error(DiagnosticCode::EffectSyntax, here(line), "expected a number after ','");
        skipStatement(line);
    }
}

// [SECTION] Parser: Category and SubShader
void Parser::category(Effect& fx) {
    const Token& keyword = next();
    const Token* open = openBlock(keyword);
    if (!open) return;
    CategoryDraft c;
    parseBlock(Scope::Category, *open, [&] { categoryStatement(c); });
    for (SubShaderDraft& d : c.subShaders) {
        for (Pass& p : d.sub.passes) p.state = p.state.inheriting(c.state);
        d.sub.tags.insert(c.tags.begin(), c.tags.end());  // the SubShader's own tags win
        if (!d.queue && c.queue) d.sub.queue = *c.queue;
        fx.subShaders.push_back(std::move(d.sub));
    }
}

void Parser::categoryStatement(CategoryDraft& c) {
    const Token& t = peek();
    if (isWord(t, "SubShader")) {
        if (std::optional<SubShaderDraft> d = subShader()) c.subShaders.push_back(std::move(*d));
        return;
    }
    if (isWord(t, "Tags")) {
        TagValues values;
        tags(c.tags, values);
        if (values.queue) c.queue = values.queue;
        return;
    }
    if (!renderState(c.state)) unknownStatement(true);
}

std::optional<SubShaderDraft> Parser::subShader() {
    const Token& keyword = next();
    const Token* open = openBlock(keyword);
    if (!open) return std::nullopt;
    SubShaderDraft d;
    d.sub.where = where(keyword);
    std::optional<int> passQueue;
    parseBlock(Scope::SubShader, *open, [&] {
        if (!isWord(peek(), "Pass")) return subShaderStatement(d);
        std::optional<PassDraft> p = pass();
        if (!p) return;
        if (p->queue) passQueue = p->queue;
        d.sub.passes.push_back(std::move(p->pass));
    });
    for (Pass& p : d.sub.passes) p.state = p.state.inheriting(d.state);
    if (passQueue) d.queue = passQueue;  // a Pass's Queue tag applies to its SubShader
    d.sub.queue = d.queue.value_or(kQueueGeometry);
    if (d.sub.passes.empty())
        error(DiagnosticCode::EffectNoPass, d.sub.where, "this SubShader has no Pass");
    return d;
}

void Parser::subShaderStatement(SubShaderDraft& d) {
    if (isWord(peek(), "Tags")) {
        TagValues values;
        tags(d.sub.tags, values);
        if (values.queue) d.queue = values.queue;
        return;
    }
    if (!renderState(d.state)) unknownStatement(true);
}

// [SECTION] Parser: Pass
std::optional<PassDraft> Parser::pass() {
    const Token& keyword = next();
    const Token* open = openBlock(keyword);
    if (!open) return std::nullopt;
    PassDraft d;
    d.pass.where = where(keyword);
    parseBlock(Scope::Pass, *open, [&] { passStatement(d); });
    if (!d.hasProgram)
        error(DiagnosticCode::EffectNoProgram, keyword, "this Pass has no GLSLPROGRAM ... ENDGLSL");
    return d;
}

void Parser::passStatement(PassDraft& d) {
    const Token& t = peek();
    if (t.kind == TokenKind::Program) return program(d);
    if (isWord(t, "Name")) return passName(d);
    if (isWord(t, "Tags")) {
        TagValues values;
        tags(d.pass.tags, values);
        if (values.lightMode) d.pass.lightMode = *values.lightMode;
        if (values.queue) d.queue = values.queue;
        return;
    }
    if (!renderState(d.pass.state)) unknownStatement(true);
}

void Parser::passName(PassDraft& d) {
    const Token& keyword = next();
    if (const Token* name = take(TokenKind::String, keyword.line)) {
        d.pass.name = name->text;
        return;
    }
    error(DiagnosticCode::EffectSyntax, here(keyword.line), "Name needs a name in quotes");
    skipStatement(keyword.line);
}

void Parser::program(PassDraft& d) {
    const Token& t = next();
    if (d.hasProgram) {
        return error(DiagnosticCode::EffectSyntax, t,
                     "a Pass holds one program; this one is ignored");
    }
    d.hasProgram = true;
    d.pass.program.where = where(t);
    if (t.unclosed) return;  // reported by the lexer; its text is the rest of the file
    ProgramBuilder builder(mFile, mIncludes, mSink);
    d.pass.program = builder.build(t, d.pass.keywordSets);
}

// [SECTION] Parser: tags
void Parser::tags(std::map<std::string, std::string>& tagMap, TagValues& values) {
    const Token& keyword = next();
    const Token* open = openBlock(keyword);
    if (!open) return;
    parseBlock(Scope::Tags, *open, [&] { tag(tagMap, values); });
}

// "Key" = "Value", on one line.
void Parser::tag(std::map<std::string, std::string>& tagMap, TagValues& values) {
    const Token& key = peek();
    if (key.kind != TokenKind::String) {
        error(DiagnosticCode::EffectSyntax, key,
              "expected a tag such as \"Queue\" = \"Geometry\" (keys and values are quoted)");
        next();
        return skipStatement(key.line);
    }
    next();
    const Token* value = take('=', key.line) ? take(TokenKind::String, key.line) : nullptr;
    if (!value) {
        error(DiagnosticCode::EffectSyntax, here(key.line),
              "expected = \"value\" after the tag " + quote(key.text));
        return skipStatement(key.line);
    }
    tagMap[std::string(key.text)] = std::string(value->text);
    checkTag(key, *value, values);
}

void Parser::checkTag(const Token& key, const Token& value, TagValues& values) {
    if (iequals(key.text, "LightMode")) {
        values.lightMode = lookup(kLightModes, value.text);
        if (!values.lightMode)
            error(
                DiagnosticCode::EffectBadTag, value,
                "unknown LightMode " + quote(value.text) + "; expected " + listNames(kLightModes));
    } else if (iequals(key.text, "Queue")) {
        values.queue = parseQueue(value.text);
        if (!values.queue)
            error(DiagnosticCode::EffectBadTag, value,
                  "unknown Queue " + quote(value.text) + "; expected " + listNames(kQueues) +
                      ", optionally with +N or -N");
    }
}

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

// [SECTION] Parser: properties
void Parser::properties(Effect& fx) {
    const Token& keyword = next();
    const Token* open = openBlock(keyword);
    if (!open) return;
    parseBlock(Scope::Properties, *open, [&] { property(fx); });
}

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

}  // namespace
}  // namespace effect_detail

// [SECTION] Files and include resolution
std::string glslLibraryDir() {
    return (engineDataDir() / "glsl").string();
}

namespace {

bool hasControlCharacter(std::string_view name) {
    return std::any_of(name.begin(), name.end(),
                       [](char c) { return static_cast<unsigned char>(c) < 32; });
}

// A name that stays inside the engine's GLSL library, read from there.
std::optional<IncludedFile> fromLibrary(std::string_view name) {
    namespace fs = std::filesystem;
    static const fs::path library = fs::weakly_canonical(glslLibraryDir());
    fs::path path = (fs::path(glslLibraryDir()) / name).lexically_normal();
    std::error_code ec;
    if (hasControlCharacter(name) || !insideRoot(path, library) || !fs::is_regular_file(path, ec))
        return std::nullopt;
    std::vector<Diagnostic> ignored;
    auto text = readContentFile(path, limits::kTextFileBytes, "include", ignored);
    if (!text) return std::nullopt;
    return IncludedFile{path.string(), std::move(*text)};
}

}  // namespace

// `#include "name"`: the engine's GLSL library first, then beside the including file,
// inside the project (docs/project.md).
IncludeResolver defaultIncludeResolver() {
    return
        [](std::string_view name, std::string_view includingFile) -> std::optional<IncludedFile> {
            if (name.empty()) return std::nullopt;
            if (auto found = fromLibrary(name)) return found;
            ResolvedReference beside = resolveReference(name, std::string(includingFile));
            if (beside.refused) return IncludedFile{{}, {}, beside.refused, beside.why};
            std::error_code ec;
            if (!std::filesystem::is_regular_file(beside.path, ec)) return std::nullopt;
            std::vector<Diagnostic> problems;
            auto text = readContentFile(beside.path, limits::kTextFileBytes, "include", problems);
            if (!text) return IncludedFile{{}, {}, problems[0].code, problems[0].message};
            return IncludedFile{beside.path, std::move(*text)};
        };
}

std::optional<Effect> parseEffect(std::string_view text, std::string_view path,
                                  const IncludeResolver& includes,
                                  std::vector<Diagnostic>& problems) {
    effect_detail::DiagnosticSink sink(problems);
    effect_detail::SourceFile file{path, text};
    effect_detail::Parser parser(file, includes, sink);
    return parser.parse();
}

std::optional<Effect> loadEffectFile(const std::string& path, std::vector<Diagnostic>& problems) {
    std::optional<std::string> text =
        readContentFile(path, limits::kTextFileBytes, "effect file", problems);
    if (!text) return std::nullopt;
    return parseEffect(*text, path, defaultIncludeResolver(), problems);
}

const char* lightModeName(LightMode mode) {
    // The names are string literals: their data() ends in '\0'.
    for (const auto& named : effect_detail::kLightModes)
        if (named.value == mode) return named.name.data();
    return "Always";
}

}  // namespace loom
