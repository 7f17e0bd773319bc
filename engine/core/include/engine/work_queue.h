#pragma once
// A few worker threads that run jobs in the order given; `run` returns the job's future. The
// destructor lets the jobs already started finish and drops the rest (their futures then hold
// a broken promise).
#include <condition_variable>
#include <deque>
#include <functional>
#include <future>
#include <mutex>
#include <thread>
#include <vector>

namespace loom {

class WorkQueue {
public:
    explicit WorkQueue(unsigned threads) {
        for (unsigned i = 0; i < std::max(1u, threads); ++i)
            mThreads.emplace_back([this] { work(); });
    }
    ~WorkQueue() {
        {
            std::lock_guard lock(mMutex);
            mStopping = true;
            mJobs.clear();
        }
        mWake.notify_all();
        for (std::thread& t : mThreads) t.join();
    }
    WorkQueue(const WorkQueue&) = delete;
    WorkQueue& operator=(const WorkQueue&) = delete;

    template <class F>
    auto run(F job) -> std::future<decltype(job())> {
        auto task = std::make_shared<std::packaged_task<decltype(job())()>>(std::move(job));
        auto result = task->get_future();
        {
            std::lock_guard lock(mMutex);
            mJobs.emplace_back([task] { (*task)(); });
        }
        mWake.notify_one();
        return result;
    }

private:
    void work() {
        for (;;) {
            std::function<void()> job;
            {
                std::unique_lock lock(mMutex);
                mWake.wait(lock, [this] { return mStopping || !mJobs.empty(); });
                if (mStopping) return;
                job = std::move(mJobs.front());
                mJobs.pop_front();
            }
            job();
        }
    }

    std::mutex mMutex;
    std::condition_variable mWake;
    std::deque<std::function<void()>> mJobs;
    bool mStopping = false;
    std::vector<std::thread> mThreads;
};

}  // namespace loom
