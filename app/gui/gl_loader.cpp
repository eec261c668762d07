#include "gui/gl_loader.h"

#include <string>

CeilsimGlFunctions ceilsim_gl;

const char* CeilsimLoadGl(CeilsimGetProc get_proc) {
  static std::string missing;
#define CEILSIM_GL_LOAD(type, name)                                              \
  ceilsim_gl.name = reinterpret_cast<type>(get_proc("gl" #name));                \
  if (ceilsim_gl.name == nullptr) {                                              \
    missing = "gl" #name;                                                        \
    return missing.c_str();                                                      \
  }
  CEILSIM_GL_FUNCTIONS(CEILSIM_GL_LOAD)
#undef CEILSIM_GL_LOAD
  return nullptr;
}
