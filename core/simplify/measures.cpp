#include "lodlab/measures.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace lod {

namespace {
// Table 1 of the paper gives DCLOD 1, TCLOD 15, VolLOD 16000, PVLOD 2. The paper gives no
// ratio for the three older measures or QSlim: 1 is our choice (use --ratios auto to balance).
// The formulas themselves are in measure_terms.cpp, beside their equation numbers.
const MeasureInfo kInfo[kMeasureCount] = {
    {"dclod", "DCLOD", "Ng & Wong Eq. 1 (Centre), Eq. 2 (Boundary)",
     "sum theta_k (0.5(|u1|+|u2|) + |u3|): the prose, 'average length of the triangle plus the edge'", false, 1.0,
     Measure::DCLOD},
    {"tclod", "TCLOD", "Ng & Wong Eq. 3 (Centre), Eq. 4 (Boundary)",
     "sum theta_k |v - c'_k|, c'_k the centroid of the base triangle (w+a+b)/3 (Fig. 6)", false, 15.0, Measure::TCLOD},
    {"vollod", "VolLOD", "Ng & Wong Eq. 5 (Centre), Eq. 6 (Boundary)",
     "sum theta_k |((w-a) x (b-a)) . (v-a)| (6 x the tetrahedron's volume)", false, 16000.0, Measure::VolLOD},
    {"pvlod", "PVLOD", "Ng & Wong Eq. 7 (Centre), Eq. 8 (Boundary)",
     "C(phi_v/2) sum d_k, phi_v Low & Tan's largest angle between two edges at v", false, 2.0, Measure::PVLOD},
    {"fmlod", "FMLOD (reconstruction)", "Hussain et al. 2003a, reconstructed",
     "sum theta_k (L_k + L'_k)/2, L the mean edge length", true, 1.0, Measure::FMLOD},
    {"melod", "MELOD (reconstruction)", "Hussain et al. 2004, reconstructed", "sum theta_k (A_k + A'_k)/2", true, 1.0,
     Measure::MELOD},
    {"fmslod", "FMSLOD (reconstruction)", "Hussain et al. 2003b, reconstructed", "sum theta_k A'_k", true, 1.0,
     Measure::FMSLOD},
    {"qem", "QEM (QSlim)", "Garland & Heckbert 1997", "quadric error, full edge collapse, optimal placement", false,
     1.0, Measure::QEM},
    {"dclod-printed", "DCLOD (printed)", "Ng & Wong Eq. 1 as printed",
     "sum theta_k |0.5(u1+u2) + u3| = |w - (a+b)/2|: v drops out", false, 1.0, Measure::DCLOD},
    {"tclod-printed", "TCLOD (printed)", "Ng & Wong Eq. 3 as printed", "sum theta_k |v - (v+a+b)/3|", false, 15.0,
     Measure::TCLOD},
    {"pvlod-theta", "PVLOD (theta)", "Ng & Wong Eq. 7, theta of Eq. 1",
     "sum d_k C(theta_k/2), theta_k = 1 - n_k . n'_k", false, 2.0, Measure::PVLOD},
    {"pvlod-corner", "PVLOD (corner)", "Ng & Wong Eq. 7, corner angle",
     "sum d_k C(alpha_k/2), alpha_k the angle of T_k at v", false, 2.0, Measure::PVLOD},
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

std::string measure_names() {
    std::string names;
    for (const MeasureInfo& i : kInfo)
        names += std::string(names.empty() ? "" : " ") + i.name;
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
    std::string name = method.empty() ? "dclod" : method;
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
