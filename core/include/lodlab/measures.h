// lodlab core: the simplification measures and their blend (Ng & Wong §4, §6, Table 1).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace lod {

struct Mesh;

/// The eight measures, then the other readings of the paper's ambiguous formulas as measures of
/// their own (docs/measures.md, "Readings as named variants"). The first four are the paper's own;
/// FMLOD, MELOD and FMSLOD are our reconstructions of Hussain et al.'s measures from the paper's
/// one-line descriptions (the primary papers were not at hand); QEM is Garland & Heckbert 1997
/// (QSlim). The ids are stable: they are stored in `.lodseq` files.
enum class Measure : uint8_t {
    DCLOD,
    TCLOD,
    VolLOD,
    PVLOD,
    FMLOD,
    MELOD,
    FMSLOD,
    QEM,          // the 8 canonical methods ("all")
    DCLODPrinted, // Eq. 1 as printed
    TCLODPrinted, // Eq. 3 with the printed centroid
    PVLODTheta,   // Eq. 7 with theta_k of Eq. 1
    PVLODCorner,  // Eq. 7 with the fan's corner angle at v
    Count         // not a measure: how many there are (a new measure goes above, its row in
                  // simplify/measure_terms.cpp's table)
};
constexpr int kMeasureCount = int(Measure::Count);
/// Measures 0 .. kCanonicalMeasureCount-1 are what `--methods all` and the bench sweep mean.
constexpr int kCanonicalMeasureCount = 8;

struct MeasureInfo {
    const char* name;    ///< CLI name, lower case ("dclod", "pvlod-theta")
    const char* label;   ///< display name ("DCLOD", "PVLOD (theta)")
    const char* source;  ///< paper and equation
    const char* reading; ///< the formula as lodlab reads it
    bool reconstruction; ///< true for FMLOD, MELOD, FMSLOD
    double paper_ratio;  ///< Table 1 ratio (1 where the paper gives none; a variant has its base's)
    Measure base;        ///< the canonical measure this is a reading of (itself when canonical)
};

const MeasureInfo& measure_info(Measure m);
/// Parses a CLI name (case-insensitive). Returns false when unknown.
bool parse_measure(const std::string& name, Measure* out);
/// "dclod tclod ... pvlod-corner": every name parse_measure() takes, for help and errors.
std::string measure_names();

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

/// r_m as the engine starts from it (paper §6, Table 1): 1 for a single measure, Table 1's
/// ratio in a blend. `--ratios auto` then replaces it for the measures the blend uses.
double initial_ratio(const MethodDescriptor& method, Measure m);
/// r_m of a measure `method` does not use (weight 0) as the engine leaves it: it never enters a
/// cost, and .lodseq stores only the ratios of the measures used.
double unused_measure_ratio(const MethodDescriptor& method, Measure m);

/// The measure for bare geometry when none is named (`--method`): VolLOD (Ng & Wong, Eq. 5),
/// chosen by measurement (docs/measures.md, the default measure): in the bench's sweep its Metro
/// mean is below DCLOD's, TCLOD's and PVLOD's on the cow and both bunnies at 90 % and 95 %.
/// SimplifyOptions itself keeps DCLOD, which the bench's reproduction names anyway.
constexpr Measure kDefaultMeasure = Measure::VolLOD;

/// The measure lodlab's commands and viewer use for `mesh` when none is named (docs/measures.md,
/// the default measure): QEM with the attribute quadric (Hoppe 1999) for a mesh with normals,
/// texture coordinates or colours, where the bench's textured table finds it at or below the
/// current gltfpack on both errors in 13 of 15 cases (VolLOD: 10); kDefaultMeasure for bare
/// geometry, and where `exact_vertices` asks that every level keep the file's own vertices (a
/// skinned or morphed glTF mesh: a moved vertex would keep its source's skin weights and morph
/// deltas, which no longer fit it).
Measure default_measure(const Mesh& mesh, bool exact_vertices = false);

/// Parses what a user names as a method, for every front end (lodlab, lodview): `blend` (a
/// "name=weight,..." list) when given, else `method` ("fastest", or a measure name; empty:
/// kDefaultMeasure, above), with `ratios` "paper" or "auto". Returns false and sets *error on a bad name or
/// list.
bool parse_method(const std::string& method, const std::string& blend, const std::string& ratios, MethodDescriptor* out,
                  std::string* error);

/// The paper's percentage (Fig. 17): "Simplified 90% which is 2612 vertices" of 2903, i.e.
/// floor(percent * vertex_count / 100) collapses. The one formula lodlab uses everywhere.
size_t collapses_for_percent(double percent, size_t vertex_count);

} // namespace lod
