// lodview headless OpenGL: EGL surfaceless (Mesa llvmpipe when there is no GPU), OSMesa as
// the fallback. Either gives an OpenGL 3.3 core context and loads glad through it.
#pragma once

#include <memory>
#include <string>

namespace lodview {

class HeadlessContext {
public:
    /// Creates and makes current a context; throws std::runtime_error when neither EGL nor
    /// OSMesa can provide OpenGL 3.3 core. `backend` is "auto", "egl" or "osmesa".
    static std::unique_ptr<HeadlessContext> create(const std::string& backend = "auto");
    virtual ~HeadlessContext() = default;
    /// "EGL (renderer string)" or "OSMesa (...)".
    virtual std::string description() const = 0;
};

} // namespace lodview
