#pragma once
// One CFD-DEM run's coupled state: the DEM engine and the fluid it moves through
// (docs/design.md section 4). A coupled step is
//   the particles at t_n deposited into the cells (fraction, drag coefficient, mean velocity);
//   the fluid advanced by dt_fluid with that solid phase, the drag implicit;
//   then dt_fluid / dt_dem DEM steps with the fluid held, each particle's drag K_i (u_f - v_i)
//   taken at its velocity of every DEM step, K_i once per fluid step (a drag force held over the
//   fluid's step would be unstable for fine grains; one that follows the DEM's steps is not).
#include "quicksand/coupling/particle_fluid.hpp"
#include "quicksand/coupling/structure_loads.hpp"
#include "quicksand/dem/engine.hpp"
#include "quicksand/dem/structure.hpp"

namespace quicksand::coupling {

class CfdDem {
 public:
  // `history`: the particles' contact springs (a saved packing's); `clumps`: spheres joined into
  // rigid bodies (dem::DemEngine's constructor).
  CfdDem(MPI_Comm comm, const scene::Scene& scene, dem::DemSettings settings, dem::Particles particles,
         const dem::ContactHistory& history = {}, std::vector<dem::Clump> clumps = {});
  // The engine's external force refers to this object: it stays where it was made.
  CfdDem(const CfdDem&) = delete;
  CfdDem& operator=(const CfdDem&) = delete;

  // One fluid step of `dem_steps` DEM steps (dt_fluid = dem_steps * the DEM's step). A fluid step
  // that does not converge is reported and nothing moves. After the DEM steps, the spheres whose
  // centre has left the box along a non-periodic axis (through an opening of dem_settings) are
  // taken out.
  // With `measure`, the last DEM step's forces are measured too (DemEngine::measure_next_forces).
  FluidStepReport advance(long dem_steps, bool measure = false);

  // Checkpoint and restart. save() records the spheres (every array, in the engine's order after
  // DemEngine::prepare_checkpoint), their contact springs, the engine's time, counters and walls,
  // and the spheres taken out; the fluid's state goes in checkpoint_vectors(). A restart makes
  // the run with saved_particles() (and no contact history and no clumps: resume() sets the
  // springs and the clumps as saved), fills checkpoint_vectors() from the file, and calls
  // resume(): the run then goes on as the saved one does, step for step.
  //
  // The clumps, when there are any, are saved whole (dem::DemEngine::Resume::clumps), with C
  // clumps of M members in all, members listed clump after clump:
  //   dem.clump_member_count  C    members of each clump
  //   dem.clump_members       M    their sphere indices, in the saved order of the spheres
  //   dem.clump_body_offsets  3M   x_i - x_c in the body frame [m]
  //   dem.clump_offsets       3M   x_i - x_c in the space frame [m]
  //   dem.clump_images        3M   each member's periodic image at the last list build [m]
  //   dem.clump_mass, dem.clump_member_mass                 C    M, and the members' sum [kg]
  //   dem.clump_principal_moments                           3C   I_1, I_2, I_3 [kg m2]
  //   dem.clump_orientation                                 4C   the unit quaternion w, x, y, z
  //   dem.clump_position, dem.clump_velocity                3C   x_c [m], v_c [m/s]
  //   dem.clump_angular_momentum                            3C   L [kg m2/s]
  //   dem.clump_force, dem.clump_torque                     3C   the last force [N] and torque [N m]
  //   dem.clump_member_mass_moment                          3C   sum m_i r_i, body frame [kg m]
  // A checkpoint without them (of a run without clumps, or older) has no clumps.
  void save(io::CheckpointRecord& record);
  std::vector<io::CheckpointVector> checkpoint_vectors() { return fluid_.checkpoint_vectors(); }
  static dem::Particles saved_particles(const io::CheckpointRecord& record);
  static dem::ContactHistory saved_contacts(const io::CheckpointRecord& record);
  // The saved clumps of a checkpoint of `spheres` spheres; std::runtime_error naming the file and
  // the dataset for one that does not fit (a size, a member out of range or in two clumps, a
  // count, mass or moment that is not positive).
  static std::vector<dem::ClumpState> saved_clumps(const io::CheckpointRecord& record, std::size_t spheres);
  void resume(const io::CheckpointRecord& record);

  const ParticleFluid& fluid() const { return fluid_; }
  const dem::DemEngine& dem() const { return dem_; }
  ParticleFluid& fluid() { return fluid_; }
  double time() const { return dem_.time(); }
  long removed() const { return removed_; }  // spheres taken out so far
  // The particles as the fluid sees them (views of the DEM's arrays).
  ParticleView particle_view() const;

 private:
  ParticleFluid fluid_;
  dem::DemEngine dem_;
  std::vector<Eigen::Vector3d> fluid_force_;  // per particle, scratch of each DEM step [N]
  long sorts_located_ = 0;  // the DEM's sort count when the fluid last located the particles
  long removed_ = 0;
  std::array<bool, 3> periodic_{};
  Eigen::Vector3d low_, high_;  // the box [m]
  // The structures with water loads (scene::Structure::upstream_patch): their spheres are known by
  // id, the shell's sphere k having id first_id + k; the loads are made after each fluid step
  // and held over its DEM steps.
  struct LoadedStructure {
    std::size_t structure = 0;  // index into scene.dem.structures
    dem::StructureSpheres shell;
    int material = 0;
    std::int64_t first_id = 0;
    std::vector<std::size_t> member_of_shell;  // scratch: the spheres' indices now
    std::vector<dem::Vector3> load_of_shell;    // [N], by the shell's order
  };
  std::vector<LoadedStructure> loaded_structures_;
  std::vector<MemberLoad> member_loads_;  // scratch
  const scene::Scene& scene_;
  void update_structure_loads();
};

}  // namespace quicksand::coupling
