#pragma once
// A small track manager: gives landmarks stable ids across frames.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "ceilsim/landmarks/landmark.h"
#include "ceilsim/landmarks/landmark_association.h"

namespace ceilsim {

struct TrackerOptions {
  AssociationOptions association;
  int max_misses = 2;  // a track unseen for more frames than this is dropped
  int min_hits = 2;    // a track is confirmed once seen this many times
  void Validate(const std::string& what) const;
};

struct Track {
  int id = 0;
  Landmark landmark;  // latest estimate, in the CURRENT body frame
  int hits = 1;       // frames it was detected in
  int misses = 0;     // consecutive frames it was not detected in
  bool Confirmed(const TrackerOptions& o) const { return hits >= o.min_hits; }
};

class LandmarkTracker {
 public:
  explicit LandmarkTracker(const TrackerOptions& options = {});

  // Moves every track by the predicted motion, associates the detections, updates matched
  // tracks, starts new ones and drops stale ones. Returns the track id of each detection.
  std::vector<int> Update(const std::vector<Landmark>& detections,
                          const Eigen::Isometry3d& current_from_previous);

  const std::vector<Track>& Tracks() const { return tracks_; }
  // Matches of the last Update: source = the track's point in the PREVIOUS frame (propagated by
  // the predictions while it was missed), target = the detection; source_index = track id.
  // EstimatePoseFromLandmarks(LastMatches()) corrects the predicted motion.
  const std::vector<LandmarkMatch>& LastMatches() const { return last_matches_; }

 private:
  TrackerOptions options_;
  std::vector<Track> tracks_;
  std::vector<LandmarkMatch> last_matches_;
  int next_id_ = 0;
};

}  // namespace ceilsim
