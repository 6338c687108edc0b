#pragma once
// Grain diameters drawn from a sieve curve (scene::SizeDistribution): class i holds
// mass_fractions[i] of the solid's mass, with diameters uniform between its two sieves (a class's
// count per unit mass goes as 1/mean(d^3) for spheres, 1/mean(d^2) for discs, 9/7 of that for
// clusters of discs). The RNG
// is seeded, and its uniform numbers are built from the raw 64-bit engine output (not
// std::uniform_real_distribution, whose algorithm differs between standard libraries), so a
// seed gives the same packing everywhere.
#include <cstdint>
#include <random>
#include <vector>

#include "quicksand/dem/clusters.hpp"
#include "quicksand/dem/grain_shape.hpp"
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
  // Grains of clusters_from or larger (a sieve diameter; 0 for none) are clusters of seven discs
  // (quicksand/dem/clusters.hpp) and weigh cluster_area_fraction of a disc of their diameter.
  explicit SizeSampler(const scene::SizeDistribution& distribution, const GrainShape& shape = {}, double clusters_from = 0.0);
  // One grain of a single size (no distribution).
  static SizeSampler single(double diameter, const GrainShape& shape = {}, double clusters_from = 0.0);

  double draw_diameter(Random& random) const;
  double smallest_diameter() const { return sieves_.front(); }
  double largest_diameter() const { return sieves_.back(); }
  // The extremes of the particles the grains are made of, over the classes that hold any: a
  // cluster's members are a third of it.
  double smallest_particle_diameter() const;
  double largest_particle_diameter() const;
  // Number fraction of class i: the mass fraction over the class's mean grain volume, normalised.
  const std::vector<double>& number_fractions() const { return number_fractions_; }
  // The mean solid volume of a drawn grain [m3]: pi/6 times the number-weighted mean of d^3, or
  // for discs pi T/4 times that of d^2 (a cluster's 7/9 of its disc's).
  double mean_volume() const;
  // The solid volume of a grain of diameter d: its shape's, or its cluster's members' [m3].
  double solid_volume(double diameter) const;
  bool is_cluster(double diameter) const { return clusters_from_ > 0.0 && diameter >= clusters_from_ * (1.0 - 1e-12); }
  // The fraction of drawn grains that are clusters.
  double cluster_number_fraction() const;
  double clusters_from() const { return clusters_from_; }
  const GrainShape& shape() const { return shape_; }

 private:
  std::vector<double> sieves_;
  GrainShape shape_;
  double clusters_from_ = 0.0;
  std::vector<double> number_fractions_;
  std::vector<double> mean_powers_;  // per class: the mean of d^3 [m3] (discs: of d^2 [m2])
  std::vector<double> cumulative_;
};

}  // namespace quicksand::dem
