// lodview: sequences built in the background while the window keeps drawing.
#pragma once

#include "lodlab/level_error.h"
#include "lodlab/sequence.h"
#include "lodlab/simplify.h"

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace lodapp {

/// Batches of methods built on lod::parallel_for, each batch in a thread of its own, so that the
/// caller (the UI thread) never waits for one. A sequence is handed out (take_finished) as soon
/// as its collapses are done, and its measured error (level_error.h) follows once measured
/// (take_readings), so that a build shows its levels without waiting for the measuring. A cancel
/// stops every running build within about 1 % of its collapses, or one measured level, and
/// discards what it had not handed out; cancel_job() does so for one method.
class BuildQueue {
public:
    /// Measuring: the sequence is handed out, its measured error is being computed.
    enum class State { Queued, Running, Measuring, Done, Failed, Cancelled };
    /// A job in this state still has work ahead (busy() is true while one does).
    static bool in_flight(State s) { return s == State::Queued || s == State::Running || s == State::Measuring; }
    /// The share of a job's progress that its collapses take; the measured error takes the rest.
    static constexpr double kCollapseShare = 0.75;
    struct Job {
        lod::MethodDescriptor method;
        /// fraction done: collapses up to kCollapseShare, then the measured error (level_error.h)
        std::atomic<double> progress{0.0};
        std::atomic<State> state{State::Queued};
        std::atomic<bool> stop{false}; ///< cancel_job(): this job alone is to stop
        std::string error;             ///< Failed: what went wrong (written before state)
        std::unique_ptr<lod::ProgressiveSequence> result;
        /// the measured copy of `result`, once measured (only its readings are handed out)
        std::unique_ptr<lod::ProgressiveSequence> measured;
        bool taken = false, readings_taken = false;
    };

    BuildQueue() = default;
    BuildQueue(const BuildQueue&) = delete;
    BuildQueue& operator=(const BuildQueue&) = delete;
    ~BuildQueue() { cancel(); }

    /// The fold budget of every build (lod::SimplifyOptions::fold_budget_percent; 0: off).
    double fold_budget_percent = lod::kDefaultFoldBudgetPercent;
    /// Called from a worker thread whenever a job hands something out or ends (the window wakes
    /// its event loop with it); set before the first enqueue.
    std::function<void()> notify;
    /// A new base mesh: cancels and forgets everything queued for the old one.
    void reset(std::shared_ptr<const lod::Mesh> base);
    /// Queues the methods not built, queued or running yet, as one batch on `threads` threads (0:
    /// the hardware's), in the order given (put the one on screen first).
    void enqueue(const std::vector<lod::MethodDescriptor>& methods, unsigned threads = 0);
    /// True when `method` is queued or running (its sequence is not handed out yet).
    bool pending(const lod::MethodDescriptor& method) const;
    /// The same, by the method's name (lod::MethodDescriptor::name()).
    bool pending_name(const std::string& name) const;
    /// True while any job is queued, running or measuring.
    bool busy() const;
    /// Stops every build (within about 1 % of its collapses) and waits for the threads.
    void cancel();
    /// Stops the jobs of `method` that are queued, running or measuring, without waiting: each
    /// ends within about 1 % of its collapses (or one measured level) and hands out nothing more.
    void cancel_job(const std::string& name);
    void cancel_job(const lod::MethodDescriptor& method) { cancel_job(method.name()); }
    /// The sequences built since the last call (UI thread), and the errors of failed builds.
    /// A sequence may come before its measured error: see take_readings().
    std::vector<std::unique_ptr<lod::ProgressiveSequence>> take_finished(std::vector<std::string>* errors = nullptr);
    /// The measured error of sequences handed out earlier, since the last call: each entry is a
    /// measured copy of one of them (same method); copy_readings() moves its readings over.
    std::vector<std::unique_ptr<lod::ProgressiveSequence>> take_readings();
    /// Puts the measured readings of `from` into `to` (the same sequence, unmeasured) and derives
    /// `to`'s per-level errors from them.
    static void copy_readings(const lod::ProgressiveSequence& from, lod::ProgressiveSequence* to);
    /// Every job of the current mesh, for progress display.
    const std::vector<std::unique_ptr<Job>>& jobs() const { return jobs_; }

private:
    /// The meter of the current base (its samples and closest-point tree), made by the first
    /// build that measures and shared by every later one.
    std::shared_ptr<const lod::LevelErrorMeter> meter(const std::shared_ptr<const lod::Mesh>& base);
    std::shared_ptr<const lod::Mesh> base_;
    std::shared_ptr<const lod::LevelErrorMeter> meter_;
    std::mutex meter_mutex_;
    std::vector<std::unique_ptr<Job>> jobs_;
    std::vector<std::thread> threads_;
    std::shared_ptr<std::atomic<bool>> cancel_ = std::make_shared<std::atomic<bool>>(false);
    mutable std::mutex mutex_; // guards Job::result between a worker and take_finished
};

} // namespace lodapp
