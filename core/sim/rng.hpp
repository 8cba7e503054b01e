#pragma once
// Seeded random numbers for the simulator. The engine (mt19937_64) is specified by the
// standard; the transforms to uniform, normal and exponential variates are written here, so
// a seed gives the same stream with any standard library.
#include <cstdint>
#include <random>

namespace rimu::sim {

/// One independent stream per model: turning one imperfection on or off does not change the
/// realisation of the others for the same seed.
enum class RngStream : std::uint64_t {
  gyro = 1,
  acc = 2,
  reed_miss = 3,
  reed_bounce = 4,
  reed_spurious = 5,
  vehicle_route = 6,      ///< the driving profile's generated route
  vehicle_road = 7,       ///< road pitch/roll phases and frequencies
  vehicle_vibration = 8,  ///< vibration phases and frequencies
  imperfections = 9,      ///< rimu-sim --randomize: the drawn sensor and installation errors
  vehicle_terrain = 10,   ///< the road's slopes along and across: phases and wavelengths
};

/// SplitMix64 of seed and stream: well-spread engine seeds for nearby user seeds.
std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t stream);

class Rng {
 public:
  Rng(std::uint64_t seed, RngStream stream);
  explicit Rng(std::uint64_t engine_seed);

  double uniform();                 ///< uniform in [0, 1), 53 random bits
  double normal();                  ///< standard normal (Marsaglia's polar method)
  double exponential(double rate);  ///< exponential with mean 1/rate
  bool bernoulli(double p);         ///< true with probability p
  std::uint64_t below(std::uint64_t n);  ///< uniform integer in [0, n), n > 0

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace rimu::sim
