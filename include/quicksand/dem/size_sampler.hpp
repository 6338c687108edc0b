#pragma once
// Sphere diameters drawn from a sieve curve (scene::SizeDistribution): class i holds
// mass_fractions[i] of the solid's mass, with diameters uniform between its two sieves. The RNG
// is seeded, and its uniform numbers are built from the raw 64-bit engine output (not
// std::uniform_real_distribution, whose algorithm differs between standard libraries), so a
// seed gives the same packing everywhere.
#include <cstdint>
#include <random>
#include <vector>

#include "quicksand/scene/scene.hpp"

namespace quicksand::dem {

class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  // Uniform in [0, 1): the top 53 bits of one draw.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double low, double high) { return low + (high - low) * uniform(); }

 private:
  std::mt19937_64 engine_;
};

class SizeSampler {
 public:
  // Throws std::invalid_argument for sieves that do not ascend or fractions that do not sum to 1.
  explicit SizeSampler(const scene::SizeDistribution& distribution);
  // One sphere of a single size (no distribution).
  static SizeSampler single(double diameter);

  double draw_diameter(Random& random) const;
  double smallest_diameter() const { return sieves_.front(); }
  double largest_diameter() const { return sieves_.back(); }
  // Number fraction of class i: the mass fraction over the class's mean sphere volume, normalised.
  const std::vector<double>& number_fractions() const { return number_fractions_; }
  // The mean volume of a drawn sphere [m3]: pi/6 times the number-weighted mean of d^3.
  double mean_volume() const;

 private:
  std::vector<double> sieves_;
  std::vector<double> number_fractions_;
  std::vector<double> mean_cubes_;  // per class: the mean of d^3 [m3]
  std::vector<double> cumulative_;
};

}  // namespace quicksand::dem
