// Taking the tangential springs out of an engine by sphere id, and putting them back into another.
#include <unordered_map>

#include "quicksand/dem/engine.hpp"

namespace quicksand::dem {

ContactHistory DemEngine::contact_history() const {
  ContactHistory history;
  const std::vector<std::int64_t>& id = particles_.id;
  const auto& springs = list_.springs();
  for (std::size_t k = 0; k < list_.pair_count(); ++k)
    if (!springs[k].isZero(0.0)) history.pairs.push_back({id[list_.first()[k]], id[list_.second()[k]], springs[k]});
  const std::size_t walls = walls_.size();
  for (std::size_t i = 0; i < particles_.size(); ++i)
    for (std::size_t w = 0; w < walls; ++w)
      if (!wall_springs_[i * walls + w].isZero(0.0)) history.walls.push_back({id[i], static_cast<int>(w), wall_springs_[i * walls + w]});
  return history;
}

void DemEngine::set_springs(const ContactHistory& history) {
  std::unordered_map<std::int64_t, std::uint32_t> index_of_id;
  index_of_id.reserve(particles_.size());
  for (std::size_t i = 0; i < particles_.size(); ++i) index_of_id.emplace(particles_.id[i], static_cast<std::uint32_t>(i));
  // The listed pair (i, j) by its (i, j) indices; a saved pair may come the other way round,
  // and its spring then acts on the other sphere: -xi.
  auto key = [](std::uint32_t i, std::uint32_t j) { return (static_cast<std::uint64_t>(i) << 32) | j; };
  std::unordered_map<std::uint64_t, std::size_t> pair_of;
  pair_of.reserve(list_.pair_count());
  for (std::size_t k = 0; k < list_.pair_count(); ++k) pair_of.emplace(key(list_.first()[k], list_.second()[k]), k);
  auto& springs = list_.springs();
  for (const ContactHistory::PairSpring& saved : history.pairs) {
    const auto a = index_of_id.find(saved.first), b = index_of_id.find(saved.second);
    if (a == index_of_id.end() || b == index_of_id.end()) continue;
    if (const auto k = pair_of.find(key(a->second, b->second)); k != pair_of.end())
      springs[k->second] = saved.spring;
    else if (const auto r = pair_of.find(key(b->second, a->second)); r != pair_of.end())
      springs[r->second] = -saved.spring;
  }
  const std::size_t walls = walls_.size();
  for (const ContactHistory::WallSpring& saved : history.walls) {
    const auto a = index_of_id.find(saved.sphere);
    if (a == index_of_id.end() || saved.wall < 0 || static_cast<std::size_t>(saved.wall) >= walls) continue;
    wall_springs_[a->second * walls + static_cast<std::size_t>(saved.wall)] = saved.spring;
  }
}

void DemEngine::restore_contact_history(const ContactHistory& history) {
  set_springs(history);
  measure_next_ = true;  // the forces with the springs restored, measured as at construction
  evaluate_forces(0.0);
  // The springs' stored energy is the run's from here: its budget begins again.
  if (settings_.energy_budget) begin_budget();
}

}  // namespace quicksand::dem
