#ifndef KENNING_TESTS_SERVER_AXIS_REFERENCES_H_
#define KENNING_TESTS_SERVER_AXIS_REFERENCES_H_

#include <cstdint>
#include <filesystem>
#include <random>
#include <vector>

namespace kenning::testing {

//! Three reference environments ("forest", "room", "woods"), four images
//! each, tight clusters (noise 0.02 a dimension, from `seed`) around the
//! first three axes of a `dim`-space, imported with the built kenning as a
//! GIST reference file DIR/refs.knref. A frame in a random direction is far
//! from all of them and from every other such frame, so it is unknown and
//! raises a prompt of its own. Returns the file, or an empty path after
//! failing the test (the import's output in the message).
std::filesystem::path WriteAxisReferences(const std::filesystem::path& dir, int dim, uint32_t seed);

//! A `dim`-vector of independent standard normal numbers.
std::vector<float> RandomDirection(std::mt19937& random, int dim);

}  // namespace kenning::testing

#endif  // KENNING_TESTS_SERVER_AXIS_REFERENCES_H_
