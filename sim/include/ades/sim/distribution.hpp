#pragma once
/// Scenario distributions: a strict YAML file whose scenario values are fixed or drawn from
/// samplers ({uniform: [a, b]}, {int_uniform: [a, b]}, {normal: [mu, sigma], clip: [a, b]},
/// {choice: [...], weights: [...]}), plus a road generator and named seed splits. Sampling a
/// seed writes one concrete scenario file (and its generated network) that loadScenario()
/// reads. The format is documented in docs/distributions.md.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ades/sim/scenario.hpp"

namespace ades::sim {

/// A named set of sample seeds, e.g. dev = 0..49 and test = 1000..1049.
struct SplitSpec {
  std::string name;                  ///< [a-z0-9_]+
  std::vector<std::uint32_t> seeds;  ///< distinct, in file order
  int line = 0;                      ///< position of the split in the distribution file
  int column = 0;
};

struct DistributionData;  // the parsed template, private to distribution.cpp

/// A loaded and validated distribution. Cheap to copy (the template is shared).
struct Distribution {
  std::string name;         ///< [A-Za-z0-9_-]+, prefix of the sampled scenarios' names
  std::string source_file;  ///< absolute path of the YAML file
  std::vector<SplitSpec> splits;
  int splits_line = 0;  ///< position of the `splits` key, for errors about a split's name
  int splits_column = 0;
  std::shared_ptr<const DistributionData> data;
};

/// One written sample.
struct SampledScenario {
  std::uint32_t sample_seed = 0;  ///< the seed it was drawn with
  std::string name;               ///< "<distribution>_<seed>", also its scenario `name`
  std::string path;               ///< absolute path of the written scenario file
};

/// How sampleScenarios() checks what it writes.
struct SampleOptions {
  /// Build each sample's network with netconvert (into a scratch folder) so that a road the
  /// tool rejects fails here, naming its seed, rather than at `ades run`. Off: only the
  /// scenario loader checks the files.
  bool build_networks = true;
  /// Called after each seed with (seeds done, seeds in all); empty: silent.
  std::function<void(std::size_t, std::size_t)> progress;
};

/// Parses and validates a distribution file: every sampler's form and ranges, the road
/// generator's keys, the splits. Throws ScenarioError ("file:line:column: field: what").
Distribution loadDistribution(const std::string& path);

/// The split of that name; throws ScenarioError at the `splits` key naming the splits there are.
const SplitSpec& findSplit(const Distribution& d, const std::string& split);

/// Draws one scenario per seed and writes it to out_dir as "<name>.yaml", its generated network
/// beside it in "networks/". Each file is loaded back with loadScenario() before the next seed
/// is drawn. The same distribution and seed always give the same bytes. Files appear only when
/// every seed succeeded (they are written to a temporary folder inside out_dir's parent and
/// moved in at the end); on failure nothing is left and a ScenarioError names the seed and, for
/// a drawn value the scenario rejects, the distribution's line of that value.
std::vector<SampledScenario> sampleScenarios(const Distribution& d,
                                             const std::vector<std::uint32_t>& seeds,
                                             const std::string& out_dir,
                                             const SampleOptions& opt = {});

/// loadDistribution(path), then sampleScenarios() of the split's seeds.
std::vector<SampledScenario> sampleSplit(const std::string& path, const std::string& split,
                                         const std::string& out_dir, const SampleOptions& opt = {});

}  // namespace ades::sim
