// The shader graph plugin in the editor: the panel, the background compiler, saving.
#include "plugin/graph_plugin.h"

#include <algorithm>
#include <cctype>
#include <sstream>

#include <engine/variants.h>
#include <glm/gtc/quaternion.hpp>
#include <imgui.h>
#include <shadergraph/compile_graph.h>

#include "plugin/graph_materials.h"

namespace loom::plugin {
namespace fs = std::filesystem;

namespace {

GraphEditorPlugin* gInstance = nullptr;

double millisecondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

// Green / yellow / red by what the shader costs per pixel and between the stages (thesis §5.1).
GraphView::Cost costOf(int fragmentInstructions, int interpolatorSlots) {
    if (fragmentInstructions <= 256 && interpolatorSlots <= 8) return GraphView::Cost::Low;
    if (fragmentInstructions <= 512 && interpolatorSlots <= 12) return GraphView::Cost::Medium;
    return GraphView::Cost::High;
}

std::string joined(const std::vector<std::string>& words) {
    std::string out;
    for (const auto& w : words) out += (out.empty() ? "" : " ") + w;
    return out.empty() ? "-" : out;
}

sg::Value toValue(const glm::vec4& v, int components) {
    std::vector<double> numbers = {v.x, v.y, v.z, v.w};
    numbers.resize(static_cast<size_t>(components));
    return numbers;
}

}  // namespace

// [SECTION] The background compiler
GraphCompiler::GraphCompiler() : mThread([this] { run(); }) {}

GraphCompiler::~GraphCompiler() {
    {
        std::lock_guard<std::mutex> lock(mMutex);
        mStop = true;
    }
    mWake.notify_all();
    mThread.join();
}

void GraphCompiler::request(std::uint64_t generation, std::uint64_t revision, const sg::Graph& graph,
                            const sg::NodeLibrary& library, std::string name) {
    {
        std::lock_guard<std::mutex> lock(mMutex);
        mJob = Job{generation, revision, graph, &library, std::move(name)};
    }
    mWake.notify_one();
}

std::optional<GraphBuild> GraphCompiler::take() {
    std::lock_guard<std::mutex> lock(mMutex);
    std::optional<GraphBuild> done = std::move(mDone);
    mDone.reset();
    return done;
}

std::optional<GraphCounts> GraphCompiler::takeCounts() {
    std::lock_guard<std::mutex> lock(mMutex);
    std::optional<GraphCounts> counted = std::move(mCounted);
    mCounted.reset();
    return counted;
}

bool GraphCompiler::busy() const {
    std::lock_guard<std::mutex> lock(mMutex);
    return mWorking || mJob.has_value();
}

void GraphCompiler::run() {
    for (;;) {
        Job job;
        {
            std::unique_lock<std::mutex> lock(mMutex);
            mWake.wait(lock, [&] { return mStop || mJob.has_value(); });
            if (mStop) return;
            job = std::move(*mJob);
            mJob.reset();
            mWorking = true;
        }
        GraphBuild build = validate(job.revision, job.graph, *job.library, job.name);
        build.generation = job.generation;
        bool countIt = build.ok();
        GraphBuild kept = countIt ? build : GraphBuild{};
        {
            std::lock_guard<std::mutex> lock(mMutex);
            if (!mDone || mDone->generation < build.generation ||
                (mDone->generation == build.generation && mDone->revision < build.revision)) {
                mDone = std::move(build);
            }
            // A newer edit waiting goes first: its counts are the ones that will be shown.
            countIt = countIt && !mJob && !mStop;
            if (!countIt) mWorking = false;
        }
        if (!countIt) continue;
        std::optional<GraphCounts> counts = count(kept, [this] {
            std::lock_guard<std::mutex> lock(mMutex);
            return mJob.has_value() || mStop;
        });
        std::lock_guard<std::mutex> lock(mMutex);
        if (counts) mCounted = std::move(*counts);
        mWorking = false;
    }
}

void GraphCompiler::apply(GraphBuild& build, const GraphCounts& counts) {
    build.cost = counts.cost;
    build.variants = counts.variants;
    build.maxFragmentInstructions = counts.maxFragmentInstructions;
    build.maxInterpolatorSlots = counts.maxInterpolatorSlots;
    build.counted = true;
}

GraphBuild GraphCompiler::build(std::uint64_t revision, const sg::Graph& graph,
                                const sg::NodeLibrary& library, const std::string& name) {
    GraphBuild build = validate(revision, graph, library, name);
    if (build.ok()) apply(build, *count(build));
    return build;
}

static std::optional<Effect> parseBuilt(const sg::CompiledEffect& compiled, const std::string& name,
                                        std::vector<Diagnostic>& problems) {
    std::optional<Effect> effect =
        parseEffect(compiled.text, name + ".mat#graph", defaultIncludeResolver(), problems);
    if (effect && effect->subShaders.empty()) effect.reset();
    return effect;
}

GraphBuild GraphCompiler::validate(std::uint64_t revision, const sg::Graph& graph,
                                   const sg::NodeLibrary& library, const std::string& name) {
    auto start = std::chrono::steady_clock::now();
    GraphBuild build;
    build.revision = revision;
    build.graph = graph;
    sg::CompilerOptions options;
    options.name = name;
    build.effect = sg::compileGraph(graph, library, options);
    build.problems = build.effect.diagnostics;
    if (build.effect.ok()) {
        std::vector<Diagnostic> problems;
        std::optional<Effect> effect = parseBuilt(build.effect, name, problems);
        auto glslang = std::chrono::steady_clock::now();
        if (effect) {
            auto parsed = std::make_shared<const Effect>(std::move(*effect));
            auto compiler = std::make_shared<VariantCompiler>(false);
            compiler->compileAll(*parsed);
            const auto& passes = parsed->subShaders.front().passes;
            for (size_t p = 0; p < passes.size(); ++p) {
                PassVariants variants(passes[p]);
                for (VariantKey k = 0; k < variants.count(); ++k) {
                    CompiledVariant v = compiler->compile(*parsed, p, variants, k);
                    for (const auto* stage : {v.vertex.get(), v.fragment.get()})
                        problems.insert(problems.end(), stage->problems.begin(), stage->problems.end());
                }
            }
            build.compiled = std::move(compiler);
            build.parsed = std::move(parsed);
        }
        build.glslangMs = millisecondsSince(glslang);
        std::set<std::string> seen;
        for (const Diagnostic& d : problems) {
            if (!seen.insert(d.format()).second) continue;
            if (d.severity == Severity::Error || d.severity == Severity::Warning)
                build.problems.push_back(nodeDiagnostic(d, build.effect, graph));
        }
    }
    build.compileMs = millisecondsSince(start);
    return build;
}

std::optional<GraphCounts> GraphCompiler::count(const GraphBuild& build,
                                                const std::function<bool()>& stop) {
    GraphCounts counts;
    counts.generation = build.generation;
    counts.revision = build.revision;
    std::vector<Diagnostic> problems;
    std::optional<Effect> effect = parseBuilt(build.effect, "counted", problems);
    if (!effect) return counts;
    // One variant after another (not compileAll's threads), so that a newer edit waiting
    // stops it between two: its own counts are the ones that will be shown.
    VariantCompiler compiler(true);
    std::ostringstream list;
    const auto& passes = effect->subShaders.front().passes;
    for (size_t p = 0; p < passes.size(); ++p) {
        PassVariants variants(passes[p]);
        for (VariantKey k = 0; k < variants.count(); ++k) {
            if (stop && stop()) return std::nullopt;
            CompiledVariant v = compiler.compile(*effect, p, variants, k);
            counts.maxFragmentInstructions = std::max(counts.maxFragmentInstructions, v.fragment->instructions);
            counts.maxInterpolatorSlots = std::max(counts.maxInterpolatorSlots, v.vertex->interpolatorSlots);
            list << lightModeName(passes[p].lightMode) << "  " << joined(variants.keywords(k)) << ": "
                 << v.vertex->instructions << " vertex / " << v.fragment->instructions
                 << " fragment instructions, " << v.vertex->interpolatorSlots << " slots\n";
        }
    }
    counts.variants = list.str();
    counts.cost = costOf(counts.maxFragmentInstructions, counts.maxInterpolatorSlots);
    return counts;
}

// [SECTION] The plugin
GraphEditorPlugin* GraphEditorPlugin::instance() {
    return gInstance;
}

bool GraphEditorPlugin::upToDate() const {
    return mSession && mDrawnRevision == mSession->revision() && !mCompiler.busy();
}

GraphEditorPlugin::~GraphEditorPlugin() {
    if (gInstance == this) gInstance = nullptr;
}

void registerGraphEditor() {
    static bool registered = false;
    if (registered) return;
    registered = true;
    registerGraphMaterials();
    registerEditorPlugin([] {
        auto plugin = std::make_unique<GraphEditorPlugin>();
        gInstance = plugin.get();
        return plugin;
    });
}

bool GraphEditorPlugin::open(EditorContext& e, const std::shared_ptr<Material>& material) {
    if (!material || material->path.empty() || !material->effect ||
        material->effect->path.find("#graph") == std::string::npos) {
        return false;
    }
    fs::path file = material->path;
    std::error_code ec;
    fs::file_time_type stamp = fs::last_write_time(file, ec);
    if (mMaterial == material && (mSession || mFileStamp == stamp)) return true;
    if (mSession && mSession->modified()) save(e);  // the last edit of the graph left behind
    sg::Diagnostics problems;
    const sg::NodeLibrary& library = libraryFor(file.parent_path(), &problems);
    sg::MaterialAsset asset = loadGraphFile(file, library, problems);
    mMaterial = material;
    mFileStamp = stamp;
    mUnopenedProblems.clear();
    if (sg::hasErrors(problems)) {
        // Editing what did load would save it over the file and lose the rest: show the
        // problems instead, and open the file when it changes (onFrame).
        for (const auto& p : problems) {
            Diagnostic d = toEngineDiagnostic(p, file.string());
            if (d.severity == Severity::Error) mUnopenedProblems.push_back(d.format());
            e.log.push_back(std::move(d));
        }
        mSession.reset();
        mEditor.reset();
        mLastBuild.reset();
        mPreviews.clear();
        ++mGeneration;
        return true;
    }
    mSession = std::make_unique<GraphSession>(library, std::move(asset), file);
    mEditor.reset();
    mView = GraphView();
    mView.name = file.stem().string();
    mSeenRevision = mSession->revision();
    mDrawnRevision = mRequestedRevision = mSeenRevision;
    mLastBuild.reset();
    mPreviews.clear();
    ++mGeneration;
    mCompiler.request(mGeneration, mSeenRevision, mSession->document().graph, library, mView.name);
    mRequestedRevision = mSeenRevision;
    return true;
}

void GraphEditorPlugin::onSelect(EditorContext& e, NodeId node) {
    if (node == kNoNode || node >= static_cast<NodeId>(e.scene.nodes.size())) return;
    for (const MeshRenderer& r : e.scene.node(node).renderers) {
        if (open(e, r.material)) return;
    }
}

bool GraphEditorPlugin::createFor(EditorContext& e, NodeId node) {
    if (node == kNoNode || e.scene.node(node).renderers.empty()) return false;
    // The template: a published color into Blinn-Phong into the Output.
    const sg::NodeLibrary& library = libraryFor(fs::path(e.scene.path).parent_path());
    sg::Document doc;
    auto add = [&](const char* type, sg::Vec2 at) {
        return sg::apply(doc, library, sg::makeAddNode(library, type, sg::kNoNode, at)).created.front();
    };
    sg::NodeId color = add("Color", {0, 0}), blinn = add("Blinn-Phong", {240, 0}), output = add("Output", {480, 0});
    sg::apply(doc, library, sg::op::Connect{{color, "Out"}, {blinn, "Diffuse"}});
    sg::apply(doc, library, sg::op::Connect{{blinn, "Color"}, {output, "Color"}});
    sg::apply(doc, library, sg::op::SetValue{{color, "Color"}, std::vector<double>{0.8, 0.8, 0.8}});
    sg::apply(doc, library, sg::op::Publish{{color, "Color"}, "Main Color", std::nullopt});
    fs::path scene = fs::path(e.scene.path).parent_path();
    fs::path folder = fs::is_directory(scene.parent_path() / "materials") ? scene.parent_path() / "materials" : scene;
    std::string base;
    for (char c : e.scene.node(node).name) {
        base += std::isalnum(static_cast<unsigned char>(c)) ? static_cast<char>(std::tolower(static_cast<unsigned char>(c))) : '-';
    }
    if (base.empty()) base = "graph";
    fs::path file = folder / (base + ".mat");
    for (int n = 2; fs::exists(file); ++n) file = folder / (base + "-" + std::to_string(n) + ".mat");
    sg::MaterialAsset asset;
    asset.document = doc;
    sg::Diagnostics problems;
    if (!sg::saveMaterialFile(file, asset, problems)) {
        for (const auto& p : problems) e.log.push_back(toEngineDiagnostic(p, file.string()));
        return false;
    }
    std::shared_ptr<Material> material = e.assets.material(file.string());
    for (MeshRenderer& r : e.scene.node(node).renderers) r.material = material;
    e.message("new graph material " + file.string() + " for " + e.scene.node(node).name);
    return open(e, material);
}

void GraphEditorPlugin::save(EditorContext& e) {
    sg::Diagnostics problems;
    if (!sg::saveMaterialFile(mSession->file(), mSession->asset(), problems)) {
        for (const auto& p : problems) e.log.push_back(toEngineDiagnostic(p, mSession->file().string()));
        return;
    }
    mSession->markSaved();
    mLastSave = std::chrono::steady_clock::now();
    std::error_code ec;
    mFileStamp = fs::last_write_time(mSession->file(), ec);
    e.assets.wrote(mSession->file().string());  // already in memory: no reload of our own write
}

void GraphEditorPlugin::applyPublishedValues(EditorContext& e) {
    (void)e;
    auto properties = sg::materialProperties(mSession->document().graph);
    for (const sg::SlotRef& slot : mSession->lastValueSlots()) {
        for (const auto& p : properties) {
            if (!(p.slot == slot)) continue;
            std::vector<double> numbers;
            if (auto* d = std::get_if<double>(&p.value)) numbers = {*d};
            if (auto* v = std::get_if<std::vector<double>>(&p.value)) numbers = *v;
            if (numbers.empty()) continue;
            if (p.kind == sg::PropertyKind::Float || p.kind == sg::PropertyKind::Range) {
                mMaterial->setFloat(p.name, static_cast<float>(numbers[0]));
            } else if (p.kind == sg::PropertyKind::Color || p.kind == sg::PropertyKind::Vector) {
                numbers.resize(4, p.kind == sg::PropertyKind::Color ? 1.0 : 0.0);
                mMaterial->setVector(p.name, glm::vec4(numbers[0], numbers[1], numbers[2], numbers[3]));
            }
        }
    }
}

void GraphEditorPlugin::applyTextures(EditorContext& e, Material& material, const sg::CompiledEffect& effect) {
    // The `.mat` "properties" format, read as the asset cache reads a material file.
    std::vector<Diagnostic> problems;
    setMaterialValues(material, effect.textures, mSession->file().string(), e.assets, problems);
    e.log.insert(e.log.end(), problems.begin(), problems.end());
}

void GraphEditorPlugin::applyBuild(EditorContext& e, GraphBuild build) {
    if (build.generation != mGeneration) return;  // of a graph opened before this one
    // The cost color and the variant list stay those of the last counted build until this
    // one's counts come (applyCounts), rather than flicker to unknown after every edit.
    if (build.counted) {
        mView.cost = build.cost;
        mView.variants = build.variants;
    }
    mView.diagnostics = build.problems;
    mView.code = build.effect.text;
    if (build.ok() && mMaterial && mMaterial->effect) {
        // The object draws the new shader from the next frame; a build with errors never
        // reaches the assets, so the last good one keeps drawing.
        std::shared_ptr<sg::CompiledEffect> effect = std::make_shared<sg::CompiledEffect>(build.effect);
        std::shared_ptr<sg::Graph> graph = std::make_shared<sg::Graph>(build.graph);
        e.assets.generatedEffect(
            mMaterial->effect->path, build.effect.text,
            [effect, graph](Diagnostic& d) {
                sg::Diagnostic node = nodeDiagnostic(d, *effect, *graph);
                if (node.node != sg::kNoNode) d.message = node.message;
            },
            build.compiled, build.parsed);
        applyTextures(e, *mMaterial, build.effect);
        mDrawnRevision = build.revision;
        mDrawnSince = std::chrono::steady_clock::now();
    }
    mLastBuild = std::move(build);
}

bool GraphEditorPlugin::checkEdits(EditorContext& e) {
    if (mSession->revision() == mSeenRevision) return false;
    mSeenRevision = mSession->revision();
    afterEdit(e);
    return true;
}

void GraphEditorPlugin::applyCounts(const GraphCounts& counts) {
    if (!mLastBuild || counts.generation != mLastBuild->generation ||
        counts.revision != mLastBuild->revision)
        return;  // of a build already replaced
    GraphCompiler::apply(*mLastBuild, counts);
    mView.cost = counts.cost;
    mView.variants = counts.variants;
}

void GraphEditorPlugin::afterEdit(EditorContext& e) {
    GraphSession::Change change = mSession->lastChange();
    // Every change is saved at once; while a value is dragged, at most every 100 ms (and the
    // last one when it stops: onFrame()).
    if (std::chrono::steady_clock::now() - mLastSave >= std::chrono::milliseconds(100)) save(e);
    if (change == GraphSession::Change::PublishedValue) {
        // No recompile: the uniforms change, and the GLSL is the same (only the effect's
        // Properties default differs, which the material's value overrides). A rebuilt
        // effect would make the renderer link every program again.
        applyPublishedValues(e);
        if (mDrawnRevision == mRequestedRevision) mDrawnRevision = mRequestedRevision = mSession->revision();
    }
    if (change == GraphSession::Change::Structure) {
        mCompiler.request(mGeneration, mSession->revision(), mSession->document().graph, mSession->library(),
                          mView.name);
        mRequestedRevision = mSession->revision();
    }
}

// [SECTION] Previews
void GraphEditorPlugin::updatePreviews(EditorContext& e) {
    const sg::Document& doc = mSession->document();
    std::set<sg::NodeId> maximized;
    for (const auto& [id, layout] : doc.layout.nodes) {
        if (layout.mode == sg::WindowMode::Maximized) maximized.insert(id);
    }
    for (auto it = mPreviews.begin(); it != mPreviews.end();) {
        it = maximized.count(it->first) ? std::next(it) : mPreviews.erase(it);
    }
    if (maximized.empty()) return;
    if (!mPreviewRenderer) {
        mPreviewRenderer = std::make_unique<Renderer>(e.assets);
        mPreviewScene = Scene();
        mPreviewScene.ambient = glm::vec3(0.08f);
        Node ball;
        ball.name = "Preview";
        ball.renderers.push_back({makeSphere(1.0f, 24, 32), nullptr, false, false});
        mPreviewBall = mPreviewScene.add(std::move(ball));
        Node light;
        light.name = "Light";
        light.local.translation = {-2.0f, 3.0f, 3.0f};
        light.local.rotation = glm::quatLookAt(glm::normalize(glm::vec3(2.0f, -3.0f, -3.0f)), glm::vec3(0, 1, 0));
        Light l;
        l.type = LightType::Directional;
        l.intensity = 3.0f;
        l.castShadows = false;
        light.light = l;
        mPreviewScene.add(std::move(light));
        Node camera;
        camera.name = "Camera";
        camera.local.translation = {0.0f, 0.0f, 3.2f};
        camera.camera = Camera();
        mPreviewCamera = mPreviewScene.add(std::move(camera));
    }
    for (sg::NodeId id : maximized) {
        Preview& p = mPreviews[id];
        if (p.revision == mSession->revision()) continue;
        p.revision = mSession->revision();
        sg::CompilerOptions options;
        options.name = "preview";
        options.preview = id;
        sg::CompiledEffect effect = sg::compileGraph(doc.graph, mSession->library(), options);
        p.valid = effect.ok();
        if (!p.valid) continue;  // the last good image stays, dimmed
        if (!p.target) p.target = std::make_unique<RenderTarget>(128, 128);
        if (!p.material) p.material = std::make_shared<Material>();
        p.material->effect = e.assets.generatedEffect(mSession->file().string() + "#preview" + std::to_string(id), effect.text);
        applyTextures(e, *p.material, effect);
        mPreviewScene.node(mPreviewBall).renderers[0].material = p.material;
        mPreviewRenderer->render(mPreviewScene, sceneCameraView(mPreviewScene, mPreviewCamera, 1.0f), *p.target);
        p.valid = mPreviewRenderer->problems().empty();
    }
    mView.previews.clear();
    for (const auto& [id, p] : mPreviews) {
        if (!p.target) continue;
        NodePreview preview;
        preview.texture = reinterpret_cast<ImTextureID>(uintptr_t(p.target->displayTexture()));
        preview.valid = p.valid;
        mView.previews[id] = preview;
    }
}

void GraphEditorPlugin::onFrame(EditorContext& e, float) {
    // Someone else wrote the file (or fixed the one that did not load): read it again, at the
    // asset cache's polling interval. The undo history starts over.
    auto now = std::chrono::steady_clock::now();
    if (mMaterial && !(mSession && mSession->modified()) &&
        now - mLastFileCheck >= std::chrono::milliseconds(250)) {
        mLastFileCheck = now;
        std::error_code ec;
        if (fs::last_write_time(mMaterial->path, ec) != mFileStamp && !ec) {
            std::shared_ptr<Material> material = std::move(mMaterial);
            bool hadSession = mSession != nullptr;
            mSession.reset();
            open(e, material);
            if (hadSession) e.message("reloaded " + material->path + ": it changed on disk");
        }
    }
    if (!mSession) return;
    updatePreviews(e);
    if (!checkEdits(e) && mSession->modified() &&
        std::chrono::steady_clock::now() - mLastSave >= std::chrono::milliseconds(100)) {
        save(e);
    }
    if (std::optional<GraphBuild> build = mCompiler.take()) applyBuild(e, std::move(*build));
    if (std::optional<GraphCounts> counts = mCompiler.takeCounts()) applyCounts(*counts);
}

void GraphEditorPlugin::drawPanel(EditorContext& e) {
    bool unopened = mMaterial && !mSession;
    if (unopened) {
        ImGui::TextWrapped("%s cannot be opened for editing:",
                           fs::path(mMaterial->path).filename().string().c_str());
        ImGui::PushTextWrapPos(0.0f);
        for (const std::string& problem : mUnopenedProblems)
            ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", problem.c_str());
        ImGui::PopTextWrapPos();
        ImGui::TextWrapped("Fix the file: the graph opens here as soon as it loads without errors. "
                           "Nothing is written to it meanwhile.");
    }
    if (!mSession) {
        if (!unopened)
            ImGui::TextWrapped("Select an object with a graph material to edit its shader graph.");
        if (e.selection != kNoNode && e.selection < static_cast<NodeId>(e.scene.nodes.size()) &&
            !e.scene.node(e.selection).renderers.empty() && ImGui::Button("New graph material")) {
            createFor(e, e.selection);
        }
        return;
    }
    if (ImGui::SmallButton("New graph material") && e.selection != kNoNode) createFor(e, e.selection);
    ImGui::SameLine();
    bool compiling = mCompiler.busy() || mRequestedRevision != mDrawnRevision;
    ImGui::TextDisabled("%s", compiling ? "compiling..." : (mLastBuild ? "up to date" : ""));
    if (mLastBuild) {
        ImGui::SameLine();
        if (mLastBuild->counted)
            ImGui::TextDisabled("(%.0f ms, %d fragment instructions)", mLastBuild->compileMs,
                                mLastBuild->maxFragmentInstructions);
        else if (mLastBuild->ok())
            ImGui::TextDisabled("(%.0f ms, counting instructions...)", mLastBuild->compileMs);
        else
            ImGui::TextDisabled("(%.0f ms, errors: see the nodes)", mLastBuild->compileMs);
    }
    mEditor.draw(*mSession, mView);
    checkEdits(e);  // an edit made in the panel starts compiling now, not next frame
}

void GraphEditorPlugin::drawInspector(EditorContext& e, NodeId node) {
    (void)e;
    if (!mSession || node == kNoNode) return;
    bool ours = false;
    for (const MeshRenderer& r : e.scene.node(node).renderers) ours = ours || r.material == mMaterial;
    if (!ours) return;
    if (!ImGui::CollapsingHeader("Graph material", ImGuiTreeNodeFlags_DefaultOpen)) return;
    ImGui::TextDisabled("%s", mSession->file().filename().string().c_str());
    for (const auto& p : sg::materialProperties(mSession->document().graph)) {
        std::vector<double> numbers;
        if (auto* d = std::get_if<double>(&p.value)) numbers = {*d};
        if (auto* v = std::get_if<std::vector<double>>(&p.value)) numbers = *v;
        std::string label = p.displayName + "##" + p.name;
        // One undo step per drag: the key names the property and the press that began it.
        auto key = [&] {
            if (ImGui::IsItemActivated()) ++mInspectorPresses;
            return "inspector:" + p.name + ":" + std::to_string(mInspectorPresses);
        };
        if (p.kind == sg::PropertyKind::Float || p.kind == sg::PropertyKind::Range) {
            float value = numbers.empty() ? 0.0f : static_cast<float>(numbers[0]);
            bool changed = p.range ? ImGui::SliderFloat(label.c_str(), &value, float(p.range->min), float(p.range->max))
                                   : ImGui::DragFloat(label.c_str(), &value, 0.01f);
            std::string k = key();
            if (changed) mSession->apply(sg::op::SetValue{p.slot, double(value)}, k);
        } else if (p.kind == sg::PropertyKind::Color && numbers.size() >= 3) {
            float rgb[3] = {float(numbers[0]), float(numbers[1]), float(numbers[2])};
            bool changed = ImGui::ColorEdit3(label.c_str(), rgb);
            std::string k = key();
            if (changed) mSession->apply(sg::op::SetValue{p.slot, toValue({rgb[0], rgb[1], rgb[2], 1.0f}, 3)}, k);
        } else if (p.kind == sg::PropertyKind::Vector && !numbers.empty()) {
            float v[4] = {0, 0, 0, 0};
            for (size_t i = 0; i < std::min<size_t>(4, numbers.size()); ++i) v[i] = float(numbers[i]);
            int n = static_cast<int>(std::min<size_t>(4, numbers.size()));
            bool changed = ImGui::DragScalarN(label.c_str(), ImGuiDataType_Float, v, n, 0.01f);
            std::string k = key();
            if (changed) mSession->apply(sg::op::SetValue{p.slot, toValue({v[0], v[1], v[2], v[3]}, n)}, k);
        } else if (auto* path = std::get_if<std::string>(&p.value)) {
            ImGui::Text("%s: %s", p.displayName.c_str(), path->c_str());
        }
    }
}

}  // namespace loom::plugin
