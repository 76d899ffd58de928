// lodview: sequences built in the background (see build_queue.h).
#include "build_queue.h"

#include "lodlab/level_error.h"

#include "lodlab/parallel.h"
#include "lodlab/simplify.h"

namespace lodapp {

void BuildQueue::reset(std::shared_ptr<const lod::Mesh> base) {
    cancel();
    jobs_.clear();
    base_ = std::move(base);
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
        // every sequence is measured for automatic LOD (level_error.h), with one meter (the
        // base's samples and closest-point tree) for the whole batch; none when already cancelled
        // (the flag never clears, so then no job runs)
        std::unique_ptr<lod::LevelErrorMeter> meter;
        if (!*cancel) meter = std::make_unique<lod::LevelErrorMeter>(*base);
        lod::parallel_for(batch.size(), threads, [&](size_t i) {
            Job& job = *batch[i];
            if (*cancel) {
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
                const double share = 0.75; // of the progress bar: collapses, then measuring
                o.progress = [&job, &cancel, share](double f) {
                    job.progress = share * f;
                    return !*cancel;
                };
                lod::CollapseTrace trace = lod::simplify(*base, o);
                if (trace.cancelled) {
                    job.state = State::Cancelled;
                    return;
                }
                auto seq = std::make_unique<lod::ProgressiveSequence>(lod::build_sequence(*base, trace, job.method));
                if (!lod::measure_levels(*meter, *base, seq.get(), [&job, &cancel, share](double f) {
                        job.progress = share + (1 - share) * f;
                        return !*cancel;
                    })) {
                    job.state = State::Cancelled;
                    return;
                }
                {
                    std::lock_guard<std::mutex> lock(mutex_);
                    job.result = std::move(seq);
                }
                job.progress = 1.0;
                job.state = State::Done;
            } catch (const std::exception& e) {
                job.error = job.method.name() + ": " + e.what();
                job.state = State::Failed;
            }
        });
    });
}

bool BuildQueue::pending(const lod::MethodDescriptor& method) const {
    for (auto& j : jobs_)
        if (j->method.name() == method.name() && (j->state == State::Queued || j->state == State::Running)) return true;
    return false;
}

bool BuildQueue::busy() const {
    for (auto& j : jobs_)
        if (j->state == State::Queued || j->state == State::Running) return true;
    return false;
}

void BuildQueue::cancel() {
    *cancel_ = true;
    for (std::thread& t : threads_)
        t.join();
    threads_.clear();
    for (auto& j : jobs_)
        if (j->state == State::Queued || j->state == State::Running) j->state = State::Cancelled;
    // a fresh flag for the next batches: the old workers are gone
    cancel_ = std::make_shared<std::atomic<bool>>(false);
}

std::vector<std::unique_ptr<lod::ProgressiveSequence>> BuildQueue::take_finished(std::vector<std::string>* errors) {
    std::vector<std::unique_ptr<lod::ProgressiveSequence>> out;
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& j : jobs_) {
        if (j->taken) continue;
        if (j->state == State::Done && j->result) {
            out.push_back(std::move(j->result));
            j->taken = true;
        } else if (j->state == State::Failed) {
            if (errors) errors->push_back(j->error);
            j->taken = true;
        }
    }
    // threads whose batch is over can be joined now
    bool all_over = true;
    for (auto& j : jobs_)
        all_over &= j->state != State::Queued && j->state != State::Running;
    if (all_over) {
        for (std::thread& t : threads_)
            t.join();
        threads_.clear();
    }
    return out;
}

} // namespace lodapp
