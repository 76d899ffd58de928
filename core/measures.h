// lodlab core: the simplification measures and their blend (Ng & Wong §4, §6, Table 1).
#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace lod {

/// The eight measures. The first four are the paper's own; FMLOD, MELOD and FMSLOD are our
/// reconstructions of Hussain et al.'s measures from the paper's one-line descriptions (the
/// primary papers were not at hand); QEM is Garland & Heckbert 1997 (QSlim).
enum class Measure : uint8_t { DCLOD, TCLOD, VolLOD, PVLOD, FMLOD, MELOD, FMSLOD, QEM };
constexpr int kMeasureCount = 8;

struct MeasureInfo {
    const char* name;    ///< CLI name, lower case ("dclod")
    const char* label;   ///< display name ("DCLOD")
    const char* source;  ///< paper and equation
    bool reconstruction; ///< true for FMLOD, MELOD, FMSLOD
    double paper_ratio;  ///< Table 1 ratio (1 where the paper gives none)
};

const MeasureInfo& measure_info(Measure m);
/// Parses a CLI name (case-insensitive). Returns false when unknown.
bool parse_measure(const std::string& name, Measure* out);

enum class RatioMode : uint8_t { Paper, Auto };

/// What drives a simplification: one measure or a blend (paper §6), plus the "Fastest" choice
/// of Fig. 17 (PVLOD evaluated once, neighbours not re-evaluated after a collapse).
struct MethodDescriptor {
    std::array<double, kMeasureCount> weights{}; ///< user weights, any scale; normalised on use
    RatioMode ratio_mode = RatioMode::Paper;
    bool fastest = false;

    static MethodDescriptor single(Measure m);
    static MethodDescriptor fastest_pvlod();
    /// Parses "dclod=95,tclod=60,...". Returns false and sets *error on a bad list.
    static bool parse_blend(const std::string& list, MethodDescriptor* out, std::string* error);

    /// Weights divided by their sum (paper Fig. 17: 95,60,20,45 -> 0.431818, ...).
    std::array<double, kMeasureCount> normalized_weights() const;
    int active_count() const;
    bool is_single(Measure* which = nullptr) const;
    /// Pure QEM runs full edge collapses with optimal placement; QEM inside a blend is
    /// evaluated on the half-edge collapse (quadric error at the target's position).
    bool is_pure_qem() const;
    /// "dclod", "fastest", or "blend(dclod=0.4318,...;ratios=paper)".
    std::string name() const;
};

} // namespace lod
