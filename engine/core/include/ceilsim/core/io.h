#pragma once
// File formats fixed by CONVENTIONS.md. Every reader throws InputError naming the file and
// what is wrong with it; writers throw InputError when the file cannot be written.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "ceilsim/core/image.h"

namespace ceilsim {

// PFM: one channel, little-endian (scale -1), rows stored bottom-to-top.
void WritePfm(const std::string& path, const ImageF& image);
ImageF ReadPfm(const std::string& path);

// 16-bit gray PNG in TUM units: value = round(metres * 5000), 0 = no data.
constexpr double kPng16UnitsPerMetre = 5000.0;
void WritePng16(const std::string& path, const ImageF& metres);
ImageF ReadPng16(const std::string& path);
// 8-bit gray preview: near = light, no data = black, scaled over [0, max_range].
void WritePreviewPng(const std::string& path, const ImageF& metres, double max_range);
// An 8-bit PNG (1 gray, 3 RGB or 4 RGBA channels, rows top first, `stride` bytes apart),
// written atomically (atomic_file.h). Throws InputError naming the path.
void WritePng8(const std::string& path, int width, int height, int channels, const uint8_t* data,
               int stride);

// Binary little-endian PLY with float x y z and, when present, nx ny nz and uint count.
struct PointCloud {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> normals;  // empty or one per point
  std::vector<uint32_t> counts;          // empty or one per point
  // Surfel properties (written as float radius, confidence, sigma), empty or one per point.
  std::vector<float> radii;        // metres
  std::vector<float> confidences;  // frames that confirmed the surfel
  std::vector<float> sigmas;       // metres
};
void WritePly(const std::string& path, const PointCloud& cloud);
// Reads ascii, binary_little_endian and binary_big_endian PLY as CloudCompare, MeshLab, Open3D
// and PCL write them: the vertex element's x y z (and nx ny nz or normal_x normal_y normal_z,
// and count) of any scalar type (char/int8 ... double/float64) in any order; other properties,
// list properties and other elements (faces, a camera) are read and skipped. Errors name the
// file, the line (ascii) or byte (binary), the element, vertex and property; counts are checked
// against the bytes the file holds before anything is allocated.
PointCloud ReadPly(const std::string& path);

// TUM trajectory: "timestamp tx ty tz qx qy qz qw" of the camera's OPTICAL frame in the world.
struct StampedPose {
  double timestamp = 0.0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // world <- optical
};
void WriteTum(const std::string& path, const std::vector<StampedPose>& trajectory);
std::vector<StampedPose> ReadTum(const std::string& path);

}  // namespace ceilsim
