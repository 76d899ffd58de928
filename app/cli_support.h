// lodlab CLI helpers: a terminal progress bar, data paths and JSON output.
#pragma once

#include "lodlab/measures.h"
#include "lodlab/sequence.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

namespace lodapp {

/// A JSON document (nlohmann-json), its keys in the order written: every JSON lodlab writes.
using JsonValue = nlohmann::ordered_json;

/// A progress bar on stderr, drawn only when stderr is a terminal. Also turns SIGINT into a
/// cancel request, so that long work stops cleanly and leaves no partial file.
class Progress {
public:
    explicit Progress(std::string label);
    ~Progress();
    /// For SimplifyOptions::progress: draws and returns false once Ctrl-C was pressed.
    std::function<bool(double)> callback();
    void finish();
    static bool interrupted();

private:
    std::string label_;
    bool tty_;
    int last_percent_ = -1;
    bool drawn_ = false;
};

/// Progress of several jobs at once (lodlab build's methods on the thread pool): one line on a
/// terminal, "label NN%" per job; Ctrl-C makes every callback return false. Thread-safe.
class MultiProgress {
public:
    explicit MultiProgress(std::vector<std::string> labels);
    ~MultiProgress();
    std::function<bool(double)> callback(size_t job);
    void done(size_t job);

private:
    void draw(); // with mutex_ held
    std::vector<std::string> labels_;
    std::vector<int> percent_;
    std::mutex mutex_;
    bool tty_;
    bool drawn_ = false;
    std::chrono::steady_clock::time_point last_draw_{};
};

/// Directory of the running executable (from /proc/self/exe), without the trailing '/';
/// "." when it cannot be read. Used to find the sibling programs (lodlab_bench, lodview).
std::string executable_dir();

/// lodlab's data (the bundled assets, the shaders) for a path below share/lodlab ("assets/cow.off"),
/// found relative to the running executable: `<dir>/share/lodlab/` (a build tree) or
/// `<dir>/../share/lodlab/` (an installed prefix). Empty when neither has it. The binaries
/// hold no source-tree path, so an installed lodview keeps working when the checkout moves.
std::string find_data_file(const std::string& relative);

/// The level the front ends' `--faces N` (when faces >= 0) or else `--percent P` names.
size_t level_for(const lod::ProgressiveSequence& seq, double percent, long long faces);
/// --fold-budget's value ("off", or a percentage from 0 to 100) as a percentage, 0 when off.
/// Throws a UsageError for anything else.
double parse_fold_budget(const std::string& text);

/// The method's normalised weights as a JSON object, {"dclod": 0.43, ...} (measures in use only).
JsonValue weights_json(const lod::MethodDescriptor& method);

/// Builds one JSON object, keys in insertion order; a non-finite number is written as null.
class Json {
public:
    Json& num(const std::string& key, double v);
    Json& integer(const std::string& key, long long v);
    Json& str(const std::string& key, const std::string& v);
    Json& boolean(const std::string& key, bool v);
    /// Any value: an array, an object, ...
    Json& value(const std::string& key, JsonValue v);
    const JsonValue& json() const { return object_; }
    std::string dump() const { return object_.dump(); }

private:
    JsonValue object_ = JsonValue::object();
};

} // namespace lodapp
