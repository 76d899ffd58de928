#include "lodview/gl_context.h"

#include <glad/gl.h>

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/osmesa.h>

#include <stdexcept>
#include <vector>

namespace lodview {

namespace {

std::string renderer_string() {
    const GLubyte* r = glGetString(GL_RENDERER);
    const GLubyte* v = glGetString(GL_VERSION);
    return std::string(r ? reinterpret_cast<const char*>(r) : "?") + ", " +
           (v ? reinterpret_cast<const char*>(v) : "?");
}

class EglContext : public HeadlessContext {
public:
    EglContext() {
        auto get_platform_display =
            reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
        if (get_platform_display)
            display_ = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
        if (display_ == EGL_NO_DISPLAY) display_ = eglGetDisplay(EGL_DEFAULT_DISPLAY);
        if (display_ == EGL_NO_DISPLAY) throw std::runtime_error("EGL: no display");
        EGLint major = 0, minor = 0;
        if (!eglInitialize(display_, &major, &minor)) throw std::runtime_error("EGL: eglInitialize failed");
        if (!eglBindAPI(EGL_OPENGL_API)) throw std::runtime_error("EGL: no desktop OpenGL");
        const EGLint config_attribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                         EGL_NONE};
        EGLConfig config = nullptr;
        EGLint count = 0;
        if (!eglChooseConfig(display_, config_attribs, &config, 1, &count) || count == 0) {
            // surfaceless displays may offer no pbuffer configs: ask for any config
            const EGLint any[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
            if (!eglChooseConfig(display_, any, &config, 1, &count) || count == 0) config = nullptr;
        }
        const EGLint context_attribs[] = {
            EGL_CONTEXT_MAJOR_VERSION,           3,       EGL_CONTEXT_MINOR_VERSION, 3, EGL_CONTEXT_OPENGL_PROFILE_MASK,
            EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
        context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, context_attribs);
        if (context_ == EGL_NO_CONTEXT) throw std::runtime_error("EGL: cannot create an OpenGL 3.3 core context");
        if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
            throw std::runtime_error("EGL: eglMakeCurrent (surfaceless) failed");
        if (!gladLoadGL(reinterpret_cast<GLADloadfunc>(eglGetProcAddress)))
            throw std::runtime_error("EGL: cannot load OpenGL functions");
        if (GLAD_VERSION_MAJOR(gladLoadGL(reinterpret_cast<GLADloadfunc>(eglGetProcAddress))) < 3)
            throw std::runtime_error("EGL: OpenGL 3.3 not available");
    }
    ~EglContext() override {
        if (display_ != EGL_NO_DISPLAY) {
            eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
            if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
            eglTerminate(display_);
        }
    }
    std::string description() const override { return "EGL (" + renderer_string() + ")"; }

private:
    EGLDisplay display_ = EGL_NO_DISPLAY;
    EGLContext context_ = EGL_NO_CONTEXT;
};

class OsMesaContext : public HeadlessContext {
public:
    OsMesaContext() {
        const int attribs[] = {OSMESA_FORMAT,
                               OSMESA_RGBA,
                               OSMESA_DEPTH_BITS,
                               24,
                               OSMESA_PROFILE,
                               OSMESA_CORE_PROFILE,
                               OSMESA_CONTEXT_MAJOR_VERSION,
                               3,
                               OSMESA_CONTEXT_MINOR_VERSION,
                               3,
                               0};
        context_ = OSMesaCreateContextAttribs(attribs, nullptr);
        if (!context_) throw std::runtime_error("OSMesa: cannot create an OpenGL 3.3 core context");
        buffer_.resize(16 * 16 * 4);
        if (!OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, 16, 16))
            throw std::runtime_error("OSMesa: OSMesaMakeCurrent failed");
        if (!gladLoadGL(reinterpret_cast<GLADloadfunc>(OSMesaGetProcAddress)))
            throw std::runtime_error("OSMesa: cannot load OpenGL functions");
    }
    ~OsMesaContext() override {
        if (context_) OSMesaDestroyContext(context_);
    }
    std::string description() const override { return "OSMesa (" + renderer_string() + ")"; }

private:
    OSMesaContext context_ = nullptr;
    std::vector<unsigned char> buffer_;
};

} // namespace

std::unique_ptr<HeadlessContext> HeadlessContext::create(const std::string& backend) {
    std::string egl_error;
    if (backend == "auto" || backend == "egl") {
        try {
            return std::make_unique<EglContext>();
        } catch (const std::exception& e) {
            if (backend == "egl") throw;
            egl_error = e.what();
        }
    }
    try {
        return std::make_unique<OsMesaContext>();
    } catch (const std::exception& e) {
        if (egl_error.empty()) throw;
        throw std::runtime_error(egl_error + "; " + e.what());
    }
}

} // namespace lodview
