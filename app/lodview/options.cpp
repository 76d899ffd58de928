// lodview's option values.
#include "lodview/options.h"

#include "cli_support.h"

#include <cstdio>
#include <sstream>

namespace lodview {

DrawStyle draw_style(const Options& o) {
    DrawStyle style;
    parse_shading(o.shading, &style.shading); // CLI11 checked the name
    style.smooth = o.smooth;
    style.base_normals = o.normals == "base";
    style.normal_map = o.normal_map;
    style.wireframe = o.wireframe;
    style.show_classes = o.classes;
    return style;
}

lod::MethodDescriptor parse_method_or_blend(const std::string& method, const std::string& blend,
                                            const std::string& ratios) {
    // a --blend takes the place of --method (empty: lod::kDefaultMeasure, until Scene::shown_method picks the mesh's
    // default)
    lod::MethodDescriptor d;
    std::string error;
    if (!lod::parse_method(blend.empty() ? method : "", blend, ratios, &d, &error)) throw UsageError(error);
    return d;
}

size_t animation_clip(const std::string& which, const lod::SceneAnimation& animation, bool window) {
    if (which == "none" || (animation.empty() && (window || which == "auto"))) return SIZE_MAX;
    if (animation.empty()) throw UsageError("--animation " + which + ": the file has no skins or animations");
    if (which == "auto") return window && animation.clip_count() > 0 ? 0 : SIZE_MAX;
    if (which == "rest") return animation.clip_count();
    size_t clip = animation.find_clip(which);
    if (clip == animation.clip_count()) {
        std::string names;
        for (size_t c = 0; c < animation.clip_count(); ++c)
            names += (c ? ", '" : "'") + animation.clip_name(c) + "'";
        throw UsageError("--animation: no clip '" + which + "' (the file has " +
                         (names.empty() ? std::string("none") : names) + "; or none, rest, auto)");
    }
    return clip;
}

double fold_budget_percent(const Options& o) { return lodapp::parse_fold_budget(o.fold_budget); }

bool parse_size(const std::string& s, int* w, int* h) {
    return std::sscanf(s.c_str(), "%dx%d", w, h) == 2 && *w >= 16 && *h >= 16 && *w <= 8192 && *h <= 8192;
}

std::vector<View> parse_views(const std::string& list) {
    std::vector<View> views;
    if (list == "all") return {View::AngledRight, View::Right, View::Left, View::AngledLeft};
    if (list == "axes") return {View::PosX, View::NegX, View::PosY, View::NegY, View::PosZ, View::NegZ};
    std::stringstream ss(list);
    std::string item;
    while (std::getline(ss, item, ',')) {
        View v;
        if (!parse_view(item, &v))
            throw UsageError("unknown view '" + item +
                             "' (angled-right, right, left, angled-left, +x, -x, +y, -y, +z, -z, all, axes)");
        views.push_back(v);
    }
    if (views.empty()) throw UsageError("no view given");
    return views;
}

} // namespace lodview
