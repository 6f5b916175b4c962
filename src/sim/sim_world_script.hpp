#pragma once
// World scripting, the first stage of SimRobot's tick (internal to domo::sim; pipeline in
// docs/sim.md): the parts of the world that move by script rather than by physics. External
// forces on bodies (a test pushing a link), the shelf (the scenario's moves and moveShelf(), a
// mocap body moved linearly), the scripted person (person_model.hpp: mocap bodies, welds,
// forces) and the objects moved or welded by a test fixture. The tick calls do not allocate.
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "domo/actuation/joint_controller.hpp"
#include "domo/body/joints.hpp"
#include "domo/core/types.hpp"
#include "domo/sim/scenario.hpp"
#include "person_model.hpp"
#include "world.hpp"

namespace domo::sim::detail {

class WorldScript {
 public:
  /// Finds the shelf and creates the person of `scenario` in `world`. Keeps references to both.
  WorldScript(World& world, const Scenario& scenario);
  WorldScript(const WorldScript&) = delete;
  WorldScript& operator=(const WorldScript&) = delete;

  // ---- the tick ----
  /// At time t [s]: replaces the applied body forces by the external forces, and moves the shelf.
  void moveBodies(double t) noexcept;
  /// The person's step at time t [s] (of length dt), reacting to the robot's sampled joints.
  void updatePerson(double t, double dt, const actuation::JointArray<actuation::JointMeasurement>& joints) noexcept;

  PersonModel& person() noexcept { return *person_; }
  const PersonModel& person() const noexcept { return *person_; }

  // ---- run-time scripting (between steps) ----
  /// Applies force_W [N] at point_W [m, {W}] of a body until cleared; throws std::out_of_range.
  void applyExternalForce(const std::string& body, const Vec3& force_W, const Vec3& point_W);
  void clearExternalForces() noexcept { forces_.clear(); }
  /// Moves the shelf's leading edge from where it is at `now` [s] to `position` linearly over
  /// `duration` seconds (at least `dt`); throws std::logic_error without a shelf.
  void moveShelf(const Vec3& position, double duration, double now, double dt);
  /// Moves an object (and zeroes its velocity); throws std::out_of_range for an unknown object.
  void setObjectPose(const std::string& object, const Iso3& T_W_O);
  /// Welds an object to the palm of `side` at its current relative pose, or releases it.
  void fixObjectToPalm(const std::string& object, body::Side side, bool fixed);

 private:
  struct ExternalForce {
    int body = -1;
    Vec3 force = Vec3::Zero();
    Vec3 point = Vec3::Zero();
  };

  void updateShelf(double t) noexcept;
  Vec3 shelfPosition() const noexcept;

  World& world_;
  const Scenario& scenario_;
  std::vector<ExternalForce> forces_;
  int shelf_mocap_ = -1;
  Vec3 shelf_from_ = Vec3::Zero(), shelf_to_ = Vec3::Zero();
  double shelf_t0_ = 0.0, shelf_duration_ = 0.0;
  std::size_t shelf_next_move_ = 0;  // next of the scenario's shelf moves
  std::unique_ptr<PersonModel> person_;
};

}  // namespace domo::sim::detail
