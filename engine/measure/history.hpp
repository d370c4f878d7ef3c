#pragma once
// Histories: named time series sampled during cycling, as PFC's `history` command keeps.
// A history samples one number after every step whose number is a multiple of `every`,
// either from a built-in probe (a text spec, parsed once) or from a custom function.
//
// Built-in probe specs (words separated by spaces):
//   time | step | dt
//   kinetic_energy | strain_energy                        (computed from the model)
//   body_work | boundary_work | local_damping | slip | dashpot | bond_break
//                                                         (Model::energy(); zero unless
//                                                          energy_tracking is on)
//   mean_ratio | max_ratio                                (Model::unbalanced_ratios())
//   contacts | balls                                      (counts)
//   cracks | cracks_tension | cracks_shear                (crack records: all, or of a mode)
//   ball <id> <pos|vel|spin|force|disp> <x|y|z|mag>       (force: contact force)
//   wall <id|name|'name'> <pos|vel|force|moment|disp> <x|y|z|mag>   (pos: the pivot)
// Balls and walls are looked up by id at each sample (a wall given by name is resolved
// to its id when the history is added or restored); a deleted ball or wall makes
// sampling throw a talus::Error naming the history.
//
// Histories are saved in checkpoints with their data. A custom history comes back with
// an empty sampler (it is skipped until add_custom re-attaches one).
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace talus {

class Model;

struct History {
  std::string name;
  std::string probe;            // built-in probe spec, or "" for a custom sampler
  std::uint64_t every = 1;      // sampled after each step whose number is a multiple of every
  std::vector<std::uint64_t> steps;
  std::vector<double> times, values;
  std::function<double(const Model&)> sampler;  // empty after restore for custom histories
};

// Checks the syntax of a built-in probe spec (no model needed: ids are not looked up).
// Throws talus::Error naming the spec, with close matches for misspelt words.
void check_probe(std::string_view probe);

class Histories {
 public:
  // Adds a history of a built-in probe; the spec is parsed and checked now (errors are talus::Error
  // naming the spec, with close matches for misspelt words via talus::throw_unknown/close_matches).
  // The returned reference is valid until histories are next added or removed.
  History& add(const Model& m, std::string name, std::string probe, std::uint64_t every);
  // Adds (or, if `name` exists with probe "", re-attaches the sampler of) a custom history.
  // Re-attaching keeps the recorded data and sets `every` to the given value.
  History& add_custom(std::string name, std::function<double(const Model&)> f, std::uint64_t every);
  void sample(const Model& m);           // called by Model at the end of every step
  const History& get(std::string_view name) const;  // unknown name: error with close matches
  History* find(std::string_view name);
  const History* find(std::string_view name) const;
  void remove(std::string_view name);    // unknown name: error with close matches
  void clear();
  const std::vector<History>& all() const;
  std::vector<History>& all();
  bool empty() const { return list_.empty(); }
  std::size_t size() const { return list_.size(); }
  // CSV: header `step,time,<name1>,<name2>,...`; one row per step at which any listed history
  // was sampled (sorted), empty cell where a history has no sample at that step; numbers with
  // 17 significant digits (%.17g). Written atomically (temp file then rename, use atomic_file.hpp).
  // `names` empty = all histories. Names holding a comma, a quote or a line break are quoted.
  void write_csv(const std::string& path, const std::vector<std::string>& names = {}) const;

  // For checkpoints: replaces every history with `saved` (name, probe, every and data
  // set; samplers ignored). Built-in probes get their sampler rebuilt from the spec,
  // without requiring their ball or wall to exist; custom ones get an empty sampler.
  // Checks names, `every`, the probe syntax and the data lengths first; on an error
  // nothing is changed.
  void restore(const Model& m, std::vector<History> saved);

 private:
  std::vector<History> list_;
  std::vector<std::size_t> sampled_;  // sample(): histories given a sample this step
};

}  // namespace talus
