#pragma once
// The OpenGL 3.3 core functions ceilsim's GUI and ImGui's OpenGL 3 backend use, as function
// pointers loaded from the platform's GetProcAddress (glfwGetProcAddress or
// OSMesaGetProcAddress). ImGui's own gl3w loader dlopens libGL.so and cannot see OSMesa, so the
// backend is compiled with IMGUI_IMPL_OPENGL_LOADER_CUSTOM and this header force-included.
// To add a function: one X(...) line in the list and one #define at the end.
#include <GL/glcorearb.h>

#define CEILSIM_GL_FUNCTIONS(X) \
  X(PFNGLACTIVETEXTUREPROC, ActiveTexture) \
  X(PFNGLATTACHSHADERPROC, AttachShader) \
  X(PFNGLBINDBUFFERPROC, BindBuffer) \
  X(PFNGLBINDSAMPLERPROC, BindSampler) \
  X(PFNGLBINDTEXTUREPROC, BindTexture) \
  X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray) \
  X(PFNGLBLENDEQUATIONPROC, BlendEquation) \
  X(PFNGLBLENDEQUATIONSEPARATEPROC, BlendEquationSeparate) \
  X(PFNGLBLENDFUNCSEPARATEPROC, BlendFuncSeparate) \
  X(PFNGLBUFFERDATAPROC, BufferData) \
  X(PFNGLBUFFERSUBDATAPROC, BufferSubData) \
  X(PFNGLCLEARPROC, Clear) \
  X(PFNGLCLEARCOLORPROC, ClearColor) \
  X(PFNGLCOMPILESHADERPROC, CompileShader) \
  X(PFNGLCREATEPROGRAMPROC, CreateProgram) \
  X(PFNGLCREATESHADERPROC, CreateShader) \
  X(PFNGLDELETEBUFFERSPROC, DeleteBuffers) \
  X(PFNGLDELETEPROGRAMPROC, DeleteProgram) \
  X(PFNGLDELETESHADERPROC, DeleteShader) \
  X(PFNGLDELETETEXTURESPROC, DeleteTextures) \
  X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays) \
  X(PFNGLDETACHSHADERPROC, DetachShader) \
  X(PFNGLDISABLEPROC, Disable) \
  X(PFNGLDRAWELEMENTSPROC, DrawElements) \
  X(PFNGLDRAWELEMENTSBASEVERTEXPROC, DrawElementsBaseVertex) \
  X(PFNGLENABLEPROC, Enable) \
  X(PFNGLENABLEVERTEXATTRIBARRAYPROC, EnableVertexAttribArray) \
  X(PFNGLGENBUFFERSPROC, GenBuffers) \
  X(PFNGLGENTEXTURESPROC, GenTextures) \
  X(PFNGLGENVERTEXARRAYSPROC, GenVertexArrays) \
  X(PFNGLGETATTRIBLOCATIONPROC, GetAttribLocation) \
  X(PFNGLGETERRORPROC, GetError) \
  X(PFNGLGETINTEGERVPROC, GetIntegerv) \
  X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog) \
  X(PFNGLGETPROGRAMIVPROC, GetProgramiv) \
  X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog) \
  X(PFNGLGETSHADERIVPROC, GetShaderiv) \
  X(PFNGLGETSTRINGPROC, GetString) \
  X(PFNGLGETSTRINGIPROC, GetStringi) \
  X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation) \
  X(PFNGLISENABLEDPROC, IsEnabled) \
  X(PFNGLLINKPROGRAMPROC, LinkProgram) \
  X(PFNGLPIXELSTOREIPROC, PixelStorei) \
  X(PFNGLPOLYGONMODEPROC, PolygonMode) \
  X(PFNGLREADPIXELSPROC, ReadPixels) \
  X(PFNGLSCISSORPROC, Scissor) \
  X(PFNGLSHADERSOURCEPROC, ShaderSource) \
  X(PFNGLTEXIMAGE2DPROC, TexImage2D) \
  X(PFNGLTEXPARAMETERIPROC, TexParameteri) \
  X(PFNGLUNIFORM1IPROC, Uniform1i) \
  X(PFNGLUNIFORMMATRIX4FVPROC, UniformMatrix4fv) \
  X(PFNGLUSEPROGRAMPROC, UseProgram) \
  X(PFNGLVERTEXATTRIBPOINTERPROC, VertexAttribPointer) \
  X(PFNGLVIEWPORTPROC, Viewport) \
  X(PFNGLGENFRAMEBUFFERSPROC, GenFramebuffers) \
  X(PFNGLBINDFRAMEBUFFERPROC, BindFramebuffer) \
  X(PFNGLFRAMEBUFFERTEXTURE2DPROC, FramebufferTexture2D) \
  X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, CheckFramebufferStatus) \
  X(PFNGLDELETEFRAMEBUFFERSPROC, DeleteFramebuffers) \
  X(PFNGLGENRENDERBUFFERSPROC, GenRenderbuffers) \
  X(PFNGLBINDRENDERBUFFERPROC, BindRenderbuffer) \
  X(PFNGLRENDERBUFFERSTORAGEPROC, RenderbufferStorage) \
  X(PFNGLFRAMEBUFFERRENDERBUFFERPROC, FramebufferRenderbuffer) \
  X(PFNGLDELETERENDERBUFFERSPROC, DeleteRenderbuffers) \
  X(PFNGLUNIFORM1FPROC, Uniform1f) \
  X(PFNGLUNIFORM2FPROC, Uniform2f) \
  X(PFNGLUNIFORM3FPROC, Uniform3f) \
  X(PFNGLUNIFORM4FPROC, Uniform4f) \
  X(PFNGLDRAWARRAYSPROC, DrawArrays) \
  X(PFNGLDEPTHFUNCPROC, DepthFunc) \
  X(PFNGLDEPTHMASKPROC, DepthMask) \
  X(PFNGLCLEARDEPTHPROC, ClearDepth) \
  X(PFNGLFINISHPROC, Finish) \
  X(PFNGLFLUSHPROC, Flush) \
  X(PFNGLTEXSUBIMAGE2DPROC, TexSubImage2D) \
  X(PFNGLDISABLEVERTEXATTRIBARRAYPROC, DisableVertexAttribArray) \
  X(PFNGLBLENDFUNCPROC, BlendFunc) \
  X(PFNGLBINDATTRIBLOCATIONPROC, BindAttribLocation) \

struct CeilsimGlFunctions {
#define CEILSIM_GL_MEMBER(type, name) type name = nullptr;
  CEILSIM_GL_FUNCTIONS(CEILSIM_GL_MEMBER)
#undef CEILSIM_GL_MEMBER
};
extern CeilsimGlFunctions ceilsim_gl;

// Loads every function with `get_proc`; returns the name of the first one missing, or nullptr.
using CeilsimGetProc = void (*(*)(const char*))();
const char* CeilsimLoadGl(CeilsimGetProc get_proc);

#define glActiveTexture ceilsim_gl.ActiveTexture
#define glAttachShader ceilsim_gl.AttachShader
#define glBindBuffer ceilsim_gl.BindBuffer
#define glBindSampler ceilsim_gl.BindSampler
#define glBindTexture ceilsim_gl.BindTexture
#define glBindVertexArray ceilsim_gl.BindVertexArray
#define glBlendEquation ceilsim_gl.BlendEquation
#define glBlendEquationSeparate ceilsim_gl.BlendEquationSeparate
#define glBlendFuncSeparate ceilsim_gl.BlendFuncSeparate
#define glBufferData ceilsim_gl.BufferData
#define glBufferSubData ceilsim_gl.BufferSubData
#define glClear ceilsim_gl.Clear
#define glClearColor ceilsim_gl.ClearColor
#define glCompileShader ceilsim_gl.CompileShader
#define glCreateProgram ceilsim_gl.CreateProgram
#define glCreateShader ceilsim_gl.CreateShader
#define glDeleteBuffers ceilsim_gl.DeleteBuffers
#define glDeleteProgram ceilsim_gl.DeleteProgram
#define glDeleteShader ceilsim_gl.DeleteShader
#define glDeleteTextures ceilsim_gl.DeleteTextures
#define glDeleteVertexArrays ceilsim_gl.DeleteVertexArrays
#define glDetachShader ceilsim_gl.DetachShader
#define glDisable ceilsim_gl.Disable
#define glDrawElements ceilsim_gl.DrawElements
#define glDrawElementsBaseVertex ceilsim_gl.DrawElementsBaseVertex
#define glEnable ceilsim_gl.Enable
#define glEnableVertexAttribArray ceilsim_gl.EnableVertexAttribArray
#define glGenBuffers ceilsim_gl.GenBuffers
#define glGenTextures ceilsim_gl.GenTextures
#define glGenVertexArrays ceilsim_gl.GenVertexArrays
#define glGetAttribLocation ceilsim_gl.GetAttribLocation
#define glGetError ceilsim_gl.GetError
#define glGetIntegerv ceilsim_gl.GetIntegerv
#define glGetProgramInfoLog ceilsim_gl.GetProgramInfoLog
#define glGetProgramiv ceilsim_gl.GetProgramiv
#define glGetShaderInfoLog ceilsim_gl.GetShaderInfoLog
#define glGetShaderiv ceilsim_gl.GetShaderiv
#define glGetString ceilsim_gl.GetString
#define glGetStringi ceilsim_gl.GetStringi
#define glGetUniformLocation ceilsim_gl.GetUniformLocation
#define glIsEnabled ceilsim_gl.IsEnabled
#define glLinkProgram ceilsim_gl.LinkProgram
#define glPixelStorei ceilsim_gl.PixelStorei
#define glPolygonMode ceilsim_gl.PolygonMode
#define glReadPixels ceilsim_gl.ReadPixels
#define glScissor ceilsim_gl.Scissor
#define glShaderSource ceilsim_gl.ShaderSource
#define glTexImage2D ceilsim_gl.TexImage2D
#define glTexParameteri ceilsim_gl.TexParameteri
#define glUniform1i ceilsim_gl.Uniform1i
#define glUniformMatrix4fv ceilsim_gl.UniformMatrix4fv
#define glUseProgram ceilsim_gl.UseProgram
#define glVertexAttribPointer ceilsim_gl.VertexAttribPointer
#define glViewport ceilsim_gl.Viewport
#define glGenFramebuffers ceilsim_gl.GenFramebuffers
#define glBindFramebuffer ceilsim_gl.BindFramebuffer
#define glFramebufferTexture2D ceilsim_gl.FramebufferTexture2D
#define glCheckFramebufferStatus ceilsim_gl.CheckFramebufferStatus
#define glDeleteFramebuffers ceilsim_gl.DeleteFramebuffers
#define glGenRenderbuffers ceilsim_gl.GenRenderbuffers
#define glBindRenderbuffer ceilsim_gl.BindRenderbuffer
#define glRenderbufferStorage ceilsim_gl.RenderbufferStorage
#define glFramebufferRenderbuffer ceilsim_gl.FramebufferRenderbuffer
#define glDeleteRenderbuffers ceilsim_gl.DeleteRenderbuffers
#define glUniform1f ceilsim_gl.Uniform1f
#define glUniform2f ceilsim_gl.Uniform2f
#define glUniform3f ceilsim_gl.Uniform3f
#define glUniform4f ceilsim_gl.Uniform4f
#define glDrawArrays ceilsim_gl.DrawArrays
#define glDepthFunc ceilsim_gl.DepthFunc
#define glDepthMask ceilsim_gl.DepthMask
#define glClearDepth ceilsim_gl.ClearDepth
#define glFinish ceilsim_gl.Finish
#define glFlush ceilsim_gl.Flush
#define glTexSubImage2D ceilsim_gl.TexSubImage2D
#define glDisableVertexAttribArray ceilsim_gl.DisableVertexAttribArray
#define glBlendFunc ceilsim_gl.BlendFunc
#define glBindAttribLocation ceilsim_gl.BindAttribLocation
