#include "ceilsim/landmarks/landmark_tracker.h"

#include "ceilsim/core/error.h"

namespace ceilsim {

void TrackerOptions::Validate(const std::string& what) const {
  association.Validate(what);
  if (max_misses < 0)
    throw InputError(what + ": tracker max_misses = " + std::to_string(max_misses) +
                     " is invalid (>= 0)");
  if (min_hits < 1)
    throw InputError(what + ": tracker min_hits = " + std::to_string(min_hits) +
                     " is invalid (>= 1)");
}

LandmarkTracker::LandmarkTracker(const TrackerOptions& options) : options_(options) {}

std::vector<int> LandmarkTracker::Update(const std::vector<Landmark>& detections,
                                         const Eigen::Isometry3d& current_from_previous) {
  std::vector<Landmark> previous;
  previous.reserve(tracks_.size());
  for (const Track& t : tracks_) previous.push_back(t.landmark);
  const std::vector<LandmarkMatch> matches =
      AssociateLandmarks(previous, detections, current_from_previous, options_.association);

  std::vector<int> ids(detections.size(), -1);
  std::vector<uint8_t> matched(tracks_.size(), 0);
  last_matches_.clear();
  for (const LandmarkMatch& m : matches) {
    Track& t = tracks_[size_t(m.source_index)];
    ids[size_t(m.target_index)] = t.id;
    matched[size_t(m.source_index)] = 1;
    LandmarkMatch out = m;
    out.source_index = t.id;
    last_matches_.push_back(out);
    t.landmark = detections[size_t(m.target_index)];
    ++t.hits;
    t.misses = 0;
  }
  std::vector<Track> kept;
  kept.reserve(tracks_.size() + detections.size());
  for (size_t k = 0; k < tracks_.size(); ++k) {
    Track t = tracks_[k];
    if (!matched[k]) {
      // Carry the unseen track into the current frame by the prediction.
      t.landmark.point = current_from_previous * t.landmark.point;
      for (auto& d : t.landmark.descriptor) d = current_from_previous.linear() * d;
      t.landmark.direction = current_from_previous.linear() * t.landmark.direction;
      if (++t.misses > options_.max_misses) continue;
    }
    kept.push_back(t);
  }
  for (size_t j = 0; j < detections.size(); ++j) {
    if (ids[j] >= 0) continue;
    Track t;
    t.id = next_id_++;
    t.landmark = detections[j];
    ids[j] = t.id;
    kept.push_back(t);
  }
  tracks_ = std::move(kept);
  return ids;
}

}  // namespace ceilsim
