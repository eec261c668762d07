#include "ceilsim/eval/landmark_score.h"

namespace ceilsim::eval {

LandmarkScore MatchLandmarks(const std::vector<Eigen::Vector3d>& detected,
                             const std::vector<VisibleCorner>& visible, double tolerance) {
  LandmarkScore s;
  s.visible = visible.size();
  std::vector<char> matched(visible.size(), 0);
  for (const Eigen::Vector3d& p : detected) {
    bool hit = false;
    for (size_t c = 0; c < visible.size(); ++c)
      if (DistanceToCorner(visible[c].corner, p) <= tolerance) {
        hit = true;
        matched[c] = 1;
      }
    ++(hit ? s.true_positives : s.false_positives);
  }
  for (char m : matched) s.matched_corners += size_t(m);
  s.false_negatives = s.visible - s.matched_corners;
  if (!detected.empty()) s.precision = double(s.true_positives) / double(detected.size());
  if (s.visible > 0) s.recall = double(s.matched_corners) / double(s.visible);
  return s;
}

}  // namespace ceilsim::eval
