#pragma once
// Thumbnails for the asset browser (docs/editor.md): a material drawn on a lit sphere by the
// real renderer, a texture scaled down. Made on a worker thread with a GL context of its own
// (a hidden window), so the editor's frames do not wait for a graph compile, glslang or a GL
// program link; the frame thread only uploads the finished images (a few kilobytes each). A
// second worker draws only files that changed, at the editor's priority.
//
// Cached on disk under `<project root>/.loom/thumbnails/`, keyed by content: the hash of the
// file and of every file it was made from (the effect and its includes, textures, a graph's
// node files, the engine's own shaders). A warm start reads the image back, draws nothing.
// Every 250 ms the files a shown thumbnail was made from are looked at; one that changed is
// made again, ahead of the others, while the old image stays on screen.
//
//     editor::Thumbnails thumbnails(projectRoot);   // the editor's window current
//     unsigned texture = thumbnails.texture(file);  // 0 until made
//     thumbnails.update();                          // once a frame
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "engine/assets.h"
#include "engine/gpu.h"
#include "engine/image.h"
#include "engine/renderer.h"

struct GLFWwindow;

namespace loom::editor {

enum class ThumbnailKind { Material, Texture };

// Which files get a thumbnail, by extension (".mat", ".png", ...); nullptr-like false else.
bool hasThumbnail(const std::filesystem::path& file, ThumbnailKind* kind = nullptr);

// A file's thumbnail as the worker made it: its pixels, what it was made from (with their
// stamps, to notice changes) and whether it came from the disk cache.
struct ThumbnailImage {
    std::string file;
    Image image;
    std::vector<std::pair<std::string, std::filesystem::file_time_type>> sources;
    bool fromCache = false;
    bool failed = false;  // the file could not be drawn (the old image, if any, stays)
    double milliseconds = 0.0;
    uint64_t seq = 0;  // the request it answers (Thumbnails)
};

// What drawing thumbnails keeps from one to the next: the assets read, the programs built.
struct ThumbnailTools {
    ThumbnailTools();
    ~ThumbnailTools();
    AssetCache assets;
    std::unique_ptr<Renderer> renderer;
};

// Makes one thumbnail (on the thread whose GL context is current): looks in `cacheDir`,
// draws it when it is not there, and stores it. For the worker and tests.
ThumbnailImage makeThumbnail(const std::string& file, ThumbnailKind kind,
                             const std::filesystem::path& cacheDir, ThumbnailTools& tools,
                             int pixels);

class Thumbnails {
public:
    static constexpr int kPixels = 96;

    // Starts the worker; the window's GL context must be current (the editor's).
    explicit Thumbnails(std::filesystem::path root);
    ~Thumbnails();
    Thumbnails(const Thumbnails&) = delete;
    Thumbnails& operator=(const Thumbnails&) = delete;

    // `file`'s thumbnail as a GL texture of the frame thread's context, 0 until made. The
    // first call asks for it; `soon` puts it ahead of the others (it is on screen).
    unsigned texture(const std::string& file, bool soon = true);
    // How many times `file`'s image was replaced (0: none yet), for scripts.
    int revision(const std::string& file) const;

    // Once a frame, on the frame thread: uploads what the worker finished, and
    // asks again for thumbnails whose files changed (every 250 ms).
    void update();

    struct Stats {
        int drawn = 0, fromCache = 0, failed = 0;  // by the workers, since the start
        bool busy = false;                         // the worker has work queued or under way
    };
    Stats stats() const;
    const std::filesystem::path& cacheDir() const { return mCacheDir; }

private:
    struct Shown {
        std::unique_ptr<UiTexture> texture;  // null until made
        int revision = 0;
        std::vector<std::pair<std::string, std::filesystem::file_time_type>> sources;
        bool queued = false, soon = false;
        uint64_t seq = 0;  // the newest request's number
    };
    enum class Priority { Changed, Soon, Later };
    enum class Lane { Background, Changed };
    void work(Lane lane);
    void queue(const std::string& file, Priority priority);
    void checkSources();

    std::filesystem::path mCacheDir;
    std::map<std::string, Shown> mShown;  // frame thread only
    Stats mStats;                         // frame thread only
    std::chrono::steady_clock::time_point mLastCheck{};

    // Shared with the worker, under mMutex.
    mutable std::mutex mMutex;
    std::condition_variable mWake;
    std::deque<std::string> mSoon, mLater, mChanged;
    std::map<std::string, uint64_t> mSeq;  // each file's newest request
    uint64_t mRequests = 0;
    std::vector<ThumbnailImage> mDone;
    int mWorking = 0;
    bool mStop = false;

    GLFWwindow* mContexts[2] = {};  // the workers' (hidden windows)
    std::thread mWorkers[2];
};

}  // namespace loom::editor
