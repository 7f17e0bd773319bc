// Effect-file parser: a recursive-descent reader over on-demand tokens (effect_lexer.h), with
// programs expanded by effect_program.h. Every problem is collected; after one, the reader
// skips to the end of the line or the matching '}' and goes on. This file reads the blocks;
// the statements inside them (render states, property lines) are in effect_statements.cpp.
#include <algorithm>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <regex>
#include <sstream>

#include "effect_lexer.h"
#include "effect_parser.h"
#include "effect_program.h"
#include "effect_vocabulary.h"
#include "engine/content_file.h"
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

}  // namespace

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

// [SECTION] Parser: Properties (its lines: effect_statements.cpp)
void Parser::properties(Effect& fx) {
    const Token& keyword = next();
    const Token* open = openBlock(keyword);
    if (!open) return;
    parseBlock(Scope::Properties, *open, [&] { property(fx); });
}

}  // namespace effect_detail

// [SECTION] Files and include resolution
std::set<std::string> Effect::vertexInputsRead() const {
    static const std::regex kDeclaration(R"(^\s*(layout\s*\([^)]*\)\s*)?in\s+\w+\s+loom_\w+\s*;)");
    static const std::pair<const char*, const char*> kInputs[] = {
        {"loom_UV0", "TEXCOORD_0"}, {"loom_UV1", "TEXCOORD_1"}, {"loom_Tangent", "TANGENT"}};
    std::set<std::string> read;
    for (const SubShader& subShader : subShaders)
        for (const Pass& pass : subShader.passes) {
            std::istringstream lines(pass.program.glsl);
            for (std::string line; std::getline(lines, line);) {
                if (line.find("loom_") == std::string::npos ||
                    std::regex_search(line, kDeclaration))
                    continue;
                for (auto [identifier, attribute] : kInputs) {
                    size_t at = line.find(identifier);
                    size_t end = at + std::strlen(identifier);
                    bool whole = at != std::string::npos &&
                                 (end == line.size() ||
                                  !(std::isalnum((unsigned char)line[end]) || line[end] == '_'));
                    if (whole) read.insert(attribute);
                }
            }
        }
    return read;
}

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
