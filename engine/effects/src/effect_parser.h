#pragma once
// Private to the effect parser: the recursive-descent reader of effect files. Its blocks
// (Shader, Category, SubShader, Pass, Tags, Properties) and recovery are in effect_parser.cpp;
// the one-line statements inside them, render states and property lines, in
// effect_statements.cpp.
#include <cstddef>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "effect_lexer.h"
#include "effect_vocabulary.h"
#include "engine/effect.h"

namespace loom::effect_detail {

enum class Scope { Shader, Properties, Category, SubShader, Pass, Tags };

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

}  // namespace loom::effect_detail
