#pragma once
// The 3D map view: map points, the current frame's points, both trajectories and the robot,
// drawn by the GLSL programs in shaders/ into an off-screen framebuffer that the panel shows as
// an image. Owns its GL objects; needs a current GL 3.3 context.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "gui/map_points.h"

namespace ceilsim::gui {

// Orbit camera: the eye sits `distance` from `target`, at azimuth `yaw` (from +x, counter-
// clockwise) and elevation `pitch`, looking at the target with +z up; perspective with a
// vertical field of view `fov_y`. View and projection are OpenGL's lookAt and perspective.
struct OrbitCamera {
  Eigen::Vector3f target = Eigen::Vector3f::Zero();
  float yaw = -1.0f, pitch = 0.9f, distance = 12.0f;  // radians, radians, metres
  float fov_y = 0.7853982f;                            // 45 degrees
  float near_plane = 0.05f, far_plane = 200.0f;

  Eigen::Vector3f Eye() const;
  Eigen::Matrix4f View() const;
  Eigen::Matrix4f Projection(float aspect) const;
  // Pixel (x right, y down, origin top-left) where a world point lands in a width x height
  // image; false when it is behind the eye.
  bool Project(const Eigen::Vector3f& p, int width, int height, Eigen::Vector2f* pixel) const;
};

// kConfidence: the surfels' confidence (DisplayPoints::confidence); the shader's mode 3 is the
// uniform colour of the frame's points.
enum class ColorMode { kHeight = 0, kNormal = 1, kCount = 2, kConfidence = 4 };

struct MapViewStyle {
  ColorMode color = ColorMode::kHeight;
  float point_size = 2.0f;  // pixels
  bool show_frame = true;   // highlight the current frame's points
  bool show_trajectories = true;
};

// A failed shader compile or link: what() holds the driver's log.
class ShaderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Trajectory3d {
  std::vector<Eigen::Vector3f> points;
  Eigen::Vector3f color = Eigen::Vector3f::Ones();
};

class MapView {
 public:
  MapView();  // compiles the embedded shaders; throws ShaderError
  ~MapView();
  MapView(const MapView&) = delete;
  MapView& operator=(const MapView&) = delete;

  // Uploads the points; with `confidence` the scalar attribute is their confidence (for
  // ColorMode::kConfidence), else their counts.
  void SetPoints(const DisplayPoints& points, bool confidence = false);
  void SetFramePoints(const std::vector<Eigen::Vector3f>& points);
  // Lines: trajectories and robot markers, replaced as a whole.
  void SetLines(const std::vector<Trajectory3d>& strips, const std::vector<Trajectory3d>& segments);
  // Draws into the off-screen framebuffer (resized to width x height); returns milliseconds.
  double Render(int width, int height, const OrbitCamera& camera, const MapViewStyle& style);
  // GL texture name holding the last render (row 0 at the bottom, as GL stores it).
  unsigned texture() const { return color_; }
  size_t drawn_points() const { return num_points_; }

 private:
  void Resize(int width, int height);
  unsigned points_program_ = 0, lines_program_ = 0;
  unsigned points_vao_ = 0, points_vbo_[3] = {0, 0, 0};
  unsigned frame_vao_ = 0, frame_vbo_ = 0;
  unsigned lines_vao_ = 0, lines_vbo_ = 0;
  unsigned fbo_ = 0, color_ = 0, depth_ = 0;
  int width_ = 0, height_ = 0;
  size_t num_points_ = 0, num_frame_ = 0;
  std::vector<std::pair<int, int>> strips_, segments_;  // (first, count) in the line buffer
  float z_min_ = 0, z_max_ = 1, max_count_ = 1;
  bool confidence_ = false;  // SetPoints uploads the confidence instead of the counts
};

// Compiles and links a program from the embedded shaders/<vert> and shaders/<frag>; throws
// ShaderError with the driver's log.
unsigned BuildProgram(const char* vert, const char* frag);
unsigned BuildProgramFromSource(const std::string& vert_source, const std::string& frag_source,
                                const std::string& name);

}  // namespace ceilsim::gui
