#include "cli_support.h"

#include "cli_main.h"

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <unistd.h>

namespace lodapp {

namespace {
std::atomic<bool> g_interrupted{false};
extern "C" void on_sigint(int) { g_interrupted = true; }
} // namespace

Progress::Progress(std::string label) : label_(std::move(label)), tty_(::isatty(2) != 0) {
    g_interrupted = false;
    std::signal(SIGINT, on_sigint);
}

Progress::~Progress() {
    finish();
    std::signal(SIGINT, SIG_DFL);
}

bool Progress::interrupted() { return g_interrupted; }

std::string executable_dir() {
    char buf[4096];
    ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
    if (n <= 0) return ".";
    std::string p(buf, size_t(n));
    return p.substr(0, p.find_last_of('/'));
}

std::string find_data_file(const std::string& relative) {
    const std::string dir = executable_dir();
    for (const std::string& root : {dir + "/share/lodlab/", dir + "/../share/lodlab/"}) {
        std::string path = root + relative;
        if (FILE* f = std::fopen(path.c_str(), "rb")) {
            std::fclose(f);
            return path;
        }
    }
    return "";
}

std::function<bool(double)> Progress::callback() {
    return [this](double fraction) {
        if (tty_) {
            int percent = int(std::lround(std::min(1.0, std::max(0.0, fraction)) * 100));
            if (percent != last_percent_) {
                last_percent_ = percent;
                int filled = percent * 30 / 100;
                std::fprintf(stderr, "\r%s [%.*s%*s] %3d%%", label_.c_str(), filled, "##############################",
                             30 - filled, "", percent);
                std::fflush(stderr);
                drawn_ = true;
            }
        }
        return !g_interrupted;
    };
}

MultiProgress::MultiProgress(std::vector<std::string> labels)
    : labels_(std::move(labels)), percent_(labels_.size(), 0), tty_(::isatty(2) != 0) {
    g_interrupted = false;
    std::signal(SIGINT, on_sigint);
}

MultiProgress::~MultiProgress() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (drawn_) {
        std::fprintf(stderr, "\r\033[K");
        std::fflush(stderr);
    }
    std::signal(SIGINT, SIG_DFL);
}

std::function<bool(double)> MultiProgress::callback(size_t job) {
    return [this, job](double fraction) {
        if (tty_) {
            std::lock_guard<std::mutex> lock(mutex_);
            percent_[job] = int(std::lround(std::min(1.0, std::max(0.0, fraction)) * 100));
            draw();
        }
        return !g_interrupted;
    };
}

void MultiProgress::done(size_t job) {
    if (!tty_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    percent_[job] = 100;
    draw();
}

void MultiProgress::draw() {
    auto now = std::chrono::steady_clock::now();
    if (drawn_ && now - last_draw_ < std::chrono::milliseconds(100)) return;
    last_draw_ = now;
    std::string line;
    for (size_t i = 0; i < labels_.size(); ++i) {
        std::string label = labels_[i].size() > 12 ? labels_[i].substr(0, 11) + "~" : labels_[i];
        line += (i ? "  " : "") + label + " " + std::to_string(percent_[i]) + "%";
    }
    std::fprintf(stderr, "\r\033[K%s", line.c_str());
    std::fflush(stderr);
    drawn_ = true;
}

void Progress::finish() {
    if (drawn_) {
        std::fprintf(stderr, "\r%*s\r", int(label_.size()) + 40, "");
        std::fflush(stderr);
        drawn_ = false;
    }
}

Json& Json::num(const std::string& key, double v) {
    object_[key] = std::isfinite(v) ? JsonValue(v) : JsonValue(nullptr);
    return *this;
}
Json& Json::integer(const std::string& key, long long v) {
    object_[key] = v;
    return *this;
}
Json& Json::str(const std::string& key, const std::string& v) {
    object_[key] = v;
    return *this;
}
Json& Json::boolean(const std::string& key, bool v) {
    object_[key] = v;
    return *this;
}
Json& Json::value(const std::string& key, JsonValue v) {
    object_[key] = std::move(v);
    return *this;
}

JsonValue weights_json(const lod::MethodDescriptor& method) {
    auto p = method.normalized_weights();
    JsonValue j = JsonValue::object();
    for (int m = 0; m < lod::kMeasureCount; ++m)
        if (p[m] > 0) j[lod::measure_info(lod::Measure(m)).name] = p[m];
    return j;
}

double parse_fold_budget(const std::string& text) {
    if (text == "off") return 0;
    char* end = nullptr;
    double percent = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !(percent >= 0 && percent <= 100))
        throw UsageError("--fold-budget must be off or a percentage from 0 to 100, not '" + text + "'");
    return percent;
}

size_t level_for(const lod::ProgressiveSequence& seq, double percent, long long faces) {
    return faces >= 0 ? seq.level_for_faces(size_t(faces)) : seq.level_for_percent(percent);
}

} // namespace lodapp
