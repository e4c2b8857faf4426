// A headless OpenGL context through EGL: no window system, no GPU needed (Mesa's llvmpipe
// renders on the CPU). MuJoCo draws into its own offscreen framebuffer, so the context needs no
// surface at all.
#pragma once

#include <string>

namespace galio {

class EglContext {
 public:
  // Creates the context and makes it current on the calling thread. Throws std::runtime_error
  // saying which EGL step failed (and with which EGL error) when no context can be made.
  EglContext();
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  // How the display was obtained ("surfaceless (Mesa)" or "default") and the GL renderer.
  const std::string& description() const { return description_; }

 private:
  void* display_ = nullptr;  // EGLDisplay
  void* context_ = nullptr;  // EGLContext
  std::string description_;
};

}  // namespace galio
