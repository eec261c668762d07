// ceilsim render: one range image (or one per pose of a poses file) of a world, written as PFM,
// 16-bit PNG or an 8-bit preview. See docs/sensor.md "Command line".
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "ceilsim/core/error.h"
#include "ceilsim/core/io.h"
#include "ceilsim/core/pose.h"
#include "ceilsim/sensor/range_camera.h"
#include "ceilsim/world/world_loader.h"
#include "cli/verb.h"

namespace ceilsim::cli {
namespace {

struct RenderArgs {
  std::string world, pose, poses_file, size = "640x480", method = "exact", noise = "none", out;
  double hfov = 60.0, max_range = 20.0, min_range = 0.1, step = 0.01;
  uint64_t seed = 0;
  int threads = 0;
  bool depth = false, preview = false, time = false;
};

bool EndsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

std::vector<Pose> ReadPoses(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the poses file");
  std::vector<Pose> poses;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    poses.push_back(ParsePose(line, path + ":" + std::to_string(n)));
  }
  if (poses.empty()) throw InputError(path + ": no poses in the file");
  return poses;
}

std::string FramePath(const std::string& pattern, size_t i) {
  const size_t at = pattern.find("{i}");
  if (at == std::string::npos) return pattern;
  char index[32];
  std::snprintf(index, sizeof index, "%02zu", i);
  return pattern.substr(0, at) + index + pattern.substr(at + 3);
}

enum class Format { kPfm, kPng16, kPreview };

Format FormatOf(const RenderArgs& a) {
  if (a.preview || EndsWith(a.out, ".preview.png")) {
    if (!EndsWith(a.out, ".png")) throw InputError("--out: '" + a.out + "': a preview must be a .png file");
    return Format::kPreview;
  }
  if (EndsWith(a.out, ".png")) return Format::kPng16;
  if (EndsWith(a.out, ".pfm")) return Format::kPfm;
  throw InputError("--out: '" + a.out + "' has no known extension (.pfm, .png, .preview.png)");
}

void Write(const RenderArgs& a, const std::string& path, const CameraIntrinsics& K, const ImageF& range) {
  const ImageF image = a.depth ? RangeToDepth(K, range) : range;
  switch (FormatOf(a)) {
    case Format::kPreview: WritePreviewPng(path, image, K.max_range); break;
    case Format::kPng16: WritePng16(path, image); break;
    case Format::kPfm: WritePfm(path, image); break;
  }
}

int Run(const RenderArgs& a) {
  CameraOptions options;
  ParseSize(a.size, "--size", &options.intrinsics.width, &options.intrinsics.height);
  options.intrinsics.hfov = Deg2Rad(a.hfov);
  options.intrinsics.max_range = a.max_range;
  options.intrinsics.min_range = a.min_range;
  options.method = ParseCastMethod(a.method, "--method");
  options.march_step = a.step;
  options.threads = a.threads;
  if (a.noise == "kinect") options.noise = SensorNoise::Kinect(a.seed);
  else if (a.noise != "none") throw InputError("--noise: '" + a.noise + "' is not one of none, kinect");
  options.Validate("render");
  if (a.pose.empty() == a.poses_file.empty()) throw InputError("render: give exactly one of --pose and --poses");
  const std::vector<Pose> poses = a.pose.empty() ? ReadPoses(a.poses_file) : std::vector<Pose>{ParsePose(a.pose, "--pose")};
  if (poses.size() > 1 && a.out.find("{i}") == std::string::npos)
    throw InputError("--out: '" + a.out + "' needs {i} to hold " + std::to_string(poses.size()) + " frames");
  FormatOf(a);  // a bad --out fails before the world is loaded
  const World world = LoadWorldOrDefault(a.world);
  std::vector<double> ms;
  for (size_t i = 0; i < poses.size(); ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    const ImageF range = RenderRange(world, poses[i], options, i);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    Write(a, FramePath(a.out, i), options.intrinsics, range);
  }
  if (a.time) {
    std::sort(ms.begin(), ms.end());
    std::printf("render: %zu frame(s), median %.3f ms per frame (%s, %dx%d)\n", ms.size(), ms[ms.size() / 2],
                ToString(options.method), options.intrinsics.width, options.intrinsics.height);
  }
  return 0;
}

const VerbRegistration kRender{Verb{
    "render",
    [](CLI::App& sub) -> std::function<int()> {
      auto a = std::make_shared<RenderArgs>();
      sub.add_option("--world", a->world, "World YAML file, or 'default' for the built-in apartment")->required();
      sub.add_option("--pose", a->pose, "Camera pose x,y,z,yaw,pitch,roll (m, degrees; use --pose=... for negatives)");
      sub.add_option("--poses", a->poses_file, "File of poses, one x,y,z,yaw,pitch,roll a line, '#' comments");
      sub.add_option("--size", a->size, "Image size WIDTHxHEIGHT, pixels (default 640x480)");
      sub.add_option("--hfov", a->hfov, "Horizontal field of view, degrees (default 60)");
      sub.add_option("--max-range", a->max_range, "Maximum range, m; farther = 0 (default 20)");
      sub.add_option("--min-range", a->min_range, "Minimum range, m; nearer = 0 (default 0.1)");
      sub.add_option("--method", a->method, "Ray casting: exact | march (default exact)");
      sub.add_option("--step", a->step, "March step, m (default 0.01; --method march only)");
      sub.add_option("--noise", a->noise, "Sensor noise: none | kinect (default none)");
      sub.add_option("--seed", a->seed, "Noise seed (default 0)");
      sub.add_flag("--depth", a->depth, "Write DEPTH (along the optical axis) instead of RANGE");
      sub.add_flag("--preview", a->preview, "Write an 8-bit gray preview PNG (near = light, 0 = black)");
      sub.add_option("--threads", a->threads, "Threads, 0 = all cores (default 0); output is the same for any count");
      sub.add_flag("--time", a->time, "Print the median milliseconds per frame (world loading excluded)");
      sub.add_option("--out", a->out,
                     "Output file: .pfm (float m), .png (16-bit, 5000 per m), .preview.png (8-bit); "
                     "{i} = the pose's two-digit index")->required();
      return [a] { return Run(*a); };
    },
    "Render a range (or depth) image of a world from a pose"}};

}  // namespace
}  // namespace ceilsim::cli
