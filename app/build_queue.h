// lodview: sequences built in the background while the window keeps drawing.
#pragma once

#include "lodlab/sequence.h"
#include "lodlab/simplify.h"

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace lodapp {

/// Batches of methods built on lod::parallel_for, each batch in a thread of its own, so that the
/// caller (the UI thread) never waits for one. Results are collected with take_finished(); a
/// cancel stops every running build within about 1 % of its collapses and discards it.
class BuildQueue {
public:
    enum class State { Queued, Running, Done, Failed, Cancelled };
    struct Job {
        lod::MethodDescriptor method;
        /// fraction done: collapses up to 0.75, then the measured error (level_error.h)
        std::atomic<double> progress{0.0};
        std::atomic<State> state{State::Queued};
        std::string error; ///< Failed: what went wrong (written before state)
        std::unique_ptr<lod::ProgressiveSequence> result;
        bool taken = false;
    };

    BuildQueue() = default;
    BuildQueue(const BuildQueue&) = delete;
    BuildQueue& operator=(const BuildQueue&) = delete;
    ~BuildQueue() { cancel(); }

    /// The fold budget of every build (lod::SimplifyOptions::fold_budget_percent; 0: off).
    double fold_budget_percent = lod::kDefaultFoldBudgetPercent;
    /// A new base mesh: cancels and forgets everything queued for the old one.
    void reset(std::shared_ptr<const lod::Mesh> base);
    /// Queues the methods not built, queued or running yet, as one batch on `threads` threads (0:
    /// the hardware's), in the order given (put the one on screen first).
    void enqueue(const std::vector<lod::MethodDescriptor>& methods, unsigned threads = 0);
    /// True when `method` is queued or running.
    bool pending(const lod::MethodDescriptor& method) const;
    bool busy() const;
    /// Stops every build (within about 1 % of its collapses) and waits for the threads.
    void cancel();
    /// The sequences finished since the last call (UI thread), and the errors of failed builds.
    std::vector<std::unique_ptr<lod::ProgressiveSequence>> take_finished(std::vector<std::string>* errors = nullptr);
    /// Every job of the current mesh, for progress display.
    const std::vector<std::unique_ptr<Job>>& jobs() const { return jobs_; }

private:
    std::shared_ptr<const lod::Mesh> base_;
    std::vector<std::unique_ptr<Job>> jobs_;
    std::vector<std::thread> threads_;
    std::shared_ptr<std::atomic<bool>> cancel_ = std::make_shared<std::atomic<bool>>(false);
    mutable std::mutex mutex_; // guards Job::result between a worker and take_finished
};

} // namespace lodapp
