// lodlab core: a minimal work-sharing loop for building several sequences at once.
//
// Each method's sequence is built by one thread from start to end, so the output of every job is
// what a serial run gives, whatever the thread count: parallelism only changes when a job runs,
// never what it computes.
#pragma once

#include <cstddef>
#include <functional>

namespace lod {

/// std::thread::hardware_concurrency(), or 1 when the platform does not say.
unsigned default_thread_count();

/// The threads each of `jobs` jobs run at once may use of `threads` (0: default_thread_count()):
/// a job's share of them, at least 1. Jobs given fewer methods than threads use the rest within
/// themselves (the fold estimates of a build, the levels of a measured error).
unsigned threads_per_job(unsigned threads, size_t jobs);

/// Runs body(i) for every i in [0, count) on up to `threads` threads (0: default_thread_count()),
/// taking indices in increasing order as threads come free. Returns when all are done. If a body
/// throws, the remaining indices are skipped and the exception of the lowest failing index is
/// rethrown here.
void parallel_for(size_t count, unsigned threads, const std::function<void(size_t)>& body);

} // namespace lod
