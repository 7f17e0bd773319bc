// Keyword sets of a pass: variant keys, selection by precedence, and which sets each stage
// actually uses (so stages are compiled once per combination that changes their code).
#include <algorithm>
#include <cctype>
#include <set>
#include <sstream>

#include "engine/variants.h"

namespace loom {

bool isEngineOwnedKeyword(const std::string& keyword) {
    return keyword == "POINT" || keyword == "SPOT" || keyword == "DIRECTIONAL";
}

// [SECTION] Global keywords
static KeywordSwitches& globalSwitches() {
    static KeywordSwitches switches;
    return switches;
}
void setGlobalKeyword(const std::string& keyword, bool on) {
    globalSwitches()[keyword] = on;
}
void clearGlobalKeyword(const std::string& keyword) {
    globalSwitches().erase(keyword);
}
const KeywordSwitches& globalKeywords() {
    return globalSwitches();
}

// [SECTION] Which stages a keyword can change
// Tracks `#ifdef VERTEX` / `#ifdef FRAGMENT` nesting (and their #else) to know which stages
// see each line, and records every identifier on the lines a stage sees. Conservative: a
// mention anywhere a stage can see counts, so two variants share a stage program only when
// their sources cannot differ for that stage.
namespace {

struct StageScope {
    uint8_t visible;     // stages that see the lines of this branch
    uint8_t ifBranch;    // what the #if branch restricted to
    uint8_t elseBranch;  // what #else restricts to
};

uint8_t stageCondition(const std::string& directive, const std::string& rest) {
    bool vertex = rest.find("VERTEX") != std::string::npos;
    bool fragment = rest.find("FRAGMENT") != std::string::npos;
    if (vertex == fragment) return kBothStages;
    uint8_t named = vertex ? kVertexStage : kFragmentStage;
    bool negated = directive == "ifndef" || rest.find('!') != std::string::npos;
    return negated ? uint8_t(kBothStages & ~named) : named;
}

void addIdentifiers(const std::string& line, uint8_t stages, std::map<std::string, uint8_t>& seen) {
    for (size_t i = 0; i < line.size();) {
        if (std::isalpha(static_cast<unsigned char>(line[i])) || line[i] == '_') {
            size_t j = i;
            while (j < line.size() &&
                   (std::isalnum(static_cast<unsigned char>(line[j])) || line[j] == '_'))
                ++j;
            seen[line.substr(i, j - i)] |= stages;
            i = j;
        } else {
            ++i;
        }
    }
}

std::map<std::string, uint8_t> identifierStages(const std::string& glsl) {
    std::map<std::string, uint8_t> seen;
    std::vector<StageScope> stack;
    std::istringstream in(glsl);
    std::string line;
    while (std::getline(in, line)) {
        uint8_t visible = stack.empty() ? kBothStages : stack.back().visible;
        size_t hash = line.find_first_not_of(" \t");
        if (hash != std::string::npos && line[hash] == '#') {
            std::istringstream words(line.substr(hash + 1));
            std::string directive, rest;
            words >> directive;
            std::getline(words, rest);
            if (directive == "if" || directive == "ifdef" || directive == "ifndef") {
                uint8_t cond = stageCondition(directive, rest);
                uint8_t other = cond == kBothStages ? kBothStages : uint8_t(kBothStages & ~cond);
                stack.push_back({uint8_t(visible & cond), cond, other});
            } else if ((directive == "else" || directive == "elif") && !stack.empty()) {
                uint8_t outer = stack.size() > 1 ? stack[stack.size() - 2].visible : kBothStages;
                stack.back().visible = uint8_t(outer & stack.back().elseBranch);
            } else if (directive == "endif" && !stack.empty()) {
                stack.pop_back();
            }
        }
        addIdentifiers(line, stack.empty() ? kBothStages : visible, seen);
    }
    return seen;
}

}  // namespace

// [SECTION] PassVariants
PassVariants::PassVariants(const Pass& pass) : mSets(pass.keywordSets) {
    std::map<std::string, uint8_t> seen = identifierStages(pass.program.glsl);
    for (const KeywordSet& set : mSets) {
        mRadix.push_back(mCount);
        mCount *= std::max<size_t>(1, set.keywords.size());
        uint8_t used = 0;
        for (const std::string& k : set.keywords)
            if (auto it = seen.find(k); it != seen.end()) used |= it->second;
        mUsedBy.push_back(uint8_t(used & set.stages));
    }
}

std::vector<std::string> PassVariants::keywords(VariantKey key) const {
    std::vector<std::string> out;
    for (size_t i = 0; i < mSets.size(); ++i) {
        size_t n = std::max<size_t>(1, mSets[i].keywords.size());
        size_t digit = (key / mRadix[i]) % n;
        out.push_back(mSets[i].keywords.empty() ? "_" : mSets[i].keywords[digit]);
    }
    return out;
}

std::vector<std::string> PassVariants::defines(VariantKey key) const {
    std::vector<std::string> out = keywords(key);
    out.erase(std::remove(out.begin(), out.end(), "_"), out.end());
    return out;
}

uint64_t PassVariants::stageKey(VariantKey key, uint8_t stage) const {
    uint64_t projected = 0;
    for (size_t i = 0; i < mSets.size(); ++i) {
        size_t n = std::max<size_t>(1, mSets[i].keywords.size());
        if (mUsedBy[i] & stage) projected += ((key / mRadix[i]) % n) * mRadix[i];
    }
    return projected;
}

// Per set: the highest layer that switches one of its keywords on picks it (engine-owned
// keywords listen to the engine only); otherwise the first keyword no layer switched off.
static std::optional<size_t> pickFromLayer(const KeywordSet& set, const KeywordSwitches* layer,
                                           const std::set<std::string>& off, bool engineLayer) {
    if (!layer) return std::nullopt;
    for (size_t i = 0; i < set.keywords.size(); ++i) {
        const std::string& k = set.keywords[i];
        if (off.count(k) || (isEngineOwnedKeyword(k) && !engineLayer)) continue;
        auto it = layer->find(k);
        if (it != layer->end() && it->second) return i;
    }
    return std::nullopt;
}

static void collectOff(const KeywordSwitches* layer, std::set<std::string>& off) {
    if (!layer) return;
    for (const auto& [k, on] : *layer)
        if (!on && !isEngineOwnedKeyword(k)) off.insert(k);
}

VariantKey PassVariants::select(const KeywordLayers& layers) const {
    VariantKey key = 0;
    for (size_t s = 0; s < mSets.size(); ++s) {
        const KeywordSet& set = mSets[s];
        std::set<std::string> off;
        std::optional<size_t> pick;
        const KeywordSwitches* order[] = {layers.material, layers.global, layers.engine};
        for (int l = 0; l < 3 && !pick; ++l) {
            pick = pickFromLayer(set, order[l], off, l == 2);
            collectOff(order[l], off);
        }
        if (!pick) {
            for (size_t i = 0; i < set.keywords.size() && !pick; ++i)
                if (!off.count(set.keywords[i])) pick = i;
        }
        key += pick.value_or(0) * mRadix[s];
    }
    return key;
}

}  // namespace loom
