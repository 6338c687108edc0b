#include "quicksand/dem/size_sampler.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace quicksand::dem {

SizeSampler::SizeSampler(const scene::SizeDistribution& distribution) : sieves_(distribution.sieve_diameters) {
  const auto& fractions = distribution.mass_fractions;
  if (sieves_.size() != fractions.size() + 1 || fractions.empty())
    throw std::invalid_argument("size distribution: one more sieve diameter than mass fractions needed");
  double total = 0.0;
  for (std::size_t i = 0; i < fractions.size(); ++i) {
    const double low = sieves_[i], high = sieves_[i + 1];
    if (!(low > 0.0 && high >= low)) throw std::invalid_argument("size distribution: sieve diameters must be positive and ascending");
    if (!(fractions[i] >= 0.0)) throw std::invalid_argument("size distribution: negative mass fraction");
    // Mean of d^3 for d uniform on [low, high]: (high^4 - low^4) / (4 (high - low)), or low^3.
    const double mean_cube = high > low ? (std::pow(high, 4) - std::pow(low, 4)) / (4.0 * (high - low)) : low * low * low;
    // Spheres per unit mass in the class go as 1/mean(d^3).
    number_fractions_.push_back(fractions[i] / mean_cube);
    mean_cubes_.push_back(mean_cube);
    total += fractions[i];
  }
  if (std::abs(total - 1.0) > 1e-6)
    throw std::invalid_argument("size distribution: mass fractions sum to " + std::to_string(total) + ", not 1");
  double numbers = 0.0;
  for (double n : number_fractions_) numbers += n;
  double running = 0.0;
  for (double& n : number_fractions_) {
    n /= numbers;
    running += n;
    cumulative_.push_back(running);
  }
  cumulative_.back() = 1.0;
}

double SizeSampler::mean_volume() const {
  double mean_cube = 0.0;
  for (std::size_t i = 0; i < number_fractions_.size(); ++i) mean_cube += number_fractions_[i] * mean_cubes_[i];
  return M_PI / 6.0 * mean_cube;
}

SizeSampler SizeSampler::single(double diameter) { return SizeSampler(scene::SizeDistribution{{diameter, diameter}, {1.0}}); }

double SizeSampler::draw_diameter(Random& random) const {
  const double pick = random.uniform();
  std::size_t k = 0;
  while (k + 1 < cumulative_.size() && pick >= cumulative_[k]) ++k;
  return random.uniform(sieves_[k], sieves_[k + 1]);
}

}  // namespace quicksand::dem
