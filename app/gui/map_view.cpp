#include "gui/map_view.h"

#include <chrono>
#include <cmath>
#include <string>

#include "gui/gl_loader.h"
#include "gui/shaders.h"

namespace ceilsim::gui {

Eigen::Vector3f OrbitCamera::Eye() const {
  return target + distance * Eigen::Vector3f(std::cos(pitch) * std::cos(yaw),
                                             std::cos(pitch) * std::sin(yaw), std::sin(pitch));
}

// gluLookAt: rows are the camera's right, up and backward axes.
Eigen::Matrix4f OrbitCamera::View() const {
  const Eigen::Vector3f eye = Eye();
  const Eigen::Vector3f f = (target - eye).normalized();
  const Eigen::Vector3f s = f.cross(Eigen::Vector3f::UnitZ()).normalized();
  const Eigen::Vector3f u = s.cross(f);
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m;
}

// gluPerspective.
Eigen::Matrix4f OrbitCamera::Projection(float aspect) const {
  const float t = 1.0f / std::tan(fov_y / 2);
  Eigen::Matrix4f m = Eigen::Matrix4f::Zero();
  m(0, 0) = t / aspect;
  m(1, 1) = t;
  m(2, 2) = (far_plane + near_plane) / (near_plane - far_plane);
  m(2, 3) = 2 * far_plane * near_plane / (near_plane - far_plane);
  m(3, 2) = -1;
  return m;
}

bool OrbitCamera::Project(const Eigen::Vector3f& p, int width, int height, Eigen::Vector2f* pixel) const {
  const Eigen::Vector4f c = Projection(float(width) / height) * View() * p.homogeneous();
  if (c.w() <= 0) return false;
  const float x = c.x() / c.w(), y = c.y() / c.w();
  *pixel = Eigen::Vector2f((x + 1) / 2 * width, (1 - y) / 2 * height);
  return true;
}

namespace {

unsigned Compile(GLenum type, const std::string& source, const std::string& name) {
  const GLuint s = glCreateShader(type);
  const char* text = source.c_str();
  glShaderSource(s, 1, &text, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    GLint n = 0;
    glGetShaderiv(s, GL_INFO_LOG_LENGTH, &n);
    std::string log(size_t(std::max(n, 1)), '\0');
    glGetShaderInfoLog(s, n, nullptr, log.data());
    glDeleteShader(s);
    throw ShaderError("shader " + name + " failed to compile:\n" + log);
  }
  return s;
}

std::string Source(const char* name) {
  const auto bytes = shaders::Find(name);
  if (bytes.empty()) throw ShaderError(std::string("shader ") + name + " is not embedded");
  return std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

}  // namespace

unsigned BuildProgramFromSource(const std::string& vert_source, const std::string& frag_source,
                                const std::string& name) {
  const GLuint vs = Compile(GL_VERTEX_SHADER, vert_source, name + " (vertex)");
  GLuint fs = 0;
  try {
    fs = Compile(GL_FRAGMENT_SHADER, frag_source, name + " (fragment)");
  } catch (...) {
    glDeleteShader(vs);
    throw;
  }
  const GLuint p = glCreateProgram();
  glAttachShader(p, vs);
  glAttachShader(p, fs);
  glLinkProgram(p);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    GLint n = 0;
    glGetProgramiv(p, GL_INFO_LOG_LENGTH, &n);
    std::string log(size_t(std::max(n, 1)), '\0');
    glGetProgramInfoLog(p, n, nullptr, log.data());
    glDeleteProgram(p);
    throw ShaderError("program " + name + " failed to link:\n" + log);
  }
  return p;
}

unsigned BuildProgram(const char* vert, const char* frag) {
  return BuildProgramFromSource(Source(vert), Source(frag), std::string(vert) + "+" + frag);
}

MapView::MapView() {
  points_program_ = BuildProgram("points.vert", "points.frag");
  lines_program_ = BuildProgram("lines.vert", "lines.frag");
  glGenVertexArrays(1, &points_vao_);
  glGenBuffers(3, points_vbo_);
  glBindVertexArray(points_vao_);
  glBindBuffer(GL_ARRAY_BUFFER, points_vbo_[0]);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  glBindBuffer(GL_ARRAY_BUFFER, points_vbo_[1]);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 1, GL_FLOAT, GL_FALSE, 0, nullptr);
  glBindBuffer(GL_ARRAY_BUFFER, points_vbo_[2]);
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, 0, nullptr);

  glGenVertexArrays(1, &frame_vao_);
  glGenBuffers(1, &frame_vbo_);
  glBindVertexArray(frame_vao_);
  glBindBuffer(GL_ARRAY_BUFFER, frame_vbo_);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);

  glGenVertexArrays(1, &lines_vao_);
  glGenBuffers(1, &lines_vbo_);
  glBindVertexArray(lines_vao_);
  glBindBuffer(GL_ARRAY_BUFFER, lines_vbo_);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                        reinterpret_cast<void*>(3 * sizeof(float)));
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
}

MapView::~MapView() {
  glDeleteProgram(points_program_);
  glDeleteProgram(lines_program_);
  glDeleteBuffers(3, points_vbo_);
  glDeleteBuffers(1, &frame_vbo_);
  glDeleteBuffers(1, &lines_vbo_);
  glDeleteVertexArrays(1, &points_vao_);
  glDeleteVertexArrays(1, &frame_vao_);
  glDeleteVertexArrays(1, &lines_vao_);
  if (fbo_) glDeleteFramebuffers(1, &fbo_);
  if (color_) glDeleteTextures(1, &color_);
  if (depth_) glDeleteRenderbuffers(1, &depth_);
}

void MapView::SetPoints(const DisplayPoints& d, bool confidence) {
  confidence_ = confidence;
  glBindBuffer(GL_ARRAY_BUFFER, points_vbo_[0]);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(d.xyz.size() * sizeof(float)), d.xyz.data(), GL_STATIC_DRAW);
  glBindBuffer(GL_ARRAY_BUFFER, points_vbo_[1]);
  // The scalar attribute: observation counts, or the confidence when the view colours by it.
  const std::vector<float>& scalar =
      confidence_ && d.confidence.size() == d.count.size() ? d.confidence : d.count;
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(scalar.size() * sizeof(float)), scalar.data(),
               GL_STATIC_DRAW);
  glBindBuffer(GL_ARRAY_BUFFER, points_vbo_[2]);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(d.normal.size() * sizeof(float)), d.normal.data(), GL_STATIC_DRAW);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  num_points_ = d.size();
  z_min_ = d.z_min;
  z_max_ = d.z_max;
  max_count_ = float(d.max_count);
}

void MapView::SetFramePoints(const std::vector<Eigen::Vector3f>& points) {
  glBindBuffer(GL_ARRAY_BUFFER, frame_vbo_);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(points.size() * sizeof(Eigen::Vector3f)), points.data(),
               GL_DYNAMIC_DRAW);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  num_frame_ = points.size();
}

void MapView::SetLines(const std::vector<Trajectory3d>& strips, const std::vector<Trajectory3d>& segments) {
  std::vector<float> v;
  strips_.clear();
  segments_.clear();
  const auto add = [&v](const Trajectory3d& t, std::vector<std::pair<int, int>>* ranges) {
    ranges->push_back({int(v.size() / 6), int(t.points.size())});
    for (const Eigen::Vector3f& p : t.points)
      v.insert(v.end(), {p.x(), p.y(), p.z(), t.color.x(), t.color.y(), t.color.z()});
  };
  for (const Trajectory3d& t : strips) add(t, &strips_);
  for (const Trajectory3d& t : segments) add(t, &segments_);
  glBindBuffer(GL_ARRAY_BUFFER, lines_vbo_);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(v.size() * sizeof(float)), v.data(), GL_DYNAMIC_DRAW);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
}

void MapView::Resize(int width, int height) {
  if (width == width_ && height == height_ && fbo_) return;
  width_ = width;
  height_ = height;
  if (!fbo_) {
    glGenFramebuffers(1, &fbo_);
    glGenTextures(1, &color_);
    glGenRenderbuffers(1, &depth_);
  }
  glBindTexture(GL_TEXTURE_2D, color_);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glBindRenderbuffer(GL_RENDERBUFFER, depth_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color_, 0);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glBindTexture(GL_TEXTURE_2D, 0);
  if (status != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("3D view: framebuffer incomplete (status " + std::to_string(status) + ")");
}

double MapView::Render(int width, int height, const OrbitCamera& camera, const MapViewStyle& style) {
  const auto t0 = std::chrono::steady_clock::now();
  width = std::max(width, 1);
  height = std::max(height, 1);
  Resize(width, height);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glViewport(0, 0, width, height);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glEnable(GL_PROGRAM_POINT_SIZE);
  glClearColor(0.06f, 0.06f, 0.08f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

  const Eigen::Matrix4f mvp = camera.Projection(float(width) / height) * camera.View();
  glUseProgram(points_program_);
  const auto loc = [this](const char* n) { return glGetUniformLocation(points_program_, n); };
  glUniformMatrix4fv(loc("mvp"), 1, GL_FALSE, mvp.data());
  glUniform1i(loc("color_mode"), int(style.color));
  glUniform2f(loc("height_range"), z_min_, z_max_);
  glUniform1f(loc("max_count"), max_count_);
  glUniform1f(loc("point_size"), style.point_size);
  glBindVertexArray(points_vao_);
  glDrawArrays(GL_POINTS, 0, GLsizei(num_points_));
  if (style.show_frame && num_frame_ > 0) {
    glUniform1i(loc("color_mode"), 3);
    glUniform3f(loc("uniform_color"), 1.0f, 0.2f, 0.9f);
    glUniform1f(loc("point_size"), style.point_size + 1.0f);
    glBindVertexArray(frame_vao_);
    glDrawArrays(GL_POINTS, 0, GLsizei(num_frame_));
  }
  if (style.show_trajectories) {
    glUseProgram(lines_program_);
    glUniformMatrix4fv(glGetUniformLocation(lines_program_, "mvp"), 1, GL_FALSE, mvp.data());
    glBindVertexArray(lines_vao_);
    glDisable(GL_DEPTH_TEST);  // the robot and its trails stay visible through the map
    for (auto [first, count] : strips_) glDrawArrays(GL_LINE_STRIP, first, count);
    for (auto [first, count] : segments_) glDrawArrays(GL_LINES, first, count);
  }
  glBindVertexArray(0);
  glUseProgram(0);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_PROGRAM_POINT_SIZE);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glFinish();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace ceilsim::gui
