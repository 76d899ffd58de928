// lodview: sequences built in the background (see build_queue.h).
#include "build_queue.h"

#include "lodlab/level_error.h"

#include "lodlab/parallel.h"
#include "lodlab/simplify.h"

#include <algorithm>

namespace lodapp {

void BuildQueue::reset(std::shared_ptr<const lod::Mesh> base) {
    cancel();
    jobs_.clear();
    base_ = std::move(base);
    std::lock_guard<std::mutex> lock(meter_mutex_);
    meter_.reset();
}

std::shared_ptr<const lod::LevelErrorMeter> BuildQueue::meter(const std::shared_ptr<const lod::Mesh>& base) {
    std::lock_guard<std::mutex> lock(meter_mutex_);
    if (!meter_) meter_ = std::make_shared<const lod::LevelErrorMeter>(*base);
    return meter_;
}

void BuildQueue::enqueue(const std::vector<lod::MethodDescriptor>& methods, unsigned threads) {
    if (!base_) return;
    std::vector<Job*> batch;
    for (const lod::MethodDescriptor& m : methods) {
        bool known = false;
        for (auto& j : jobs_)
            known |= j->method.name() == m.name() && j->state != State::Cancelled && j->state != State::Failed;
        for (Job* j : batch)
            known |= j->method.name() == m.name();
        if (known) continue;
        jobs_.push_back(std::make_unique<Job>());
        jobs_.back()->method = m;
        batch.push_back(jobs_.back().get());
    }
    if (batch.empty()) return;
    std::shared_ptr<const lod::Mesh> base = base_;
    std::shared_ptr<std::atomic<bool>> cancel = cancel_;
    const double fold_budget = fold_budget_percent;
    threads_.emplace_back([this, batch, base, cancel, threads, fold_budget] {
        lod::parallel_for(batch.size(), threads, [&](size_t i) {
            Job& job = *batch[i];
            struct Notify { // on every way out of this job, and when its sequence is handed out
                const std::function<void()>& f;
                ~Notify() {
                    if (f) f();
                }
            } notify_at_end{notify};
            auto stopped = [&job, &cancel] { return *cancel || job.stop; };
            if (stopped()) {
                job.state = State::Cancelled;
                return;
            }
            job.state = State::Running;
            try {
                lod::SimplifyOptions o;
                o.method = job.method;
                o.fold_budget_percent = fold_budget;
                o.normal_weight = lod::kDefaultNormalWeight;
                o.uv_weight = lod::kDefaultUvWeight;
                // a batch of fewer methods than threads (a blend alone) shares its fold estimates
                // and then measures its levels on the threads left over: the same sequence and
                // readings for any count (simplify.h, level_error.h)
                const unsigned spare_threads = lod::threads_per_job(threads, batch.size());
                o.threads = spare_threads;
                const double share = kCollapseShare;
                o.progress = [&job, &stopped, share](double f) {
                    job.progress = share * f;
                    return !stopped();
                };
                lod::CollapseTrace trace = lod::simplify(*base, o);
                if (trace.cancelled || stopped()) {
                    job.state = State::Cancelled;
                    return;
                }
                auto seq = std::make_unique<lod::ProgressiveSequence>(lod::build_sequence(*base, trace, job.method));
                trace = lod::CollapseTrace();
                // the levels go out now; the measured error (for automatic LOD) follows, measured
                // on a copy while the window shows the sequence
                auto measured = std::make_unique<lod::ProgressiveSequence>(*seq);
                {
                    std::lock_guard<std::mutex> lock(mutex_);
                    job.result = std::move(seq);
                    job.state = State::Measuring;
                }
                if (notify) notify();
                std::shared_ptr<const lod::LevelErrorMeter> m = meter(base);
                auto progress = [&job, &stopped, share](double f) {
                    job.progress = share + (1 - share) * f;
                    return !stopped();
                };
                if (stopped() || !lod::measure_levels(*m, *base, measured.get(), progress, spare_threads)) {
                    job.state = State::Cancelled;
                    return;
                }
                std::lock_guard<std::mutex> lock(mutex_);
                job.measured = std::move(measured);
                job.progress = 1.0;
                job.state = State::Done;
            } catch (const std::exception& e) {
                job.error = job.method.name() + ": " + e.what();
                job.state = State::Failed;
            }
        });
    });
}

bool BuildQueue::pending(const lod::MethodDescriptor& method) const { return pending_name(method.name()); }

bool BuildQueue::pending_name(const std::string& name) const {
    for (auto& j : jobs_)
        if (j->method.name() == name && (j->state == State::Queued || j->state == State::Running)) return true;
    return false;
}

bool BuildQueue::busy() const {
    for (auto& j : jobs_)
        if (in_flight(j->state)) return true;
    return false;
}

void BuildQueue::cancel_job(const std::string& name) {
    for (auto& j : jobs_)
        if (j->method.name() == name) j->stop = true;
}

void BuildQueue::cancel() {
    *cancel_ = true;
    for (std::thread& t : threads_)
        t.join();
    threads_.clear();
    for (auto& j : jobs_)
        if (in_flight(j->state)) j->state = State::Cancelled;
    // a fresh flag for the next batches: the old workers are gone
    cancel_ = std::make_shared<std::atomic<bool>>(false);
}

std::vector<std::unique_ptr<lod::ProgressiveSequence>> BuildQueue::take_finished(std::vector<std::string>* errors) {
    std::vector<std::unique_ptr<lod::ProgressiveSequence>> out;
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& j : jobs_) {
        if (j->taken) continue;
        if (j->result) {
            out.push_back(std::move(j->result));
            j->taken = true;
        } else if (j->state == State::Failed) {
            if (errors) errors->push_back(j->error);
            j->taken = true;
        }
    }
    // threads whose batch is over can be joined now, and the jobs that were cancelled forgotten
    // (a live blend cancels one a slider step)
    bool all_over = true;
    for (auto& j : jobs_)
        all_over &= !in_flight(j->state);
    if (all_over) {
        for (std::thread& t : threads_)
            t.join();
        threads_.clear();
        jobs_.erase(std::remove_if(jobs_.begin(), jobs_.end(),
                                   [](const std::unique_ptr<Job>& j) {
                                       return j->state == State::Cancelled && !j->result && !j->measured;
                                   }),
                    jobs_.end());
    }
    return out;
}

std::vector<std::unique_ptr<lod::ProgressiveSequence>> BuildQueue::take_readings() {
    std::vector<std::unique_ptr<lod::ProgressiveSequence>> out;
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& j : jobs_)
        if (j->taken && j->measured && !j->readings_taken) {
            out.push_back(std::move(j->measured));
            j->readings_taken = true;
        }
    return out;
}

void BuildQueue::copy_readings(const lod::ProgressiveSequence& from, lod::ProgressiveSequence* to) {
    to->measured_levels = from.measured_levels;
    to->measured_max = from.measured_max;
    to->measured_mean = from.measured_mean;
    to->measured_normal_max = from.measured_normal_max;
    to->measured_normal_mean = from.measured_normal_mean;
    to->measured_texture_max = from.measured_texture_max;
    to->measured_texture_mean = from.measured_texture_mean;
    lod::derive_level_errors(to);
}

} // namespace lodapp
