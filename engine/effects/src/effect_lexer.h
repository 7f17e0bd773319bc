#pragma once
// Private to the effect parser (effect_parser.h): the tokens of an effect file. Programs
// (GLSLPROGRAM ... ENDGLSL) are captured raw as one token; nothing inside them is tokenised.
#include <string>
#include <string_view>
#include <vector>

#include "engine/diagnostics.h"

namespace loom::effect_detail {

// Past this many errors a file is not worth reading further (garbage in, one screen out).
constexpr int kMaxErrors = 100;

// One file being read: its name for diagnostics and its whole text for quoting lines.
struct SourceFile {
    std::string_view path;
    std::string_view text;
};

// Where every problem of one parse goes; caps the count so garbage input stays cheap.
class DiagnosticSink {
public:
    explicit DiagnosticSink(std::vector<Diagnostic>& out) : mOut(out) {}

    void error(DiagnosticCode code, const SourceFile& file, int line, int column,
               std::string message) {
        if (mErrors > kMaxErrors) return;
        if (++mErrors > kMaxErrors) {
            code = DiagnosticCode::EffectSyntax;
            message = "too many errors; the rest of the file is not checked";
        }
        mOut.push_back(makeDiagnostic(code, Severity::Error, file.path, file.text, line, column,
                                      std::move(message)));
    }

private:
    std::vector<Diagnostic>& mOut;
    int mErrors = 0;
};

// [SECTION] Characters
inline bool isAsciiLetter(char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
}
inline bool isDigit(char c) {
    return c >= '0' && c <= '9';
}
inline bool isIdentChar(char c) {
    return isAsciiLetter(c) || isDigit(c) || c == '_';
}
inline char lowerAscii(char c) {
    return (c >= 'A' && c <= 'Z') ? char(c - 'A' + 'a') : c;
}

inline bool iequals(std::string_view a, std::string_view b) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i)
        if (lowerAscii(a[i]) != lowerAscii(b[i])) return false;
    return true;
}

// Offset of `word` (any case) in `text` at or after `from`, standing alone as a word.
inline size_t findWord(std::string_view text, size_t from, std::string_view word) {
    for (size_t i = from; i + word.size() <= text.size(); ++i) {
        if (!iequals(text.substr(i, word.size()), word)) continue;
        bool startsWord = i == 0 || !isIdentChar(text[i - 1]);
        size_t end = i + word.size();
        if (startsWord && (end == text.size() || !isIdentChar(text[end]))) return i;
    }
    return std::string_view::npos;
}

// [SECTION] Tokens
enum class TokenKind { Ident, Number, String, Punct, Program, End };

struct Token {
    TokenKind kind = TokenKind::End;
    std::string_view text;  // a word, a number, a string without quotes, one char, or a program
    int line = 0;           // 1-based, where the token starts
    int column = 0;
    int bodyLine = 0;  // Program: where its GLSL starts
    int bodyColumn = 0;
    bool unclosed = false;  // String without its '"', Program without ENDGLSL

    bool is(char c) const { return kind == TokenKind::Punct && text.size() == 1 && text[0] == c; }
};

// Reads tokens one at a time, on demand, so a parse that stops early reads no further.
class Lexer {
public:
    Lexer(const SourceFile& file, DiagnosticSink& sink) : mFile(file), mSink(sink) {}

    Token next() {
        skipTrivia();
        if (atEnd()) return start(TokenKind::End);
        char c = at();
        if (c == '"') return lexString();
        if (startsNumber()) return lexNumber();
        if (isIdentChar(c)) return lexWord();
        Token t = start(TokenKind::Punct);
        t.text = mFile.text.substr(mPos, 1);
        advance(1);
        return t;
    }

    // True once a GLSLPROGRAM ran to the end of the file: every block is then unclosed,
    // and saying so once (at the program) is enough.
    bool programUnclosed() const { return mProgramUnclosed; }

private:
    bool atEnd() const { return mPos >= mFile.text.size(); }
    char at(size_t ahead = 0) const {
        size_t i = mPos + ahead;
        return i < mFile.text.size() ? mFile.text[i] : '\0';
    }
    Token start(TokenKind kind) const {
        Token t;
        t.kind = kind;
        t.line = mLine;
        t.column = mColumn;
        return t;
    }
    std::string_view since(size_t from) const { return mFile.text.substr(from, mPos - from); }

    void advance(size_t count) {
        for (; count > 0 && !atEnd(); --count, ++mPos) {
            if (mFile.text[mPos] == '\n') {
                ++mLine;
                mColumn = 1;
            } else {
                ++mColumn;
            }
        }
    }

    void skipTrivia() {
        while (!atEnd()) {
            char c = at();
            if (c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v') {
                advance(1);
            } else if (c == '/' && at(1) == '/') {
                while (!atEnd() && at() != '\n') advance(1);
            } else if (c == '/' && at(1) == '*') {
                skipBlockComment();
            } else {
                return;
            }
        }
    }

    void skipBlockComment() {
        int line = mLine, column = mColumn;
        size_t end = mFile.text.find("*/", mPos + 2);
        if (end == std::string_view::npos) {
            mSink.error(DiagnosticCode::EffectSyntax, mFile, line, column,
                        "this /* comment is never closed with */");
            advance(mFile.text.size() - mPos);
            return;
        }
        advance(end + 2 - mPos);
    }

    bool startsNumber() const {
        char c = at();
        if (isDigit(c)) return true;
        if (c == '.') return isDigit(at(1));
        if (c != '-' && c != '+') return false;
        return isDigit(at(1)) || (at(1) == '.' && isDigit(at(2)));
    }

    void skipDigits() {
        while (isDigit(at())) advance(1);
    }

    // -1.5e3 is a number; 2D (a number running into letters) is a word.
    Token lexNumber() {
        Token t = start(TokenKind::Number);
        size_t from = mPos;
        if (at() == '-' || at() == '+') advance(1);
        skipDigits();
        if (at() == '.') {
            advance(1);
            skipDigits();
        }
        bool signedExponent = (at(1) == '-' || at(1) == '+') && isDigit(at(2));
        if ((at() == 'e' || at() == 'E') && (isDigit(at(1)) || signedExponent)) {
            advance(signedExponent ? 2 : 1);
            skipDigits();
        }
        if (isIdentChar(at())) {
            t.kind = TokenKind::Ident;
            while (isIdentChar(at())) advance(1);
        }
        t.text = since(from);
        return t;
    }

    Token lexWord() {
        Token t = start(TokenKind::Ident);
        size_t from = mPos;
        while (isIdentChar(at())) advance(1);
        t.text = since(from);
        if (iequals(t.text, "GLSLPROGRAM")) captureProgram(t);
        return t;
    }

    // Strings end at the next '"' on the same line; they have no escapes.
    Token lexString() {
        Token t = start(TokenKind::String);
        advance(1);
        size_t from = mPos;
        while (!atEnd() && at() != '"' && at() != '\n') advance(1);
        t.text = since(from);
        if (at() == '"') {
            advance(1);
        } else {
            t.unclosed = true;
            mSink.error(DiagnosticCode::EffectUnclosedString, mFile, t.line, t.column,
                        "this string has no closing '\"' on its line");
        }
        if (!t.text.empty() && t.text.back() == '\r') t.text.remove_suffix(1);
        return t;
    }

    // The program starts on the line after GLSLPROGRAM (or right after it, when code follows
    // on the same line) and ends before ENDGLSL (before its line, when it starts a line).
    void captureProgram(Token& t) {
        t.kind = TokenKind::Program;
        size_t p = mPos;
        while (p < mFile.text.size() &&
               (mFile.text[p] == ' ' || mFile.text[p] == '\t' || mFile.text[p] == '\r'))
            ++p;
        if (p >= mFile.text.size() || mFile.text[p] == '\n') advance(p + 1 - mPos);
        t.bodyLine = mLine;
        t.bodyColumn = mColumn;
        size_t from = mPos;
        size_t end = findWord(mFile.text, from, "ENDGLSL");
        if (end == std::string_view::npos) {
            t.unclosed = true;
            mProgramUnclosed = true;
            mSink.error(DiagnosticCode::EffectUnclosedProgram, mFile, t.line, t.column,
                        "GLSLPROGRAM has no ENDGLSL");
            advance(mFile.text.size() - mPos);
            t.text = since(from);
            return;
        }
        size_t bodyEnd = end;
        while (bodyEnd > from &&
               (mFile.text[bodyEnd - 1] == ' ' || mFile.text[bodyEnd - 1] == '\t'))
            --bodyEnd;
        if (bodyEnd != from && mFile.text[bodyEnd - 1] != '\n') bodyEnd = end;
        t.text = mFile.text.substr(from, bodyEnd - from);
        advance(end + 7 - mPos);
    }

    const SourceFile& mFile;
    DiagnosticSink& mSink;
    size_t mPos = 0;
    int mLine = 1;
    int mColumn = 1;
    bool mProgramUnclosed = false;
};

}  // namespace loom::effect_detail
