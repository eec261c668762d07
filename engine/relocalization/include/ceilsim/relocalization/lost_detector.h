#pragma once
// Detects that the robot is lost: its scan-to-map registration collapses (fitness falls or the
// inlier residual grows) for several frames in a row. One bad frame (a door opening, a person)
// is not enough; `frames` consecutive bad ones are. The Relocalizer adds a second signal, the
// collapse of its particles' measurement likelihood (w_fast / w_slow, augmented MCL).
#include <string>

namespace ceilsim::relocalization {

struct LostDetectorOptions {
  double min_fitness = 0.3;  // share of scan points with a map partner within the ICP radius
  double max_rmse = 0.08;    // metres, inlier RMSE
  int frames = 3;            // consecutive bad registrations that mean "lost"
  // Throws InputError naming the field.
  void Validate() const;
};

struct LostVerdict {
  bool bad_frame = false;  // this registration looks collapsed
  bool lost = false;       // `frames` bad ones in a row
  int streak = 0;          // consecutive bad frames so far
  std::string reason;      // why this frame is bad ("fitness 0.12 < 0.30"), empty otherwise
};

// One registration result judged on its own.
LostVerdict JudgeRegistration(double fitness, double rmse, const LostDetectorOptions& options);

class LostDetector {
 public:
  explicit LostDetector(const LostDetectorOptions& options = {});
  // Feed every frame's registration (attempted = a registration was run; frames without one,
  // e.g. with too few points, leave the streak unchanged).
  LostVerdict Update(bool attempted, double fitness, double rmse);
  void Reset() { streak_ = 0; }
  int streak() const { return streak_; }

 private:
  LostDetectorOptions options_;
  int streak_ = 0;
};

}  // namespace ceilsim::relocalization
