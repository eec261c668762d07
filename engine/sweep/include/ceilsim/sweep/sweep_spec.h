#pragma once
// A sweep spec (docs/sweeps.md): a verb, a base scenario, worlds, seeds and lists of values for
// scenario keys by dotted name, crossed as a grid or paired (zip). ExpandRuns turns it into one
// scenario per run, each validated by ParseScenario before anything runs.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace ceilsim::sweep {

// One axis of the sweep: keys varied together, one row of values (YAML flow text, as written
// in the spec) per point on the axis. A grid key is an axis of one key.
struct SweepAxis {
  std::vector<std::string> keys;
  std::vector<std::vector<std::string>> rows;
};

struct SweepSpec {
  std::string path;                       // the spec file; errors name it
  std::string verb;                       // run | explore | relocalize-bench
  std::string base_path;                  // absolute; empty = the default scenario
  std::string base_yaml;                  // the base scenario's text (empty = the default scenario)
  std::vector<std::string> worlds;        // "default" or absolute paths; empty = the base's world
  std::vector<uint64_t> seeds;            // empty = the base's seed
  std::vector<std::string> args;          // extra arguments for the verb
  std::vector<SweepAxis> axes;            // grid keys first (spec order), then zip groups
  std::vector<std::string> Keys() const;  // every varied key, axis by axis
};

struct SweepRun {
  int index = 0;
  std::string id;  // "0000", "0001", ...: the run's folder under runs/
  std::string world;
  uint64_t seed = 0;
  std::vector<std::pair<std::string, std::string>> values;  // varied key -> YAML flow text
  std::string scenario_yaml;                                // the exact scenario file the run reads
  std::vector<std::string> command;  // verb and arguments, run in the run's folder
};

// Parses a spec; throws InputError naming the file and the key. Relative paths (base, worlds)
// are relative to the spec file's folder.
SweepSpec ParseSweepSpec(const std::string& text, const std::string& path);
SweepSpec LoadSweepSpec(const std::string& path);

// Every run: worlds outermost, then the axes (the first slowest), seeds innermost. Each run's
// scenario is checked with ParseScenario; the first bad one throws InputError naming the run,
// its values and the key ParseScenario refused.
std::vector<SweepRun> ExpandRuns(const SweepSpec& spec);

// Sets `key` (dotted: "localization.scan_information_share") in the YAML mapping `yaml` to
// `value_yaml` and returns the new text. Missing mappings are created; a scalar `noise`
// preset ("kinect") becomes {preset: kinect} so that its stages can be set. Throws InputError
// when a part of the key is not a mapping.
std::string SetDottedKey(const std::string& yaml, const std::string& key,
                         const std::string& value_yaml, const std::string& where);

// A minimal spec for a saved scenario (the UI's "Save as sweep base"): verb run, base
// `scenario_file` (relative to the spec), the seed, and one grid key at its current value.
std::string SweepBaseSpec(const std::string& scenario_file, uint64_t seed, const std::string& key,
                          const std::string& value_yaml);

}  // namespace ceilsim::sweep
