// lodview's scene: the base mesh and the sequences built, or read from a .lodseq, so far.
#pragma once

#include "lodlab/animation.h"
#include "lodlab/classify.h"
#include "lodlab/mesh.h"
#include "lodlab/sequence.h"
#include "lodlab/simplify.h"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace lodview {

/// The base mesh and the sequences built (or read from a .lodseq) so far.
/// A sequence of no collapse: level 0, the mesh's own triangles (drawn as it is).
lod::ProgressiveSequence unsimplified(const lod::Mesh& mesh);

struct Scene {
    std::string source;
    lod::Mesh base;
    lod::Classification classes;
    std::vector<std::unique_ptr<lod::ProgressiveSequence>> sequences;
    /// The fold budget of the sequences built here (0: off).
    double fold_budget_percent = lod::kDefaultFoldBudgetPercent;
    /// What the reader and the noise filter warned of (lod::FilterReport::warnings).
    std::vector<std::string> warnings;
    /// A glTF's skins and animations bound to `base` (empty for other files and for a .lodseq,
    /// which keeps the flattened mesh at rest; docs/viewer.md, animation).
    lod::SceneAnimation animation;
    /// Measure each sequence built here (level_error.h) for automatic LOD. Sequences read from a
    /// .lodseq keep what the file holds.
    bool measure = false;
    /// Throws lod::InputError.
    void load(const std::string& path);
    /// A .lodseq built from a glTF: its skins and animations, when the source (as the file names
    /// it, or by that name beside the .lodseq) still reads as the mesh the file holds.
    void bind_source_animation(const std::string& lodseq_path, const std::string& source_file);
    /// The sequence of `method` if it is there, else nullptr.
    const lod::ProgressiveSequence* find(const lod::MethodDescriptor& method) const;
    /// The sequence of `method`, built now if it is not there yet.
    const lod::ProgressiveSequence& sequence_for(const lod::MethodDescriptor& method,
                                                 const std::function<bool(double)>& progress = {});
    /// The method to show: `named`, unless the user named none (`named_by_user` false): then the
    /// file's first sequence (a .lodseq opens on what it holds), or lod::default_measure of a mesh.
    lod::MethodDescriptor shown_method(const lod::MethodDescriptor& named, bool named_by_user) const;
    /// Builds the missing sequences of `methods` concurrently (lod::parallel_for, one thread per
    /// method; 0 threads: the hardware's). The results are what sequence_for would build.
    void prebuild(const std::vector<lod::MethodDescriptor>& methods, unsigned threads = 0);
};

} // namespace lodview
