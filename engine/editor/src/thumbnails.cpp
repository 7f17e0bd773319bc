// The asset browser's thumbnails (thumbnails.h). Takes files of the project; gives GL
// textures on the frame thread, and images in `<root>/.loom/thumbnails/`.
#include "thumbnails.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <sys/resource.h>
#include <unistd.h>

#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "engine/assets.h"
#include "engine/content_file.h"
#include "engine/limits.h"
#include "engine/renderer.h"
#include "engine/scene_edit.h"

namespace loom::editor {
namespace fs = std::filesystem;

// [SECTION] Content hashes
namespace {

// What a thumbnail's look depends on besides its files: bump it when the drawing changes.
constexpr const char* kThumbnailVersion = "loom-thumbnail-1";

struct Hash {
    uint64_t value = 1469598103934665603ull;  // FNV-1a, 64 bits
    void bytes(const void* data, size_t size) {
        const auto* p = static_cast<const unsigned char*>(data);
        for (size_t i = 0; i < size; ++i) value = (value ^ p[i]) * 1099511628211ull;
    }
    void text(const std::string& s) { bytes(s.data(), s.size() + 1); }
    std::string hex() const {
        char out[17];
        std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(value));
        return out;
    }
};

std::optional<std::string> readBytes(const fs::path& file) {
    std::error_code ec;
    auto size = fs::file_size(file, ec);
    if (ec || size > limits::kTextFileBytes * 16) return std::nullopt;
    std::ifstream in(file, std::ios::binary);
    if (!in) return std::nullopt;
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

fs::file_time_type stampOf(const std::string& file) {
    std::error_code ec;
    auto t = fs::last_write_time(file, ec);
    return ec ? fs::file_time_type{} : t;
}

// The key of a thumbnail made from `sources` (sorted paths): their paths and contents.
std::string keyOf(const std::vector<std::string>& sources, ThumbnailKind kind, int pixels) {
    Hash h;
    h.text(kThumbnailVersion);
    h.text(std::to_string(pixels) + (kind == ThumbnailKind::Material ? "m" : "t"));
    for (const std::string& file : sources) {
        // A file that is not there (a texture named but missing) counts as missing: when it
        // appears, its stamp changes and the thumbnail is made again.
        std::optional<std::string> bytes = readBytes(file);
        h.text(file);
        h.text(bytes ? "+" + *bytes : std::string("missing"));
    }
    return h.hex();
}

// The file that lists what `file`, as it is now, was made from: named by its path and bytes.
std::optional<fs::path> sourceListOf(const std::string& file, const fs::path& cacheDir) {
    std::optional<std::string> bytes = readBytes(file);
    if (!bytes) return std::nullopt;
    Hash h;
    h.text(kThumbnailVersion);
    h.text(file);
    h.text(*bytes);
    return cacheDir / (h.hex() + ".sources");
}

std::vector<std::string> readLines(const fs::path& file) {
    std::vector<std::string> lines;
    std::ifstream in(file);
    for (std::string line; std::getline(in, line);)
        if (!line.empty()) lines.push_back(line);
    return lines;
}

bool writePngAtomically(const fs::path& file, const Image& image) {
    fs::path temporary =
        file.parent_path() / (file.stem().string() + ".tmp" + std::to_string(getpid()) + ".png");
    if (!writePng(temporary.string(), image)) return false;
    std::error_code ec;
    fs::rename(temporary, file, ec);
    return !ec;
}

// [SECTION] Drawing
// A box filter down to fit `pixels` (keeping the aspect), centred on a clear square.
Image scaledDown(const Image& from, int pixels) {
    Image to;
    to.width = to.height = pixels;
    to.rgba.assign(size_t(pixels) * pixels * 4, 0);
    if (from.width <= 0 || from.height <= 0) return to;
    float scale = float(pixels) / float(std::max(from.width, from.height));
    int w = std::max(1, int(from.width * scale)), h = std::max(1, int(from.height * scale));
    int x0 = (pixels - w) / 2, y0 = (pixels - h) / 2;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            int sx0 = x * from.width / w, sx1 = std::max(sx0 + 1, (x + 1) * from.width / w);
            int sy0 = y * from.height / h, sy1 = std::max(sy0 + 1, (y + 1) * from.height / h);
            unsigned sum[4] = {};
            for (int sy = sy0; sy < sy1; ++sy)
                for (int sx = sx0; sx < sx1; ++sx)
                    for (int c = 0; c < 4; ++c)
                        sum[c] += from.rgba[(size_t(sy) * from.width + sx) * 4 + c];
            unsigned n = unsigned((sx1 - sx0) * (sy1 - sy0));
            for (int c = 0; c < 4; ++c)
                to.rgba[(size_t(y0 + y) * pixels + x0 + x) * 4 + c] = uint8_t(sum[c] / n);
        }
    return to;
}

// The material on a sphere, lit from the upper left as the graph's previews are. The worker's
// assets and renderer live as long as it does: a texture many materials share is read once,
// the engine's programs are built once; whatever changed on disk is read again first.
Image drawMaterial(const std::string& file, ThumbnailTools& tools, int pixels,
                   std::vector<std::string>& sources) {
    AssetCache& assets = tools.assets;
    assets.poll(std::chrono::milliseconds(0));
    std::shared_ptr<Material> material = assets.material(file);
    PreviewScene preview = makePreviewScene();
    preview.scene.node(preview.ball).renderers[0].material = material;
    if (!tools.renderer) {
        tools.renderer = std::make_unique<Renderer>(assets);
        tools.renderer->globalKeywordsApply =
            false;  // the main thread's; a thumbnail shows the file
    }
    RenderTarget target(pixels, pixels);
    tools.renderer->render(preview.scene, sceneCameraView(preview.scene, preview.camera, 1.0f),
                           target);
    sources = assets.filesOf(*material);
    return target.readPixels();
}

}  // namespace

bool hasThumbnail(const fs::path& file, ThumbnailKind* kind) {
    std::string ext = file.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    ThumbnailKind k = ThumbnailKind::Texture;
    if (ext == ".mat")
        k = ThumbnailKind::Material;
    else if (ext != ".png" && ext != ".jpg" && ext != ".jpeg" && ext != ".tga" && ext != ".bmp" &&
             ext != ".hdr" && ext != ".exr")
        return false;
    if (kind) *kind = k;
    return true;
}

ThumbnailTools::ThumbnailTools() = default;
ThumbnailTools::~ThumbnailTools() = default;

ThumbnailImage makeThumbnail(const std::string& file, ThumbnailKind kind, const fs::path& cacheDir,
                             ThumbnailTools& tools, int pixels) {
    auto start = std::chrono::steady_clock::now();
    ThumbnailImage made;
    made.file = file;
    std::error_code ec;
    fs::create_directories(cacheDir, ec);
    std::optional<fs::path> list = sourceListOf(file, cacheDir);
    std::vector<std::string> sources;
    if (list && fs::exists(*list, ec)) sources = readLines(*list);
    std::optional<std::string> key;
    if (!sources.empty()) key = keyOf(sources, kind, pixels);
    std::vector<Diagnostic> problems;
    if (key && fs::exists(cacheDir / (*key + ".png"), ec)) {
        std::optional<Image> cached = loadImage((cacheDir / (*key + ".png")).string(), problems);
        if (cached && cached->width == pixels && cached->height == pixels) {
            made.image = std::move(*cached);
            made.fromCache = true;
        }
    }
    if (!made.fromCache) {
        if (kind == ThumbnailKind::Material) {
            made.image = drawMaterial(file, tools, pixels, sources);
        } else {
            std::optional<Image> image = loadImage(file, problems);
            made.failed = !image;
            if (image) made.image = scaledDown(*image, pixels);
            sources = {file};
        }
        // A material that could not be read names no file: its own is always a source.
        if (std::find(sources.begin(), sources.end(), file) == sources.end()) {
            sources.push_back(file);
            std::sort(sources.begin(), sources.end());
        }
        key = keyOf(sources, kind, pixels);
        if (!made.failed && key && list) {
            std::string lines;
            for (const std::string& s : sources) lines += s + "\n";
            writePngAtomically(cacheDir / (*key + ".png"), made.image);
            writeFileAtomically(*list, lines);
        }
    }
    for (const std::string& s : sources) made.sources.push_back({s, stampOf(s)});
    made.milliseconds =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return made;
}

// [SECTION] The worker and the frame thread
Thumbnails::Thumbnails(fs::path root) : mCacheDir(std::move(root) / ".loom" / "thumbnails") {
    GLFWwindow* current = glfwGetCurrentContext();
    glfwWindowHint(GLFW_VISIBLE, GLFW_FALSE);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    glfwWindowHint(GLFW_SRGB_CAPABLE, GLFW_TRUE);
    for (GLFWwindow*& context : mContexts)
        context = glfwCreateWindow(16, 16, "Loom thumbnails", nullptr, nullptr);
    glfwDefaultWindowHints();
    glfwMakeContextCurrent(current);
    for (int lane = 0; lane < 2; ++lane)
        if (mContexts[lane]) mWorkers[lane] = std::thread([this, lane] { work(Lane(lane)); });
}

Thumbnails::~Thumbnails() {
    {
        std::lock_guard<std::mutex> lock(mMutex);
        mStop = true;
    }
    mWake.notify_all();
    for (std::thread& worker : mWorkers)
        if (worker.joinable()) worker.join();
    for (GLFWwindow* context : mContexts)
        if (context) glfwDestroyWindow(context);
    mShown.clear();  // their textures, in the frame thread's context
}

// Two workers, each with a GL context of its own. The background one draws the folder's
// thumbnails with a lower priority than the editor's frames (Linux: per thread) and rests
// after each; the other draws only files that changed — what the user just edited — at the
// editor's own priority.
void Thumbnails::work(Lane lane) {
    if (lane == Lane::Background) setpriority(PRIO_PROCESS, 0, 10);
    glfwMakeContextCurrent(mContexts[int(lane)]);
    auto tools = std::make_unique<ThumbnailTools>();
    auto waiting = [this, lane] {
        return lane == Lane::Changed ? !mChanged.empty() : !mSoon.empty() || !mLater.empty();
    };
    for (;;) {
        std::string file;
        uint64_t seq = 0;
        {
            std::unique_lock<std::mutex> lock(mMutex);
            mWake.wait(lock, [&] { return mStop || waiting(); });
            if (mStop) break;
            std::deque<std::string>& from = lane == Lane::Changed ? mChanged
                                            : mSoon.empty()       ? mLater
                                                                  : mSoon;
            file = from.front();
            from.pop_front();
            seq = mSeq[file];
            ++mWorking;
        }
        ThumbnailKind kind = ThumbnailKind::Texture;
        hasThumbnail(file, &kind);
        ThumbnailImage made;
        try {
            made = makeThumbnail(file, kind, mCacheDir, *tools, kPixels);
        } catch (const std::exception&) {  // a stranger's file must not end the editor
            made.file = file;
            made.failed = true;
        }
        made.seq = seq;
        if (std::getenv("LOOM_THUMBNAIL_LOG"))
            std::fprintf(stderr, "thumbnail %s: %.1f ms%s\n", file.c_str(), made.milliseconds,
                         made.fromCache ? " (cache)" : "");
        std::unique_lock<std::mutex> lock(mMutex);
        double took = made.milliseconds;
        bool drew = !made.fromCache && !made.failed;
        mDone.push_back(std::move(made));
        --mWorking;
        // A few at a time: after drawing one, as long a rest, so the editor's frames (which
        // share llvmpipe, and its locks, with this context) keep at least half the machine.
        if (drew && lane == Lane::Background)
            mWake.wait_for(lock, std::chrono::duration<double, std::milli>(took),
                           [this] { return mStop; });
    }
    tools.reset();  // its GL objects go while the context is current
    glfwMakeContextCurrent(nullptr);
}

// Three lines: a changed file goes to the changed files' worker; the background one takes
// what is on screen in the order it was drawn, then the rest. Each request is numbered: an
// image made for an older one than the newest is not shown.
void Thumbnails::queue(const std::string& file, Priority priority) {
    {
        std::lock_guard<std::mutex> lock(mMutex);
        auto has = [&](const std::deque<std::string>& q) {
            return std::find(q.begin(), q.end(), file) != q.end();
        };
        auto drop = [&](std::deque<std::string>& q) {
            if (auto it = std::find(q.begin(), q.end(), file); it != q.end()) q.erase(it);
        };
        if (priority == Priority::Changed) {
            drop(mSoon), drop(mLater);
            if (!has(mChanged)) mChanged.push_back(file);
            mSeq[file] = ++mRequests;
        } else if (!has(mChanged)) {
            if (priority == Priority::Later && !has(mSoon) && !has(mLater)) {
                mLater.push_back(file);
            } else if (priority == Priority::Soon && !has(mSoon)) {
                drop(mLater);
                mSoon.push_back(file);
            }
            if (!mSeq.count(file)) mSeq[file] = ++mRequests;
        }
        mShown[file].seq = mSeq[file];
    }
    mShown[file].queued = true;
    mWake.notify_all();
}

unsigned Thumbnails::texture(const std::string& file, bool soon) {
    auto it = mShown.find(file);
    if (it == mShown.end()) {
        queue(file, soon ? Priority::Soon : Priority::Later);
        mShown[file].soon = soon;
        return 0;
    }
    // Asked for again once on screen: ahead of those that are not.
    if (soon && !it->second.texture && it->second.queued && !it->second.soon) {
        it->second.soon = true;
        queue(file, Priority::Soon);
    }
    return it->second.texture ? it->second.texture->id() : 0;
}

int Thumbnails::revision(const std::string& file) const {
    auto it = mShown.find(file);
    return it == mShown.end() ? 0 : it->second.revision;
}

void Thumbnails::update() {
    std::vector<ThumbnailImage> done;
    {
        std::lock_guard<std::mutex> lock(mMutex);
        done.swap(mDone);
    }
    for (ThumbnailImage& made : done) {
        Shown& shown = mShown[made.file];
        if (made.seq < shown.seq) continue;  // the file changed since: a newer one is coming
        shown.queued = shown.soon = false;
        shown.sources = std::move(made.sources);
        ++(made.failed ? mStats.failed : made.fromCache ? mStats.fromCache : mStats.drawn);
        if (made.failed) continue;
        if (!shown.texture) shown.texture = std::make_unique<UiTexture>();
        shown.texture->set(made.image);
        ++shown.revision;
    }
    checkSources();
}

// Every 250 ms: a thumbnail whose files carry other stamps than when it was made goes first.
void Thumbnails::checkSources() {
    auto now = std::chrono::steady_clock::now();
    if (now - mLastCheck < std::chrono::milliseconds(250)) return;
    mLastCheck = now;
    std::map<std::string, fs::file_time_type> stamps;  // a file many share is looked at once
    for (auto& [file, shown] : mShown) {
        if (shown.queued) continue;
        bool changed = false;
        for (const auto& [source, stamp] : shown.sources) {
            auto it = stamps.find(source);
            if (it == stamps.end()) it = stamps.emplace(source, stampOf(source)).first;
            changed = changed || it->second != stamp;
        }
        if (changed) queue(file, Priority::Changed);
    }
}

Thumbnails::Stats Thumbnails::stats() const {
    Stats s = mStats;
    std::lock_guard<std::mutex> lock(mMutex);
    s.busy =
        mWorking > 0 || !mSoon.empty() || !mLater.empty() || !mChanged.empty() || !mDone.empty();
    return s;
}

}  // namespace loom::editor
