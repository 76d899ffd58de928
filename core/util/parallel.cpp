#include "lodlab/parallel.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace lod {

unsigned default_thread_count() {
    unsigned n = std::thread::hardware_concurrency();
    return n > 0 ? n : 1;
}

unsigned threads_per_job(unsigned threads, size_t jobs) {
    if (threads == 0) threads = default_thread_count();
    return std::max(1u, unsigned(threads / std::max<size_t>(1, jobs)));
}

void parallel_for(size_t count, unsigned threads, const std::function<void(size_t)>& body) {
    if (threads == 0) threads = default_thread_count();
    threads = unsigned(std::min<size_t>(threads, count));
    if (threads <= 1) {
        for (size_t i = 0; i < count; ++i)
            body(i);
        return;
    }
    std::atomic<size_t> next{0};
    std::atomic<bool> failed{false};
    std::mutex error_mutex;
    size_t error_index = count;
    std::exception_ptr error;
    auto worker = [&] {
        for (size_t i; !failed && (i = next.fetch_add(1)) < count;) {
            try {
                body(i);
            } catch (...) {
                std::lock_guard<std::mutex> lock(error_mutex);
                if (i < error_index) {
                    error_index = i;
                    error = std::current_exception();
                }
                failed = true;
            }
        }
    };
    std::vector<std::thread> pool;
    pool.reserve(threads - 1);
    for (unsigned t = 1; t < threads; ++t)
        pool.emplace_back(worker);
    worker(); // the calling thread works too
    for (std::thread& t : pool)
        t.join();
    if (error) std::rethrow_exception(error);
}

} // namespace lod
