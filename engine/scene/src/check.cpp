#include "engine/check.h"

#include <filesystem>
#include <set>

#include "engine/assets.h"
#include "engine/project.h"
#include "engine/scene.h"
#include "engine/variants.h"

namespace loom {

// Every distinct stage program of every pass, compiled once; their GLSL problems, each once.
static void checkVariants(const Effect& effect, std::vector<Diagnostic>& problems,
                          const std::function<void(Diagnostic&)>& explain = {}) {
    if (effect.subShaders.empty()) return;
    VariantCompiler compiler(false);
    compiler.compileAll(effect);
    std::set<std::string> seen;
    for (size_t p = 0; p < effect.subShaders.front().passes.size(); ++p) {
        PassVariants variants(effect.subShaders.front().passes[p]);
        for (VariantKey k = 0; k < variants.count(); ++k) {
            CompiledVariant v = compiler.compile(effect, p, variants, k);
            for (const auto* stage : {v.vertex.get(), v.fragment.get()})
                for (Diagnostic d : stage->problems) {
                    if (explain) explain(d);
                    if (seen.insert(d.format()).second) problems.push_back(d);
                }
        }
    }
}

// The GLSL of every effect that a material or scene reached (their parse problems are
// already among the asset cache's).
static void checkEffectAssets(const AssetCache& assets, std::vector<Diagnostic>& problems) {
    for (const auto& asset : assets.effects())
        if (asset->effect && !hasErrors(asset->problems))
            checkVariants(*asset->effect, problems, asset->explain);
}

std::vector<Diagnostic> checkFile(const std::string& path) {
    std::vector<Diagnostic> problems;
    std::string ext = std::filesystem::path(path).extension().string();
    if (!std::filesystem::exists(path)) {
        problems.push_back(makeDiagnostic(DiagnosticCode::FileNotFound, Severity::Error, path, "",
                                          0, 0, "no such file"));
        return problems;
    }
    if (!checkOpenedFile(path, problems)) return problems;
    if (ext == ".shader") {
        std::optional<Effect> effect = loadEffectFile(path, problems);
        if (effect && !hasErrors(problems)) checkVariants(*effect, problems);
        return problems;
    }
    AssetCache assets;
    if (ext == ".mat") {
        assets.material(path);
    } else if (ext == ".gltf" || ext == ".glb") {
        loadGltfScene(path, assets, problems);
    } else {
        problems.push_back(makeDiagnostic(DiagnosticCode::FileUnreadable, Severity::Error, path, "",
                                          0, 0,
                                          "unknown kind of file (expected .shader, .mat, .gltf "
                                          "or .glb)"));
        return problems;
    }
    std::vector<Diagnostic> assetProblems = assets.problems();
    problems.insert(problems.end(), assetProblems.begin(), assetProblems.end());
    checkEffectAssets(assets, problems);
    return problems;
}

}  // namespace loom
