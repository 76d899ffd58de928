// lodlab core, internal: a pool of helper threads that run many small batches of a loop, for
// work too fine to start threads for each time (the fold budget's estimates of one collapse:
// docs/engine.md, folds). Include only from core/*.cpp.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace lod {
namespace detail {

class WorkerPool {
public:
    /// `threads` in all, the caller of run() included: threads - 1 helpers (none for 0 or 1).
    explicit WorkerPool(unsigned threads);
    ~WorkerPool();
    WorkerPool(const WorkerPool&) = delete;
    WorkerPool& operator=(const WorkerPool&) = delete;

    /// Threads that run() uses, the caller's included.
    unsigned threads() const { return unsigned(helpers_.size()) + 1; }
    /// Runs job(i) for every i in [0, count) on the helpers and the calling thread, and returns
    /// when all are done. Which thread runs which i is not fixed, so job(i) must write only what
    /// belongs to i. The job must not throw.
    void run(size_t count, const std::function<void(size_t)>& job);

private:
    void help();
    void work(std::unique_lock<std::mutex>& lock);

    std::vector<std::thread> helpers_;
    std::mutex mutex_;
    std::condition_variable start_, finished_;
    const std::function<void(size_t)>* job_ = nullptr;
    size_t count_ = 0, next_ = 0;        // the batch, and its next index (under mutex_)
    uint64_t batch_ = 0;                 // counts the batches, so that a helper takes each once
    std::atomic<uint64_t> published_{0}; // batch_, for the helpers to watch while they spin
    std::atomic<unsigned> busy_{0};      // helpers inside a batch
    unsigned sleeping_ = 0;              // helpers waiting on start_ (under mutex_)
    bool stop_ = false;
};

} // namespace detail
} // namespace lod
