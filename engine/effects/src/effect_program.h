#pragma once
// Private to effect_parser.cpp: turns the raw text between GLSLPROGRAM and ENDGLSL into a
// ProgramSource: `#include`s expanded, keyword pragmas read and blanked, and `#line L F`
// directives that keep every line's true origin (GLSL: `#line L` numbers the NEXT line L).
#include <algorithm>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "effect_lexer.h"
#include "engine/effect.h"

namespace loom::effect_detail {

constexpr int kMaxIncludeDepth = 32;
constexpr uint64_t kMaxVariants = 65536;

// One file of a program and its index in ProgramSource::files.
struct ProgramFile {
    SourceFile source;
    int index = 0;
};

// One preprocessor line: `#name rest`, with offsets into the line.
struct Directive {
    std::string_view name;
    size_t hash = 0;     // offset of '#'
    size_t nameEnd = 0;  // offset just past the name
};

inline bool isBlank(char c) {
    return c == ' ' || c == '\t';
}

inline size_t skipBlanks(std::string_view s, size_t i) {
    while (i < s.size() && isBlank(s[i])) ++i;
    return i;
}

inline size_t skipIdent(std::string_view s, size_t i) {
    while (i < s.size() && isIdentChar(s[i])) ++i;
    return i;
}

inline std::optional<Directive> readDirective(std::string_view line) {
    size_t hash = skipBlanks(line, 0);
    if (hash >= line.size() || line[hash] != '#') return std::nullopt;
    size_t nameStart = skipBlanks(line, hash + 1);
    size_t nameEnd = skipIdent(line, nameStart);
    return Directive{line.substr(nameStart, nameEnd - nameStart), hash, nameEnd};
}

// The part of `s` before a `//` or `/*` comment.
inline std::string_view stripComment(std::string_view s) {
    size_t cut = std::min(s.find("//"), s.find("/*"));
    return cut == std::string_view::npos ? s : s.substr(0, cut);
}

inline bool isIdentifier(std::string_view s) {
    return !s.empty() && !isDigit(s[0]) && skipIdent(s, 0) == s.size();
}

inline bool isNoKeyword(std::string_view s) {
    return !s.empty() && s.find_first_not_of('_') == std::string_view::npos;
}

class ProgramBuilder {
public:
    ProgramBuilder(const SourceFile& effect, const IncludeResolver& includes, DiagnosticSink& sink)
        : mEffect(effect), mIncludes(includes), mSink(sink) {}

    // Builds one program and appends the keyword sets it declares (in order) to `sets`.
    ProgramSource build(const Token& program, std::vector<KeywordSet>& sets) {
        mSets = &sets;
        mSource.where = {std::string(mEffect.path), program.line, program.column};
        mSource.files.push_back(std::string(mEffect.path));
        mStack.push_back(std::string(mEffect.path));
        mSource.glsl = "#line " + std::to_string(program.bodyLine) + " 0\n";
        expand({mEffect, 0}, program.text, program.bodyLine, program.bodyColumn);
        if (!mHasVertex) missingStage(program, "VERTEX");
        if (!mHasFragment) missingStage(program, "FRAGMENT");
        return std::move(mSource);
    }

private:
    void error(DiagnosticCode code, const ProgramFile& file, int line, int column,
               std::string message) {
        mSink.error(code, file.source, line, column, std::move(message));
    }

    void missingStage(const Token& program, std::string_view stage) {
        mSink.error(DiagnosticCode::EffectMissingStage, mEffect, program.line, program.column,
                    "the program has no `#ifdef " + std::string(stage) + "` section");
    }

    // `body` starts at `firstLine`, `firstColumn` of `file`; later lines start at column 1.
    void expand(const ProgramFile& file, std::string_view body, int firstLine, int firstColumn) {
        bool outerComment = std::exchange(mInComment, false);
        int lineNo = firstLine, column = firstColumn;
        for (size_t start = 0; start < body.size(); ++lineNo, column = 1) {
            size_t end = body.find('\n', start);
            std::string_view text = body.substr(start, end == body.npos ? end : end - start);
            if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
            processLine(file, text, lineNo, column);
            if (end == body.npos) break;
            start = end + 1;
        }
        mInComment = outerComment;
    }

    void processLine(const ProgramFile& file, std::string_view text, int lineNo, int column) {
        std::optional<Directive> d = mInComment ? std::nullopt : readDirective(text);
        trackComments(text);
        if (d && handleDirective(file, *d, text, lineNo, column)) return;
        mSource.glsl += text;
        mSource.glsl += '\n';
    }

    // Follows /* */ across lines so a commented-out `#include` stays a comment.
    void trackComments(std::string_view text) {
        for (size_t i = 0; i + 1 < text.size(); ++i) {
            if (mInComment && text[i] == '*' && text[i + 1] == '/') {
                mInComment = false;
                ++i;
            } else if (!mInComment && text[i] == '/' && text[i + 1] == '/') {
                return;
            } else if (!mInComment && text[i] == '/' && text[i + 1] == '*') {
                mInComment = true;
                ++i;
            }
        }
    }

    // Returns true when the directive wrote its own replacement for the line.
    bool handleDirective(const ProgramFile& file, const Directive& d, std::string_view text,
                         int lineNo, int column) {
        if (d.name == "include") {
            include(file, d, text, lineNo, column);
            return true;
        }
        if (d.name == "pragma") return pragma(file, d, text, lineNo, column);
        noteStages(d, text);
        return false;
    }

    // [SECTION] Includes
    void include(const ProgramFile& file, const Directive& d, std::string_view text, int lineNo,
                 int column) {
        size_t open = text.find('"', d.nameEnd);
        size_t close = open == text.npos ? open : text.find('"', open + 1);
        if (close == text.npos) {
            error(DiagnosticCode::EffectSyntax, file, lineNo, column + int(d.hash),
                  "#include needs a file name in quotes, e.g. #include \"Loom.glsl\"");
            mSource.glsl += '\n';
            return;
        }
        std::string_view name = text.substr(open + 1, close - open - 1);
        includeFile(file, name, lineNo, column + int(open));
    }

    void includeFile(const ProgramFile& file, std::string_view name, int lineNo, int column) {
        std::optional<IncludedFile> found = resolve(file, name, lineNo, column);
        if (!found) {
            mSource.glsl += '\n';
            return;
        }
        ProgramFile included{{found->path, found->text}, fileIndex(found->path)};
        mSource.glsl += "#line 1 " + std::to_string(included.index) + "\n";
        mStack.push_back(found->path);
        expand(included, found->text, 1, 1);
        mStack.pop_back();
        mSource.glsl +=
            "#line " + std::to_string(lineNo + 1) + " " + std::to_string(file.index) + "\n";
    }

    std::optional<IncludedFile> resolve(const ProgramFile& file, std::string_view name, int lineNo,
                                        int column) {
        std::string quoted = "'" + std::string(name) + "'";
        if (mStack.size() > size_t(kMaxIncludeDepth)) {
            error(
                DiagnosticCode::EffectIncludeCycle, file, lineNo, column,
                "includes nest deeper than " + std::to_string(kMaxIncludeDepth) + " at " + quoted);
            return std::nullopt;
        }
        std::optional<IncludedFile> found;
        if (mIncludes) found = mIncludes(name, file.source.path);
        if (!found) {
            error(DiagnosticCode::EffectIncludeNotFound, file, lineNo, column,
                  "cannot find " + quoted + " in the GLSL library (" + glslLibraryDir() +
                      ") or beside " + std::string(file.source.path));
            return std::nullopt;
        }
        if (found->refused) {
            error(*found->refused, file, lineNo, column, "#include " + found->why);
            return std::nullopt;
        }
        auto first = std::find(mStack.begin(), mStack.end(), found->path);
        if (first != mStack.end()) {
            std::string chain;
            for (auto it = first; it != mStack.end(); ++it) chain += *it + " -> ";
            error(DiagnosticCode::EffectIncludeCycle, file, lineNo, column,
                  "including " + quoted + " here makes a cycle: " + chain + found->path);
            return std::nullopt;
        }
        return found;
    }

    int fileIndex(const std::string& path) {
        auto it = std::find(mSource.files.begin(), mSource.files.end(), path);
        if (it != mSource.files.end()) return int(it - mSource.files.begin());
        mSource.files.push_back(path);
        return int(mSource.files.size() - 1);
    }

    // [SECTION] Stages
    // `#ifdef VERTEX`, `#if defined(VERTEX)`, `#elif defined FRAGMENT` and the like.
    void noteStages(const Directive& d, std::string_view text) {
        if (d.name == "ifdef") {
            size_t start = skipBlanks(text, d.nameEnd);
            noteStage(text.substr(start, skipIdent(text, start) - start));
            return;
        }
        if (d.name != "if" && d.name != "elif") return;
        for (size_t at = findWord(text, d.nameEnd, "defined"); at != text.npos;
             at = findWord(text, at + 7, "defined")) {
            size_t start = skipBlanks(text, at + 7);
            if (start < text.size() && text[start] == '(') start = skipBlanks(text, start + 1);
            noteStage(text.substr(start, skipIdent(text, start) - start));
        }
    }

    void noteStage(std::string_view word) {
        if (word == "VERTEX") mHasVertex = true;
        if (word == "FRAGMENT") mHasFragment = true;
    }

    // [SECTION] Keyword pragmas
    // Returns true for `#pragma multi_compile*` lines, which are read and blanked.
    bool pragma(const ProgramFile& file, const Directive& d, std::string_view text, int lineNo,
                int column) {
        size_t start = skipBlanks(text, d.nameEnd);
        size_t end = skipIdent(text, start);
        std::string_view kind = text.substr(start, end - start);
        if (kind.substr(0, 13) != "multi_compile") return false;
        mSource.glsl += '\n';
        KeywordSet set;
        set.where = {std::string(file.source.path), lineNo, column + int(d.hash)};
        if (kind == "multi_compile_vertex") {
            set.stages = kVertexStage;
        } else if (kind == "multi_compile_fragment") {
            set.stages = kFragmentStage;
        } else if (kind != "multi_compile") {
            error(DiagnosticCode::EffectBadPragma, file, lineNo, column + int(start),
                  "unknown pragma '" + std::string(kind) +
                      "'; expected multi_compile, multi_compile_vertex or multi_compile_fragment");
            return true;
        }
        if (readKeywords(file, set, stripComment(text), end, column) == 0) {
            error(DiagnosticCode::EffectBadPragma, file, lineNo, column + int(start),
                  std::string(kind) + " needs at least one keyword, e.g. " + std::string(kind) +
                      " _ SHADOW");
            return true;
        }
        if (!set.keywords.empty()) addSet(file, std::move(set));
        return true;
    }

    // Reads the words after the pragma into `set`; returns how many words there were.
    int readKeywords(const ProgramFile& file, KeywordSet& set, std::string_view text, size_t from,
                     int column) {
        int words = 0;
        for (size_t start = skipBlanks(text, from); start < text.size();
             start = skipBlanks(text, start)) {
            size_t end = start;
            while (end < text.size() && !isBlank(text[end])) ++end;
            addKeyword(file, set, text.substr(start, end - start), column + int(start));
            ++words;
            start = end;
        }
        return words;
    }

    void addKeyword(const ProgramFile& file, KeywordSet& set, std::string_view word, int column) {
        int line = set.where.line;
        std::string keyword = isNoKeyword(word) ? "_" : std::string(word);
        std::string quoted = "'" + std::string(word) + "'";
        if (keyword != "_" && !isIdentifier(word)) {
            error(DiagnosticCode::EffectBadKeyword, file, line, column,
                  quoted + " is not a keyword: keywords are identifiers such as SHADOW");
        } else if (keyword == "VERTEX" || keyword == "FRAGMENT" || keyword.starts_with("GL_")) {
            error(DiagnosticCode::EffectBadKeyword, file, line, column,
                  quoted + " is reserved (VERTEX, FRAGMENT and GL_ names are set by the engine)");
        } else if (keyword == "_" ? std::count(set.keywords.begin(), set.keywords.end(), "_") > 0
                                  : !mKeywords.insert(keyword).second) {
            error(DiagnosticCode::EffectDuplicateKeyword, file, line, column,
                  "keyword " + quoted + " is declared twice in this pass");
        } else {
            set.keywords.push_back(std::move(keyword));
        }
    }

    void addSet(const ProgramFile& file, KeywordSet set) {
        mVariants = std::min(mVariants * set.keywords.size(), kMaxVariants + 1);
        if (mVariants > kMaxVariants && !mReportedVariants) {
            mReportedVariants = true;
            error(DiagnosticCode::EffectTooManyVariants, file, set.where.line, set.where.column,
                  "this keyword set takes the pass past " + std::to_string(kMaxVariants) +
                      " variants");
        }
        mSets->push_back(std::move(set));
    }

    const SourceFile& mEffect;
    const IncludeResolver& mIncludes;
    DiagnosticSink& mSink;
    ProgramSource mSource;
    std::vector<KeywordSet>* mSets = nullptr;
    std::vector<std::string> mStack;  // the files being expanded, outermost first
    std::set<std::string> mKeywords;  // every keyword of this pass so far, "_" aside
    uint64_t mVariants = 1;
    bool mReportedVariants = false;
    bool mHasVertex = false;
    bool mHasFragment = false;
    bool mInComment = false;
};

}  // namespace loom::effect_detail
