// ceilsim eval: trajectory scores (ATE, RPE) of an estimate against the truth, both TUM files,
// as the TUM RGB-D benchmark and evo compute them (docs/evaluation.md).
#ifdef CEILSIM_HAS_EVAL
#include <cstdio>
#include <string>

#include "ceilsim/core/error.h"
#include "ceilsim/core/io.h"
#include "ceilsim/eval/trajectory_error.h"
#include "cli/json.h"
#include "cli/verb.h"

namespace ceilsim::cli {
namespace {

struct EvalArgs {
  std::string truth, est, align = "se3";
  double delta = 1.0, max_diff = 0.02, offset = 0.0;
  bool all_pairs = false, json = false;
};

JsonObject StatsJson(const eval::ErrorStats& s) {
  JsonObject o;
  o.Add("rmse", s.rmse)
      .Add("mean", s.mean)
      .Add("median", s.median)
      .Add("max", s.max)
      .Add("min", s.min)
      .Add("std", s.std)
      .Add("count", s.count);
  return o;
}

// A trajectory shorter than delta still has an ATE: RPE failing is reported, not fatal.
eval::RpeResult TryRpe(const std::vector<StampedPose>& truth, const std::vector<StampedPose>& est,
                       const eval::RpeOptions& o, std::string* note) {
  try {
    return eval::ComputeRpe(truth, est, o);
  } catch (const InputError& e) {
    *note = e.what();
    return {};
  }
}

int Run(const EvalArgs& a) {
  const eval::Alignment align = eval::ParseAlignment(a.align, "--align");
  if (!(a.delta > 0.0)) throw InputError("--delta: " + std::to_string(a.delta) + " is not > 0 m");
  if (!(a.max_diff > 0.0)) throw InputError("--max-diff: " + std::to_string(a.max_diff) + " is not > 0 s");
  const auto truth = ReadTum(a.truth);
  const auto est = ReadTum(a.est);
  eval::AssociationOptions assoc;
  assoc.max_difference = a.max_diff;
  assoc.offset = a.offset;
  const eval::AteResult ate = eval::ComputeAte(truth, est, align, assoc);
  eval::RpeOptions ro;
  ro.delta = a.delta;
  ro.all_pairs = a.all_pairs;
  ro.align = align;
  ro.association = assoc;
  std::string rpe_note;
  const eval::RpeResult rpe = TryRpe(truth, est, ro, &rpe_note);
  const bool have_rpe = rpe_note.empty();
  if (a.json) {
    JsonObject o;
    o.Add("truth", a.truth)
        .Add("estimate", a.est)
        .Add("align", eval::AlignmentName(align))
        .Add("associated", ate.associated)
        .Add("truth_poses", truth.size())
        .Add("estimate_poses", est.size())
        .Add("scale", ate.scale)
        .Add("ate", JsonObject().Add("translation_m", StatsJson(ate.translation)));
    if (have_rpe)
      o.Add("rpe", JsonObject()
                       .Add("delta_m", a.delta)
                       .Add("pairs", rpe.pairs)
                       .Add("translation_per_metre", rpe.translation_per_metre)
                       .Add("rotation_deg_per_metre", rpe.rotation_per_metre)
                       .Add("translation_m", StatsJson(rpe.translation))
                       .Add("rotation_deg", StatsJson(rpe.rotation)));
    std::printf("%s\n", o.Dump().c_str());
    return 0;
  }
  std::printf("associated poses: %zu (truth %zu, estimate %zu, max difference %.3f s)\n", ate.associated,
              truth.size(), est.size(), a.max_diff);
  std::printf("alignment: %s (scale %.6f)\n", eval::AlignmentName(align), ate.scale);
  const auto& t = ate.translation;
  std::printf("ATE [m]: rmse %.6f  mean %.6f  median %.6f  max %.6f  (min %.6f, std %.6f)\n", t.rmse, t.mean,
              t.median, t.max, t.min, t.std);
  if (have_rpe) {
    std::printf("RPE over %.3f m (%zu pairs%s):\n", a.delta, rpe.pairs, a.all_pairs ? ", all pairs" : "");
    std::printf("  translation [m]:   rmse %.6f  mean %.6f  median %.6f  max %.6f\n", rpe.translation.rmse,
                rpe.translation.mean, rpe.translation.median, rpe.translation.max);
    std::printf("  rotation [deg]:    rmse %.6f  mean %.6f  median %.6f  max %.6f\n", rpe.rotation.rmse,
                rpe.rotation.mean, rpe.rotation.median, rpe.rotation.max);
    std::printf("  drift: %.6f m/m (%.3f %%), %.6f deg/m\n", rpe.translation_per_metre,
                100.0 * rpe.translation_per_metre, rpe.rotation_per_metre);
  } else {
    std::printf("RPE: not computed (%s)\n", rpe_note.c_str());
  }
  return 0;
}

const VerbRegistration kEval{Verb{
    "eval",
    [](CLI::App& sub) -> std::function<int()> {
      auto a = std::make_shared<EvalArgs>();
      sub.add_option("--truth", a->truth, "Ground-truth TUM trajectory")->required();
      sub.add_option("--est", a->est, "Estimated TUM trajectory")->required();
      sub.add_option("--align", a->align, "Alignment of the estimate: se3, sim3 or none")->capture_default_str();
      sub.add_option("--delta", a->delta, "RPE segment length, metres travelled")->capture_default_str();
      sub.add_option("--max-diff", a->max_diff, "Association window, seconds")->capture_default_str();
      sub.add_option("--offset", a->offset, "Seconds added to the estimate's timestamps")->capture_default_str();
      sub.add_flag("--all-pairs", a->all_pairs, "RPE over all pairs (evo --all_pairs)");
      sub.add_flag("--json", a->json, "Print JSON");
      return [a] { return Run(*a); };
    },
    "Score an estimated trajectory against the truth (ATE, RPE; TUM files)"}};

}  // namespace
}  // namespace ceilsim::cli
#endif
