#include "quicksand/dem/size_sampler.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace quicksand::dem {

SizeSampler::SizeSampler(const scene::SizeDistribution& distribution, const GrainShape& shape, double clusters_from)
    : sieves_(distribution.sieve_diameters), shape_(shape), clusters_from_(clusters_from) {
  if (clusters_from > 0.0 && !shape.is_disc()) throw std::invalid_argument("size distribution: clusters are of discs");
  const auto& fractions = distribution.mass_fractions;
  if (sieves_.size() != fractions.size() + 1 || fractions.empty())
    throw std::invalid_argument("size distribution: one more sieve diameter than mass fractions needed");
  double total = 0.0;
  for (std::size_t i = 0; i < fractions.size(); ++i) {
    const double low = sieves_[i], high = sieves_[i + 1];
    if (!(low > 0.0 && high >= low)) throw std::invalid_argument("size distribution: sieve diameters must be positive and ascending");
    if (!(fractions[i] >= 0.0)) throw std::invalid_argument("size distribution: negative mass fraction");
    // Mean of d^p for d uniform on [low, high]: (high^(p+1) - low^(p+1)) / ((p + 1) (high - low)), or low^p.
    const double p = shape.size_power();
    double mean_power = high > low ? (std::pow(high, p + 1) - std::pow(low, p + 1)) / ((p + 1) * (high - low)) : std::pow(low, p);
    // A class is all clusters or none (the scene sets clusters_from on a sieve); its grains weigh
    // 7/9 of their discs.
    if (clusters_from_ > low * (1.0 + 1e-12) && clusters_from_ < high * (1.0 - 1e-12))
      throw std::invalid_argument("size distribution: clusters_from falls inside the class " + std::to_string(low) + " - " + std::to_string(high) + " m");
    if (is_cluster(low)) mean_power *= cluster_area_fraction;
    // Grains per unit mass in the class go as 1/mean(d^p).
    number_fractions_.push_back(fractions[i] / mean_power);
    mean_powers_.push_back(mean_power);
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
  double mean_power = 0.0;
  for (std::size_t i = 0; i < number_fractions_.size(); ++i) mean_power += number_fractions_[i] * mean_powers_[i];
  // A grain's volume is the unit diameter's times d^p.
  return shape_.volume(0.5) * mean_power;
}

double SizeSampler::solid_volume(double diameter) const {
  return shape_.volume(0.5 * diameter) * (is_cluster(diameter) ? cluster_area_fraction : 1.0);
}

// Over the classes that hold grains: an empty class's sieves bound no particle.
double SizeSampler::smallest_particle_diameter() const {
  double smallest = sieves_.back();
  for (std::size_t i = 0; i + 1 < sieves_.size(); ++i)
    if (number_fractions_[i] > 0.0) smallest = std::min(smallest, is_cluster(sieves_[i]) ? sieves_[i] / 3.0 : sieves_[i]);
  return smallest;
}

double SizeSampler::largest_particle_diameter() const {
  double largest = 0.0;
  for (std::size_t i = 0; i + 1 < sieves_.size(); ++i)
    if (number_fractions_[i] > 0.0) largest = std::max(largest, is_cluster(sieves_[i]) ? sieves_[i + 1] / 3.0 : sieves_[i + 1]);
  return largest;
}

double SizeSampler::cluster_number_fraction() const {
  double clusters = 0.0;
  for (std::size_t i = 0; i < number_fractions_.size(); ++i)
    if (is_cluster(sieves_[i])) clusters += number_fractions_[i];
  return clusters;
}

SizeSampler SizeSampler::single(double diameter, const GrainShape& shape, double clusters_from) {
  return SizeSampler(scene::SizeDistribution{{diameter, diameter}, {1.0}}, shape, clusters_from);
}

double SizeSampler::draw_diameter(Random& random) const {
  const double pick = random.uniform();
  std::size_t k = 0;
  while (k + 1 < cumulative_.size() && pick >= cumulative_[k]) ++k;
  return random.uniform(sieves_[k], sieves_[k + 1]);
}

}  // namespace quicksand::dem
