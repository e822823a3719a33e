// SPDX-License-Identifier: MIT
// Mesa's llvmpipe through EGL (a surfaceless context): draws a frame's snapped screen triangles
// and reads back ids, depths and colours for CompareFrames (gl_compare.h).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <mutex>
#include <sstream>

#include "core/varyings.h"
#include "harness/gl/gl_raster.h"
#include "reference/raster.h"
#include <unistd.h>

#if SLR_WITH_GL
#include <EGL/egl.h>
#include <EGL/eglext.h>
#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
#endif

#include "harness/gl/gl_compare.h"

namespace slr {
namespace {

#if SLR_WITH_GL

const char* const kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in uint id;
layout(location = 2) in vec4 colourQ;  // Gouraud: colour q and q (screen-linear)
flat out uint triangleId;
noperspective out vec4 interpolated;
void main() { triangleId = id; interpolated = colourQ; gl_Position = vec4(position, 1.0); })";
const char* const kFragmentShader = R"(#version 330 core
flat in uint triangleId;
noperspective in vec4 interpolated;
layout(location = 0) out uint outId;
layout(location = 1) out vec4 outColour;
void main() { outId = triangleId; outColour = vec4(interpolated.rgb / interpolated.a, 1.0); })";

class EglLlvmpipe final : public GlRasterizer {
public:
    static std::unique_ptr<EglLlvmpipe> Open(std::string* why);
    ~EglLlvmpipe() override {
        if (display_ != EGL_NO_DISPLAY) {
            eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
            if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
            eglTerminate(display_);
        }
    }
    std::string Renderer() const override { return renderer_; }
    GlComparison Compare(const std::vector<ScreenTriangle>& triangles, const Image& reference,
                         const GlColours& colours) override;

private:
    bool Build(std::string* why);
    void Resize(int w, int h);

    EGLDisplay display_ = EGL_NO_DISPLAY;
    EGLContext context_ = EGL_NO_CONTEXT;
    std::string renderer_;
    GLuint program_ = 0, vao_ = 0, vbo_ = 0, fbo_ = 0, idBuffer_ = 0, colourBuffer_ = 0, depthBuffer_ = 0;
    int width_ = 0, height_ = 0, viewport_ = 0;
    std::mutex lock_;
};

std::unique_ptr<EglLlvmpipe> EglLlvmpipe::Open(std::string* why) {
    // Mesa's software rasterizer, surfaceless, on the calling thread (unless told otherwise).
    setenv("EGL_PLATFORM", "surfaceless", 0);
    setenv("GALLIUM_DRIVER", "llvmpipe", 0);
    setenv("LIBGL_ALWAYS_SOFTWARE", "1", 0);
    setenv("LP_NUM_THREADS", "0", 0);
    auto gl = std::make_unique<EglLlvmpipe>();
    auto getDisplay = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    gl->display_ = getDisplay ? getDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr)
                              : eglGetDisplay(EGL_DEFAULT_DISPLAY);
    EGLint major = 0, minor = 0;
    if (gl->display_ == EGL_NO_DISPLAY || !eglInitialize(gl->display_, &major, &minor)) {
        gl->display_ = EGL_NO_DISPLAY;
        *why = "no EGL display (Mesa's EGL and libgl1-mesa-dri: apt-get install libegl-mesa0 libgl1-mesa-dri)";
        return nullptr;
    }
    if (!eglBindAPI(EGL_OPENGL_API)) {
        *why = "EGL has no desktop OpenGL";
        return nullptr;
    }
    const EGLint attributes[] = {
        EGL_CONTEXT_MAJOR_VERSION,           4,       EGL_CONTEXT_MINOR_VERSION, 5, EGL_CONTEXT_OPENGL_PROFILE_MASK,
        EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    gl->context_ = eglCreateContext(gl->display_, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attributes);
    if (gl->context_ == EGL_NO_CONTEXT) {
        *why = "no OpenGL 4.5 core context (glClipControl)";
        return nullptr;
    }
    if (!eglMakeCurrent(gl->display_, EGL_NO_SURFACE, EGL_NO_SURFACE, gl->context_)) {
        *why = "cannot make the surfaceless context current";
        return nullptr;
    }
    const char* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    const char* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    gl->renderer_ = std::string(renderer ? renderer : "?") + ", " + (version ? version : "?");
    if (!renderer || std::string(renderer).find("llvmpipe") == std::string::npos) {
        *why = "the GL renderer is " + gl->renderer_ + ", not Mesa's llvmpipe";
        return nullptr;
    }
    if (!gl->Build(why)) return nullptr;
    eglMakeCurrent(gl->display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    return gl;
}

GLuint Compile(GLenum kind, const char* source, std::string* why) {
    const GLuint s = glCreateShader(kind);
    glShaderSource(s, 1, &source, nullptr);
    glCompileShader(s);
    GLint ok = 0;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[1024] = {0};
        glGetShaderInfoLog(s, sizeof log - 1, nullptr, log);
        *why = std::string("GL shader: ") + log;
    }
    return s;
}

bool EglLlvmpipe::Build(std::string* why) {
    program_ = glCreateProgram();
    glAttachShader(program_, Compile(GL_VERTEX_SHADER, kVertexShader, why));
    glAttachShader(program_, Compile(GL_FRAGMENT_SHADER, kFragmentShader, why));
    glLinkProgram(program_);
    GLint ok = 0;
    glGetProgramiv(program_, GL_LINK_STATUS, &ok);
    if (!ok) {
        if (why->empty()) *why = "GL program does not link";
        return false;
    }
    glGenVertexArrays(1, &vao_);
    glBindVertexArray(vao_);
    glGenBuffers(1, &vbo_);
    glBindBuffer(GL_ARRAY_BUFFER, vbo_);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 32, nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribIPointer(1, 1, GL_UNSIGNED_INT, 32, reinterpret_cast<void*>(12));
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, 32, reinterpret_cast<void*>(16));
    GLint dims[2] = {0, 0};
    glGetIntegerv(GL_MAX_VIEWPORT_DIMS, dims);
    viewport_ = 1;
    while (viewport_ * 2 <= std::min(dims[0], dims[1])) viewport_ *= 2;
    glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
    glEnable(GL_DEPTH_CLAMP);  // no clipping at the near and far planes either
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDisable(GL_CULL_FACE);
    glDisable(GL_DITHER);
    if (glGetError() != GL_NO_ERROR) {
        *why = "GL set-up failed";
        return false;
    }
    return true;
}

void EglLlvmpipe::Resize(int w, int h) {
    if (w == width_ && h == height_) return;
    if (fbo_ == 0) {
        glGenFramebuffers(1, &fbo_);
        glGenRenderbuffers(1, &idBuffer_);
        glGenRenderbuffers(1, &colourBuffer_);
        glGenRenderbuffers(1, &depthBuffer_);
    }
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
    glBindRenderbuffer(GL_RENDERBUFFER, idBuffer_);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_R32UI, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, idBuffer_);
    glBindRenderbuffer(GL_RENDERBUFFER, colourBuffer_);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA32F, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_RENDERBUFFER, colourBuffer_);
    const GLenum buffers[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    glDrawBuffers(2, buffers);
    glBindRenderbuffer(GL_RENDERBUFFER, depthBuffer_);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depthBuffer_);
    width_ = w, height_ = h;
}

GlComparison EglLlvmpipe::Compare(const std::vector<ScreenTriangle>& triangles, const Image& reference,
                                  const GlColours& colours) {
    std::lock_guard<std::mutex> hold(lock_);
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) {
        GlComparison c;
        c.skipped = "cannot make the GL context current";
        return c;
    }
    const int w = reference.width, h = reference.height;
    Resize(w, h);
    // Each vertex: x, y, z as float NDC (exact: a multiple of 1/256 px over V/2, a power of two),
    // and the triangle's index. Depth: z / 2, an exact halving, so that slr's z in [0, 1] stays
    // below the cleared 1.
    // Drawn: corners within kGlReach px of the origin (llvmpipe missed most samples of a triangle
    // reaching 4400 px: seed 8, case 6877), inside the viewport's V / 2 in any case.
    const double half = viewport_ / 2.0, limit = std::min(half - 1, kGlReach);
    std::vector<char> drawn(triangles.size(), 0);
    struct Vertex {
        float x, y, z;
        std::uint32_t id;
        float r, g, b, q;  // colour q and q (Gouraud), as llvmpipe interpolates them in float
    };
    std::vector<Vertex> vertices;
    vertices.reserve(3 * triangles.size());
    for (std::size_t t = 0; t < triangles.size(); ++t) {
        bool inside = true;
        for (const ScreenVertex& v : triangles[t].v) {
            const double x = double(v.x) / double(kSubpixelScale), y = double(v.y) / double(kSubpixelScale);
            inside &= std::abs(x) < limit && std::abs(y) < limit && v.zWin >= 0 && v.zWin <= 1;
        }
        if (!inside) continue;
        drawn[t] = 1;
        for (const ScreenVertex& v : triangles[t].v) {
            const double q = colours.perspective ? v.q : 1.0;
            vertices.push_back({float(double(v.x) / double(kSubpixelScale) / half),
                                float(double(v.y) / double(kSubpixelScale) / half), float(v.zWin / 2), std::uint32_t(t),
                                float(v.varyings[kVaryingColour] * q), float(v.varyings[kVaryingColour + 1] * q),
                                float(v.varyings[kVaryingColour + 2] * q), float(q)});
        }
    }
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
    glViewport(-viewport_ / 2, -viewport_ / 2, viewport_, viewport_);
    const GLuint none[4] = {kNoTriangle, 0, 0, 0};
    const GLfloat far = 1.0f;
    const GLfloat black[4] = {0, 0, 0, 0};
    glClearBufferuiv(GL_COLOR, 0, none);
    glClearBufferfv(GL_COLOR, 1, black);
    glClearBufferfv(GL_DEPTH, 0, &far);
    glUseProgram(program_);
    glBindVertexArray(vao_);
    glBindBuffer(GL_ARRAY_BUFFER, vbo_);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(vertices.size() * sizeof(Vertex)), vertices.data(), GL_STREAM_DRAW);
    glDrawArrays(GL_TRIANGLES, 0, GLsizei(vertices.size()));
    std::vector<std::uint32_t> ids(std::size_t(w) * std::size_t(h));
    std::vector<float> depth(ids.size());
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, w, h, GL_RED_INTEGER, GL_UNSIGNED_INT, ids.data());
    glReadPixels(0, 0, w, h, GL_DEPTH_COMPONENT, GL_FLOAT, depth.data());
    std::vector<float> colour;
    if (colours.compare) {
        colour.resize(4 * ids.size());
        glReadBuffer(GL_COLOR_ATTACHMENT1);
        glReadPixels(0, 0, w, h, GL_RGBA, GL_FLOAT, colour.data());
        glReadBuffer(GL_COLOR_ATTACHMENT0);
    }
    const GLenum error = glGetError();
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (error != GL_NO_ERROR) {
        GlComparison c;
        c.skipped = "GL error " + std::to_string(error) + " drawing the frame";
        return c;
    }
    return CompareFrames(triangles, reference, drawn, ids, depth, colour, colours, renderer_);
}

#endif  // SLR_WITH_GL

}  // namespace

GlRasterizer* GlRasterizer::Get(std::string* why) {
    static std::mutex once;
    static std::unique_ptr<GlRasterizer> instance;
    static std::string reason;
    static bool tried = false;
    static pid_t owner = 0;
    std::lock_guard<std::mutex> hold(once);
    if (tried && owner != getpid()) {
        // A forked child (an isolated campaign's): the parent's context is not its own to use or
        // destroy; it opens one of its own.
        (void)instance.release();
        tried = false;
    }
    if (!tried) {
        tried = true;
        owner = getpid();
#if SLR_WITH_GL
        instance = EglLlvmpipe::Open(&reason);
#else
        reason = "this slr was built without EGL (SLR_WITH_GL=OFF)";
#endif
    }
    if (!instance && why) *why = reason;
    return instance.get();
}

}  // namespace slr
