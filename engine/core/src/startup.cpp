#include "engine/startup.h"

#include <time.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <sstream>

namespace loom::startup {

namespace {

double monotonicMs(clockid_t clock) {
    timespec t{};
    clock_gettime(clock, &t);
    return double(t.tv_sec) * 1e3 + double(t.tv_nsec) / 1e6;
}

// The process's start on CLOCK_MONOTONIC, in ms: LOOM_START_NS when a parent gave it, else the
// kernel's start time (field 22 of /proc/self/stat, clock ticks since boot) moved from
// CLOCK_BOOTTIME onto CLOCK_MONOTONIC.
double startMs() {
    if (const char* given = std::getenv("LOOM_START_NS"); given && *given)
        return double(std::strtoull(given, nullptr, 10)) / 1e6;
    std::ifstream stat("/proc/self/stat");
    std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
    size_t close = text.rfind(')');  // the command name may hold spaces
    if (close == std::string::npos) return monotonicMs(CLOCK_MONOTONIC);
    std::istringstream fields(text.substr(close + 2));
    std::string field;
    for (int i = 3; i <= 22 && fields >> field; ++i) {
    }
    double ticks = double(std::strtoull(field.c_str(), nullptr, 10));
    double bootMs = ticks * 1e3 / double(sysconf(_SC_CLK_TCK));
    return bootMs - (monotonicMs(CLOCK_BOOTTIME) - monotonicMs(CLOCK_MONOTONIC));
}

const double gStart = startMs();
std::array<std::atomic<double>, size_t(Part::Count)> gParts{};
std::mutex gMarksMutex;
std::vector<std::pair<std::string, double>> gMarks;

}  // namespace

const char* partName(Part part) {
    switch (part) {
        case Part::Window: return "window";
        case Part::Scene: return "scene";
        case Part::Textures: return "textures";
        case Part::Graphs: return "graphs";
        case Part::Validation: return "validation";
        case Part::Programs: return "programs";
        case Part::Uploads: return "uploads";
        case Part::Count: break;
    }
    return "?";
}

double sinceStart() {
    return monotonicMs(CLOCK_MONOTONIC) - gStart;
}

void add(Part part, double ms) {
    std::atomic<double>& sum = gParts[size_t(part)];
    double old = sum.load();
    while (!sum.compare_exchange_weak(old, old + ms)) {
    }
}

double total(Part part) {
    return gParts[size_t(part)].load();
}

Timed::~Timed() {
    add(mPart, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - mStart)
                   .count());
}

void mark(const std::string& name) {
    double at = sinceStart();
    std::lock_guard lock(gMarksMutex);
    gMarks.emplace_back(name, at);
}

std::vector<std::pair<std::string, double>> marks() {
    std::lock_guard lock(gMarksMutex);
    return gMarks;
}

}  // namespace loom::startup
