#ifndef KENNING_BENCH_CLUSTERED_ENVIRONMENTS_H_
#define KENNING_BENCH_CLUSTERED_ENVIRONMENTS_H_

// Reference environments shaped like embeddings for the benchmarks: each a
// cluster of Gaussian noise around a centre with non-negative coordinates.

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "reasoning/visual_space.h"
#include "search/types.h"

namespace kenning::bench {

//! `centre` plus independent Gaussian noise of sd `spread` per dimension.
inline search::Vector Around(const search::Vector& centre, std::mt19937& rng, float spread) {
  std::normal_distribution<float> noise(0, spread);
  search::Vector v = centre;
  for (int j = 0; j < v.size(); ++j) v[j] += noise(rng);
  return v;
}

//! `environments` clusters "env0", "env1", ... of `per_environment` images of
//! `dim` dimensions, spread `spread`; their centres (from `normal`, the
//! caller's, so its stream goes on where the caller expects) into `centres`.
inline std::vector<reasoning::EnvironmentImages> ClusteredEnvironments(
    int environments, int per_environment, int dim, float spread, std::mt19937& rng,
    std::normal_distribution<float>& normal, std::vector<search::Vector>* centres) {
  std::vector<reasoning::EnvironmentImages> envs;
  for (int e = 0; e < environments; ++e) {
    search::Vector c(dim);
    for (int j = 0; j < dim; ++j) c[j] = std::abs(normal(rng));
    centres->push_back(c);
    reasoning::EnvironmentImages env;
    env.name = "env" + std::to_string(e);
    env.embeddings.resize(per_environment, dim);
    for (int i = 0; i < per_environment; ++i) env.embeddings.row(i) = Around(c, rng, spread);
    envs.push_back(std::move(env));
  }
  return envs;
}

}  // namespace kenning::bench

#endif  // KENNING_BENCH_CLUSTERED_ENVIRONMENTS_H_
