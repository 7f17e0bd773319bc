#pragma once
// Where a process's start-up time goes, for `loom bench open` (docs/benchmarks.md): the time
// since the process started (or since the moment a parent that launched it gave in
// LOOM_START_NS), and the time spent in each part of the work, summed over every thread that
// did it (so parts done in parallel can add up to more than the wall time).
//
//     { loom::startup::Timed t(loom::startup::Part::Textures); decode(...); }
//     double ms = loom::startup::sinceStart();
#include <chrono>
#include <string>
#include <vector>

namespace loom::startup {

enum class Part {
    Window,      // the window and its GL context
    Scene,       // glTF, meshes, materials, effect files (textures apart)
    Textures,    // image files decoded
    Graphs,      // graph materials compiled to effect text (an importer's work)
    Validation,  // GLSL variants validated to SPIR-V (glslang)
    Programs,    // GL programs compiled and linked
    Uploads,     // textures sent to the GPU, mipmaps made
    Count
};
const char* partName(Part part);  // "window", "scene", ... (the JSON keys)

// Milliseconds since the process started: from LOOM_START_NS (CLOCK_MONOTONIC nanoseconds a
// parent read before it started this process), else from the kernel's record of the start.
double sinceStart();

void add(Part part, double ms);  // thread-safe
double total(Part part);

// Adds the time from its construction to its destruction to `part`.
class Timed {
public:
    explicit Timed(Part part) : mPart(part), mStart(std::chrono::steady_clock::now()) {}
    ~Timed();
    Timed(const Timed&) = delete;
    Timed& operator=(const Timed&) = delete;

private:
    Part mPart;
    std::chrono::steady_clock::time_point mStart;
};

// Named moments in order ("main", "window", "scene loaded", "first frame", ...), each at
// sinceStart().
void mark(const std::string& name);
std::vector<std::pair<std::string, double>> marks();

}  // namespace loom::startup
