// EGL: surfaceless Mesa platform first (works without X, Wayland or a GPU), then the default
// display; desktop OpenGL (MuJoCo 2.2.2 needs the compatibility profile), no surface.
#include "sim/egl_context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/gl.h>

#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace galio {
namespace {

std::string EglErrorName(EGLint error) {
  switch (error) {
    case EGL_SUCCESS:
      return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED:
      return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS:
      return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC:
      return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE:
      return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG:
      return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT:
      return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY:
      return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH:
      return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER:
      return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE:
      return "EGL_BAD_SURFACE";
    default: {
      char text[32];
      std::snprintf(text, sizeof(text), "EGL error 0x%04x", error);
      return text;
    }
  }
}

[[noreturn]] void Fail(const std::string& step) {
  throw std::runtime_error("headless OpenGL (EGL) unavailable: " + step + " failed (" +
                           EglErrorName(eglGetError()) + ")");
}

bool HasExtension(const char* list, const char* name) {
  if (!list) return false;
  const size_t len = std::strlen(name);
  for (const char* p = std::strstr(list, name); p; p = std::strstr(p + len, name)) {
    if ((p == list || p[-1] == ' ') && (p[len] == ' ' || p[len] == '\0')) return true;
  }
  return false;
}

// The surfaceless platform of Mesa if the EGL library offers it, else the default display.
EGLDisplay OpenDisplay(std::string* how) {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (get_platform_display && HasExtension(client, "EGL_MESA_platform_surfaceless")) {
    EGLDisplay display =
        get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (display != EGL_NO_DISPLAY && eglInitialize(display, nullptr, nullptr)) {
      *how = "EGL surfaceless platform (Mesa)";
      return display;
    }
  }
  EGLDisplay display = eglGetDisplay(EGL_DEFAULT_DISPLAY);
  if (display == EGL_NO_DISPLAY) Fail("eglGetDisplay(EGL_DEFAULT_DISPLAY)");
  if (!eglInitialize(display, nullptr, nullptr)) Fail("eglInitialize(default display)");
  *how = "EGL default display";
  return display;
}

}  // namespace

EglContext::EglContext() {
  std::string how;
  EGLDisplay display = OpenDisplay(&how);
  display_ = display;

  // MuJoCo renders into its own framebuffer objects: the config only needs to support desktop
  // OpenGL; no window or pbuffer surface is ever created.
  const EGLint config_attribs[] = {EGL_RENDERABLE_TYPE,
                                   EGL_OPENGL_BIT,
                                   EGL_RED_SIZE,
                                   8,
                                   EGL_GREEN_SIZE,
                                   8,
                                   EGL_BLUE_SIZE,
                                   8,
                                   EGL_ALPHA_SIZE,
                                   8,
                                   EGL_DEPTH_SIZE,
                                   24,
                                   EGL_SURFACE_TYPE,
                                   0,
                                   EGL_NONE};
  EGLConfig config = nullptr;
  EGLint count = 0;
  if (!eglChooseConfig(display, config_attribs, &config, 1, &count)) Fail("eglChooseConfig");
  if (count < 1) {
    // Displays with the no-config extension accept a context without a config.
    if (!HasExtension(eglQueryString(display, EGL_EXTENSIONS), "EGL_KHR_no_config_context")) {
      throw std::runtime_error(
          "headless OpenGL (EGL) unavailable: no RGBA8 + depth24 OpenGL config");
    }
    config = EGL_NO_CONFIG_KHR;
  }
  if (!eglBindAPI(EGL_OPENGL_API)) Fail("eglBindAPI(EGL_OPENGL_API)");
  EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, nullptr);
  if (context == EGL_NO_CONTEXT) Fail("eglCreateContext");
  context_ = context;
  if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
    eglDestroyContext(display, context);
    Fail("eglMakeCurrent without a surface");
  }
  const char* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const char* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  description_ = how + ", OpenGL " + (version ? version : "?") + " on " +
                 (renderer ? renderer : "unknown renderer");
}

EglContext::~EglContext() {
  // The display stays initialised: EGL shares it with every other context of the process.
  EGLDisplay display = static_cast<EGLDisplay>(display_);
  eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(display, static_cast<EGLContext>(context_));
}

}  // namespace galio
