#include "lodlab/measures.h"
#include "lodlab/mesh.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace lod {

// The measures' names, sources, readings and ratios are in their table, one row each beside the
// formula: simplify/measure_terms.cpp (measure_info() is defined there).

bool parse_measure(const std::string& name, Measure* out) {
    std::string lower;
    for (char c : name)
        lower.push_back(char(std::tolower((unsigned char)c)));
    for (int i = 0; i < kMeasureCount; ++i)
        if (lower == measure_info(Measure(i)).name) {
            *out = Measure(i);
            return true;
        }
    return false;
}

std::string measure_names() {
    std::string names;
    for (int i = 0; i < kMeasureCount; ++i)
        names += std::string(names.empty() ? "" : " ") + measure_info(Measure(i)).name;
    return names;
}

MethodDescriptor MethodDescriptor::single(Measure m) {
    MethodDescriptor d;
    d.weights[int(m)] = 1.0;
    return d;
}

MethodDescriptor MethodDescriptor::fastest_pvlod() {
    MethodDescriptor d = single(Measure::PVLOD);
    d.fastest = true;
    return d;
}

bool MethodDescriptor::parse_blend(const std::string& list, MethodDescriptor* out, std::string* error) {
    MethodDescriptor d;
    std::stringstream ss(list);
    std::string item;
    while (std::getline(ss, item, ',')) {
        size_t eq = item.find('=');
        Measure m;
        if (eq == std::string::npos || !parse_measure(item.substr(0, eq), &m)) {
            *error = "bad blend item '" + item + "' (expected NAME=WEIGHT, NAME one of " + measure_names() + ")";
            return false;
        }
        char* end = nullptr;
        std::string value = item.substr(eq + 1);
        double w = std::strtod(value.c_str(), &end);
        if (value.empty() || *end != 0 || !std::isfinite(w) || w < 0) {
            *error = "bad weight in '" + item + "' (expected a number >= 0)";
            return false;
        }
        d.weights[int(m)] += w;
    }
    if (d.active_count() == 0) {
        *error = "blend has no positive weight";
        return false;
    }
    d.ratio_mode = out->ratio_mode;
    *out = d;
    return true;
}

double initial_ratio(const MethodDescriptor& method, Measure m) {
    return method.active_count() == 1 ? 1.0 : measure_info(m).paper_ratio;
}

double unused_measure_ratio(const MethodDescriptor& method, Measure m) {
    // engine.cpp's auto_ratios() sets the unused measures' ratios to 1.
    return method.ratio_mode == RatioMode::Auto && method.active_count() != 1 ? 1.0 : initial_ratio(method, m);
}

bool parse_method(const std::string& method, const std::string& blend, const std::string& ratios, MethodDescriptor* out,
                  std::string* error) {
    if (!method.empty() && !blend.empty()) {
        *error = "give a method or a blend, not both";
        return false;
    }
    if (ratios != "paper" && ratios != "auto") {
        *error = "ratios must be paper or auto, not '" + ratios + "'";
        return false;
    }
    MethodDescriptor d;
    d.ratio_mode = ratios == "auto" ? RatioMode::Auto : RatioMode::Paper;
    if (!blend.empty()) {
        std::string why;
        if (!MethodDescriptor::parse_blend(blend, &d, &why)) {
            *error = "--blend: " + why;
            return false;
        }
        *out = d;
        return true;
    }
    std::string name = method.empty() ? std::string(measure_info(kDefaultMeasure).name) : method;
    if (name == "fastest") {
        *out = MethodDescriptor::fastest_pvlod();
        return true;
    }
    Measure m;
    if (!parse_measure(name, &m)) {
        *error = "unknown method '" + name + "' (one of " + measure_names() + ", fastest)";
        return false;
    }
    *out = MethodDescriptor::single(m);
    return true;
}

Measure default_measure(const Mesh& mesh, bool exact_vertices) {
    const Wedges& w = mesh.wedges;
    bool attributes = !w.normal.empty() || !w.uv.empty() || !w.color.empty();
    return attributes && !exact_vertices ? Measure::QEM : kDefaultMeasure;
}

size_t collapses_for_percent(double percent, size_t vertex_count) {
    // the 1e-9 keeps 90 % of 2903 at 2612 despite binary rounding
    return size_t(std::floor(percent * double(vertex_count) / 100.0 + 1e-9));
}

std::array<double, kMeasureCount> MethodDescriptor::normalized_weights() const {
    double sum = 0;
    for (double w : weights)
        sum += w;
    std::array<double, kMeasureCount> p{};
    if (sum > 0)
        for (int i = 0; i < kMeasureCount; ++i)
            p[i] = weights[i] / sum;
    return p;
}

int MethodDescriptor::active_count() const {
    int n = 0;
    for (double w : weights)
        n += w > 0;
    return n;
}

bool MethodDescriptor::is_single(Measure* which) const {
    if (active_count() != 1) return false;
    for (int i = 0; i < kMeasureCount; ++i)
        if (weights[i] > 0 && which) *which = Measure(i);
    return true;
}

bool MethodDescriptor::is_pure_qem() const {
    Measure m = Measure::DCLOD;
    return is_single(&m) && m == Measure::QEM && !fastest;
}

std::string MethodDescriptor::name() const {
    Measure m = Measure::DCLOD;
    if (fastest) return "fastest";
    if (is_single(&m)) return measure_info(m).name;
    std::string s = "blend(";
    auto p = normalized_weights();
    bool first = true;
    for (int i = 0; i < kMeasureCount; ++i) {
        if (p[i] <= 0) continue;
        char buf[64];
        std::snprintf(buf, sizeof buf, "%s%s=%.6g", first ? "" : ",", measure_info(Measure(i)).name, p[i]);
        s += buf;
        first = false;
    }
    s += ratio_mode == RatioMode::Paper ? ";ratios=paper)" : ";ratios=auto)";
    return s;
}

} // namespace lod
