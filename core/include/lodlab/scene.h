// lodlab core: a glTF asset kept whole (docs/formats.md, "Scenes kept whole").
//
// lod::read_mesh flattens a glTF scene into one mesh in world space; that is what the measures
// and the viewer need, but an engine wants its asset back as it was: its nodes and instancing,
// skins and animations, morph targets, cameras, lights, extensions and every vertex attribute
// (TANGENT, TEXCOORD_1, JOINTS_0/WEIGHTS_0, custom ones). A GltfScene holds the file's own JSON
// and buffers; each of its meshes is offered to the engine on its own, in the mesh's own space
// (a skinned mesh in its bind pose), and a simplified level goes back into the same mesh, so
// every node that draws it draws the level. Nothing else in the file is touched.
//
// A half-edge level is an index remap over the file's vertices (docs/attributes.md): each
// primitive keeps the vertices its remaining triangles use, each with every attribute copied
// byte for byte, so skin weights and morph deltas stay exact. A level that moves vertices
// (QEM's optimal placement) writes its new positions as floats; every other attribute is the
// source vertex's.
#pragma once

#include "lodlab/mesh.h"

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace lod {

namespace detail {
struct OutputFile;
}

/// What a glTF scene holds beside its triangles (GltfScene::summary()).
struct SceneSummary {
    size_t meshes = 0;
    size_t meshes_drawn = 0; ///< meshes with triangles that some node draws (what simplify changes)
    size_t nodes = 0;
    size_t instances = 0; ///< nodes that draw a mesh
    size_t skins = 0;
    size_t animations = 0;
    size_t morph_primitives = 0; ///< primitives with morph targets
    size_t point_line_primitives = 0;
    size_t cameras = 0;
    size_t materials = 0;
    size_t images = 0;
};

class GltfScene {
public:
    /// Reads a .gltf or .glb (its .bin files from beside it); *warnings gets, one line each,
    /// what a user should know. Throws InputError for a file lodlab cannot read (as read_mesh).
    static GltfScene read(const std::string& path, std::vector<std::string>* warnings = nullptr);
    /// From memory: a .gltf's text or a .glb's bytes, nothing read from beside it (a buffer or
    /// image named by a file URI is missing); `name` is used in errors.
    static GltfScene parse(const std::string& bytes, const std::string& name,
                           std::vector<std::string>* warnings = nullptr);

    GltfScene(GltfScene&&) noexcept;
    GltfScene& operator=(GltfScene&&) noexcept;
    ~GltfScene();

    /// The file's meshes (glTF's `meshes`, in order).
    size_t mesh_count() const;
    /// The nodes that draw mesh k (its instances); 0 for a mesh no node uses.
    size_t instance_count(size_t k) const;
    /// True when a node draws mesh k with a skin or a primitive of it has morph targets: its
    /// levels should keep the file's own vertices (lod::default_measure).
    bool skinned_or_morphed(size_t k) const;
    /// True when mesh k has a TRIANGLES, TRIANGLE_STRIP or TRIANGLE_FAN primitive (points and
    /// lines pass through untouched).
    bool has_triangles(size_t k) const;
    /// The triangles of mesh k as the file holds them (strips and fans as their triangles).
    size_t triangle_count(size_t k) const;
    SceneSummary summary() const;
    /// The name of mesh k ("mesh K" when the file gives none).
    std::string mesh_name(size_t k) const;

    /// Mesh k's triangle primitives as one surface for the engine, in the mesh's own space,
    /// through filter_mesh: welded by position; each primitive a material of its own, so a
    /// border between primitives is kept like a material border; a wedge per distinct file
    /// vertex, Wedges::source naming it. A mesh without a valid triangle (all degenerate) comes
    /// back empty. Throws InputError for a malformed file.
    Mesh mesh(size_t k, FilterReport* report = nullptr) const;

    /// Puts `level` (a level of mesh(k): its wedges keep their sources) in the place of mesh k's
    /// triangle primitives. A primitive none of whose triangles remain is left out. Throws
    /// InputError when `level` is not a level of mesh(k).
    void set_level(size_t k, const Mesh& level);

    /// Adds `coarser` levels of mesh k (each a level of mesh(k), finest first) for engines that
    /// switch levels (docs/formats.md, LOD chains): each becomes a mesh of its own, and every node
    /// that draws mesh k gets MSFT_lod naming one new node per level (drawing it with the node's
    /// skin) and, in its extras, `screen_coverage` as MSFT_screencoverage: empty, or one value
    /// per level, mesh k's own (as set_level left it) first. Throws InputError.
    void set_lod_chain(size_t k, std::vector<Mesh> coarser, std::vector<double> screen_coverage);

    /// Writes the asset: a .gltf with NAME.bin and its external images copied beside it, or a
    /// .glb with its buffer and images embedded; atomically, the main file last. Accessors and
    /// buffer views nothing refers to any more are left out (unless an extension lodlab does
    /// not know might refer to them). Returns warnings; throws InputError.
    std::vector<std::string> write(const std::string& path) const;
    /// What write() would put in a .glb, in memory (external images are left as their URIs).
    std::string to_glb(std::vector<std::string>* warnings = nullptr) const;

private:
    struct Impl;
    explicit GltfScene(std::unique_ptr<Impl> impl);
    static GltfScene from_bytes(const std::string& bytes, const std::string& path, bool companions,
                                std::vector<std::string>* warnings);
    std::vector<detail::OutputFile> encode(const std::string& path, std::vector<std::string>* warnings) const;
    std::unique_ptr<Impl> impl_;
};

} // namespace lod
