// Variant compilation with glslang as a library: GLSL of one stage with its keyword defines
// → validated SPIR-V → spirv-opt -O → instruction count and reflection. GLSL messages are
// mapped back to effect-file lines through the `#line` directives the parser wrote.
#include <glslang/Public/ResourceLimits.h>
#include <glslang/Public/ShaderLang.h>
#include <glslang/SPIRV/GlslangToSpv.h>
#include <spirv-tools/optimizer.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include "engine/startup.h"
#include "engine/variants.h"

namespace loom {

// [SECTION] Source assembly and message mapping
namespace {

void initGlslang() {
    static std::once_flag once;
    std::call_once(once, [] { glslang::InitializeProcess(); });
}

std::string stageSource(const Pass& pass, uint8_t stage, const std::vector<std::string>& defines) {
    std::string src = "#version 450 core\n";
    src += stage == kVertexStage ? "#define VERTEX 1\n" : "#define FRAGMENT 1\n";
    for (const std::string& d : defines) src += "#define " + d + " 1\n";
    src += pass.program.glsl;
    return src;
}

// (file index, line) → the text of that line, read back from the `#line` directives.
std::map<std::pair<int, int>, std::string> originLines(const std::string& glsl) {
    std::map<std::pair<int, int>, std::string> lines;
    std::istringstream in(glsl);
    std::string line;
    int file = 0, number = 1;
    static const std::regex lineDirective(R"(^\s*#\s*line\s+(\d+)(?:\s+(\d+))?)");
    std::smatch m;
    while (std::getline(in, line)) {
        if (std::regex_search(line, m, lineDirective)) {
            number = std::stoi(m[1]);
            if (m[2].matched) file = std::stoi(m[2]);
            continue;
        }
        lines[{file, number++}] = line;
    }
    return lines;
}

void mapMessages(const std::string& log, const Pass& pass, DiagnosticCode errorCode,
                 std::vector<Diagnostic>& out) {
    static const std::regex message(R"(^(ERROR|WARNING): (\d+):(\d+): (.*)$)");
    auto lines = originLines(pass.program.glsl);
    std::istringstream in(log);
    std::string line;
    std::smatch m;
    while (std::getline(in, line)) {
        if (!std::regex_search(line, m, message)) continue;
        std::string text = m[4];
        if (text.find("compilation terminated") != std::string::npos) continue;
        // glslang stops at its first error inside an #ifdef and then also reports the
        // #endif it never reached: noise after a real error, not a problem of its own.
        if (text.find("missing #endif") != std::string::npos && !out.empty()) continue;
        int file = std::stoi(m[2]), number = std::stoi(m[3]);
        bool warning = m[1] == "WARNING";
        Diagnostic d;
        d.code = warning ? DiagnosticCode::GlslWarning : errorCode;
        d.severity = warning ? Severity::Warning : Severity::Error;
        d.where.file = file < int(pass.program.files.size()) ? pass.program.files[file]
                                                             : pass.program.where.file;
        d.where.line = number;
        d.message = text;
        if (auto it = lines.find({file, number}); it != lines.end()) {
            d.sourceLine = it->second;
            // glslang gives no column: point at the token it quotes, if it is on the line.
            std::smatch q;
            if (std::regex_search(text, q, std::regex("'([^']+)'"))) {
                size_t col = d.sourceLine.find(q[1].str());
                if (col != std::string::npos) d.where.column = int(col) + 1;
            }
            if (d.where.column == 0) {
                size_t first = d.sourceLine.find_first_not_of(" \t");
                d.where.column = first == std::string::npos ? 1 : int(first) + 1;
            }
        }
        out.push_back(std::move(d));
    }
}

// [SECTION] SPIR-V: optimisation and counting
// Executable instructions inside function bodies; declarations, labels, debug lines and
// structured-control-flow markers do not count.
int countInstructions(const std::vector<uint32_t>& words) {
    enum : uint32_t {
        OpLine = 8,
        OpFunction = 54,
        OpFunctionParameter = 55,
        OpFunctionEnd = 56,
        OpVariable = 59,
        OpLoopMerge = 246,
        OpSelectionMerge = 247,
        OpLabel = 248,
        OpNoLine = 317
    };
    int count = 0;
    bool inFunction = false;
    for (size_t i = 5; i < words.size();) {
        uint32_t length = words[i] >> 16, op = words[i] & 0xffff;
        if (length == 0) break;
        if (op == OpFunction)
            inFunction = true;
        else if (op == OpFunctionEnd)
            inFunction = false;
        else if (inFunction && op != OpFunctionParameter && op != OpVariable && op != OpLabel &&
                 op != OpLine && op != OpNoLine && op != OpLoopMerge && op != OpSelectionMerge)
            ++count;
        i += length;
    }
    return count;
}

std::vector<uint32_t> optimize(const std::vector<uint32_t>& spirv) {
    spvtools::Optimizer opt(SPV_ENV_OPENGL_4_5);
    opt.RegisterPerformancePasses();
    std::vector<uint32_t> out;
    if (!opt.Run(spirv.data(), spirv.size(), &out)) return spirv;
    return out;
}

// Locations a varying of this GL type takes: a matrix one per column, anything else one.
int locationsOf(int glType) {
    switch (glType) {
        case 0x8B5A:
        case 0x8B65:
        case 0x8B66: return 2;  // mat2, mat2x3, mat2x4
        case 0x8B5B:
        case 0x8B67:
        case 0x8B68: return 3;  // mat3, mat3x2, mat3x4
        case 0x8B5C:
        case 0x8B69:
        case 0x8B6A: return 4;  // mat4, mat4x2, mat4x3
        default: return 1;
    }
}

void reflect(glslang::TProgram& program, StageProgram& out) {
    if (!program.buildReflection(EShReflectionIntermediateIO)) return;
    for (int i = 0; i < program.getNumUniformVariables(); ++i) {
        const glslang::TObjectReflection& u = program.getUniform(i);
        out.uniforms.push_back({u.name, u.glDefineType, std::max(1, u.size)});
    }
    if (out.stage != kVertexStage) return;
    for (int i = 0; i < program.getNumPipeOutputs(); ++i) {
        const glslang::TObjectReflection& o = program.getPipeOutput(i);
        // gl_PerVertex shows up as an anonymous block without a GL type.
        if (o.name.rfind("gl_", 0) == 0 || o.glDefineType == 0) continue;
        out.interpolatorSlots += locationsOf(o.glDefineType) * std::max(1, o.size);
    }
}

}  // namespace

// [SECTION] One stage
std::shared_ptr<StageProgram> compileStage(const Pass& pass, uint8_t stage,
                                           const std::vector<std::string>& defines,
                                           bool optimizeSpirv) {
    startup::Timed timed(startup::Part::Validation);
    initGlslang();
    auto out = std::make_shared<StageProgram>();
    out->stage = stage;
    out->glsl = stageSource(pass, stage, defines);
    EShLanguage language = stage == kVertexStage ? EShLangVertex : EShLangFragment;

    glslang::TShader shader(language);
    const char* text = out->glsl.c_str();
    shader.setStrings(&text, 1);
    shader.setEnvInput(glslang::EShSourceGlsl, language, glslang::EShClientOpenGL, 100);
    shader.setEnvClient(glslang::EShClientOpenGL, glslang::EShTargetOpenGL_450);
    shader.setEnvTarget(glslang::EShTargetSpv, glslang::EShTargetSpv_1_0);
    shader.setAutoMapLocations(true);
    shader.setAutoMapBindings(true);
    auto messages = EShMessages(EShMsgDefault | EShMsgSpvRules);
    if (!shader.parse(GetDefaultResources(), 450, ECoreProfile, false, false, messages)) {
        mapMessages(shader.getInfoLog(), pass, DiagnosticCode::GlslError, out->problems);
        return out;
    }
    mapMessages(shader.getInfoLog(), pass, DiagnosticCode::GlslError, out->problems);

    glslang::TProgram program;
    program.addShader(&shader);
    if (!program.link(messages)) {
        mapMessages(program.getInfoLog(), pass, DiagnosticCode::GlslLinkError, out->problems);
        return out;
    }
    reflect(program, *out);
    glslang::SpvOptions options;
    options.validate = false;
    glslang::GlslangToSpv(*program.getIntermediate(language), out->spirv, &options);
    if (optimizeSpirv) {
        out->spirv = optimize(out->spirv);
        out->instructions = countInstructions(out->spirv);
    }
    out->ok = !hasErrors(out->problems);
    return out;
}

// [SECTION] The cache
std::shared_ptr<const StageProgram> VariantCompiler::stage(const Effect& effect, size_t passIndex,
                                                           const PassVariants& variants,
                                                           VariantKey key, uint8_t stageBit) {
    StageId id{&effect, passIndex, stageBit, variants.stageKey(key, stageBit)};
    {
        std::lock_guard lock(mMutex);
        if (auto it = mStages.find(id); it != mStages.end()) return it->second;
    }
    // Compile outside the lock; two threads racing on one stage both compile, one wins.
    std::shared_ptr<const StageProgram> compiled =
        compileStage(effect.subShaders.front().passes[passIndex], stageBit,
                     variants.defines(id.stageKey), mOptimize);
    std::lock_guard lock(mMutex);
    return mStages.emplace(id, std::move(compiled)).first->second;
}

static const Pass& passAt(const Effect& effect, size_t passIndex) {
    return effect.subShaders.front().passes.at(passIndex);
}

CompiledVariant VariantCompiler::compile(const Effect& effect, size_t passIndex, VariantKey key) {
    return compile(effect, passIndex, PassVariants(passAt(effect, passIndex)), key);
}

CompiledVariant VariantCompiler::compile(const Effect& effect, size_t passIndex,
                                         const PassVariants& variants, VariantKey key) {
    CompiledVariant out;
    out.key = key;
    out.vertex = stage(effect, passIndex, variants, key, kVertexStage);
    out.fragment = stage(effect, passIndex, variants, key, kFragmentStage);
    return out;
}

bool VariantCompiler::has(const Effect& effect, size_t passIndex, const PassVariants& variants,
                          VariantKey key) {
    std::lock_guard lock(mMutex);
    for (uint8_t stage : {kVertexStage, kFragmentStage})
        if (!mStages.count({&effect, passIndex, stage, variants.stageKey(key, stage)}))
            return false;
    return true;
}

void VariantCompiler::adopt(VariantCompiler& from, const Effect& source, const Effect& target) {
    if (from.mOptimize != mOptimize || source.subShaders.empty() || target.subShaders.empty())
        return;
    const auto& sourcePasses = source.subShaders.front().passes;
    const auto& targetPasses = target.subShaders.front().passes;
    std::scoped_lock lock(mMutex, from.mMutex);
    for (const auto& [id, stage] : from.mStages) {
        if (id.effect != &source || id.pass >= targetPasses.size() ||
            sourcePasses[id.pass].program.glsl != targetPasses[id.pass].program.glsl)
            continue;
        StageId mine = id;
        mine.effect = &target;
        mStages.emplace(mine, stage);
    }
}

void VariantCompiler::clear() {
    std::lock_guard lock(mMutex);
    mStages.clear();
}

CompileStats VariantCompiler::compileAll(const Effect& effect, unsigned threads, bool deduplicate) {
    auto start = std::chrono::steady_clock::now();
    struct Job {
        size_t pass;
        uint8_t stage;
        VariantKey key;
    };
    std::vector<Job> jobs;
    CompileStats stats;
    if (effect.subShaders.empty()) return stats;
    std::vector<PassVariants> passes;
    for (const Pass& pass : effect.subShaders.front().passes) passes.emplace_back(pass);
    for (size_t p = 0; p < passes.size(); ++p) {
        stats.variants += passes[p].count();
        std::set<std::pair<uint8_t, uint64_t>> queued;
        for (VariantKey k = 0; k < passes[p].count(); ++k)
            for (uint8_t s : {kVertexStage, kFragmentStage}) {
                uint64_t sk = deduplicate ? passes[p].stageKey(k, s) : k;
                if (queued.insert({s, sk}).second) jobs.push_back({p, s, k});
            }
    }
    stats.stageCompiles = jobs.size();
    if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
    std::atomic<size_t> next{0};
    auto work = [&] {
        for (size_t i = next++; i < jobs.size(); i = next++) {
            const Job& j = jobs[i];
            if (deduplicate)
                stage(effect, j.pass, passes[j.pass], j.key, j.stage);
            else
                compileStage(passAt(effect, j.pass), j.stage, passes[j.pass].defines(j.key),
                             mOptimize);
        }
    };
    std::vector<std::thread> pool;
    for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work);
    work();
    for (auto& t : pool) t.join();
    stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return stats;
}

}  // namespace loom
