#include "measures.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace lod {

namespace {
// Table 1 of the paper gives DCLOD 1, TCLOD 15, VolLOD 16000, PVLOD 2. The paper gives no
// ratio for the three older measures or QSlim: 1 is our choice (use --ratios auto to balance).
const MeasureInfo kInfo[kMeasureCount] = {
    {"dclod", "DCLOD", "Ng & Wong Eq. 1 (Centre), Eq. 2 (Boundary)", false, 1.0},
    {"tclod", "TCLOD", "Ng & Wong Eq. 3 (Centre), Eq. 4 (Boundary)", false, 15.0},
    {"vollod", "VolLOD", "Ng & Wong Eq. 5 (Centre), Eq. 6 (Boundary)", false, 16000.0},
    {"pvlod", "PVLOD", "Ng & Wong Eq. 7 (Centre), Eq. 8 (Boundary)", false, 2.0},
    {"fmlod", "FMLOD (reconstruction)", "Hussain et al. 2003a, reconstructed", true, 1.0},
    {"melod", "MELOD (reconstruction)", "Hussain et al. 2004, reconstructed", true, 1.0},
    {"fmslod", "FMSLOD (reconstruction)", "Hussain et al. 2003b, reconstructed", true, 1.0},
    {"qem", "QEM (QSlim)", "Garland & Heckbert 1997", false, 1.0},
};
} // namespace

const MeasureInfo& measure_info(Measure m) { return kInfo[int(m)]; }

bool parse_measure(const std::string& name, Measure* out) {
    std::string lower;
    for (char c : name)
        lower.push_back(char(std::tolower((unsigned char)c)));
    for (int i = 0; i < kMeasureCount; ++i)
        if (lower == kInfo[i].name) {
            *out = Measure(i);
            return true;
        }
    return false;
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
            *error = "bad blend item '" + item +
                     "' (expected NAME=WEIGHT, NAME one of dclod tclod vollod pvlod fmlod melod fmslod qem)";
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
    if (is_single(&m)) return kInfo[int(m)].name;
    std::string s = "blend(";
    auto p = normalized_weights();
    bool first = true;
    for (int i = 0; i < kMeasureCount; ++i) {
        if (p[i] <= 0) continue;
        char buf[64];
        std::snprintf(buf, sizeof buf, "%s%s=%.6g", first ? "" : ",", kInfo[i].name, p[i]);
        s += buf;
        first = false;
    }
    s += ratio_mode == RatioMode::Paper ? ";ratios=paper)" : ";ratios=auto)";
    return s;
}

} // namespace lod
