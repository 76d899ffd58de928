// lodlab core: a pool of helper threads for many small batches (see worker_pool.h).
#include "util/worker_pool.h"

namespace lod {
namespace detail {

namespace {

// A pause between two looks at a flag another core will set.
inline void relax() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#else
    std::this_thread::yield();
#endif
}

// Looks before a helper sleeps (and the caller waits): the batches come a few tens of
// microseconds apart, less than a wake-up from a condition variable takes.
constexpr int kSpin = 4000;

} // namespace

WorkerPool::WorkerPool(unsigned threads) {
    for (unsigned i = 1; i < threads; ++i)
        helpers_.emplace_back([this] { help(); });
}

WorkerPool::~WorkerPool() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stop_ = true;
        published_.store(UINT64_MAX, std::memory_order_release);
    }
    start_.notify_all();
    for (std::thread& t : helpers_)
        t.join();
}

// Takes the batch's indices one at a time until none is left (`lock` holds mutex_ on entry and
// on return).
void WorkerPool::work(std::unique_lock<std::mutex>& lock) {
    while (next_ < count_) {
        size_t i = next_++;
        const std::function<void(size_t)>* job = job_;
        lock.unlock();
        (*job)(i);
        lock.lock();
    }
}

void WorkerPool::help() {
    uint64_t seen = 0;
    for (;;) {
        for (int i = 0; i < kSpin && published_.load(std::memory_order_acquire) == seen; ++i)
            relax();
        std::unique_lock<std::mutex> lock(mutex_);
        if (!stop_ && batch_ == seen) {
            ++sleeping_;
            start_.wait(lock, [&] { return stop_ || batch_ != seen; });
            --sleeping_;
        }
        if (stop_) return;
        // A helper that comes after its batch is done finds no index left and goes back to
        // waiting; run() waits only for the helpers inside a batch, not for every one to come.
        seen = batch_;
        busy_.fetch_add(1, std::memory_order_relaxed);
        work(lock);
        if (busy_.fetch_sub(1, std::memory_order_acq_rel) == 1) finished_.notify_all();
    }
}

void WorkerPool::run(size_t count, const std::function<void(size_t)>& job) {
    if (helpers_.empty() || count < 2) {
        for (size_t i = 0; i < count; ++i)
            job(i);
        return;
    }
    std::unique_lock<std::mutex> lock(mutex_);
    job_ = &job;
    count_ = count;
    next_ = 0;
    ++batch_;
    published_.store(batch_, std::memory_order_release);
    if (sleeping_ > 0) start_.notify_all();
    work(lock);
    if (busy_.load(std::memory_order_acquire) > 0) {
        lock.unlock();
        for (int i = 0; i < kSpin && busy_.load(std::memory_order_acquire) > 0; ++i)
            relax();
        lock.lock();
        finished_.wait(lock, [&] { return busy_.load(std::memory_order_acquire) == 0; });
    }
    job_ = nullptr;
    count_ = 0;
}

} // namespace detail
} // namespace lod
