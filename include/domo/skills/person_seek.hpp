#pragma once
// PersonSeek (thesis §8.1.3, Appendix A 20: "Scans the room in search for a person"): "1. If a face
// is present in the SES, servo the head to track the face as they move around the room using
// VisualFixate. 2. If a face is not present in the SES, periodically (0.25Hz) redirect the robot's
// gaze to locations that have a high probability of finding a person. A gaze location is drawn from
// the distribution p(xS|face). 3. Whenever hand waving is detected ... redirect the gaze to the
// waving location xSh. The module gives priority to hand waving over face detection ... the
// robot's gaze is returned to the face after a 5 second timeout."
//
// A Slate module owning the Head resource (robot::RobotBridge) at a low fixed priority, so that it
// is active "in the absence of any competing modules seeking control of the robot's head". The
// gaze itself is kinematics::HeadController (§4.5.2): VisualFixate is a step of it toward the
// target point, VisualSearch (Appendix A 36, "Randomly scans the gaze around a room") picks a new
// point every 4 s, from p(x_S|face) when PersonDetect has data and uniformly over a scan region
// otherwise. The tick never allocates.
#include <cstdint>
#include <string>

#include "domo/attention/sensory_egosphere.hpp"
#include "domo/body/robot_model.hpp"
#include "domo/core/random.hpp"
#include "domo/kinematics/head_controller.hpp"
#include "domo/robot/robot_bridge.hpp"
#include "domo/skills/percepts.hpp"
#include "domo/slate/module.hpp"

namespace domo::skills {

enum class SeekMode : std::uint8_t { search, track_face, watch_waving };

struct PersonSeekParams {
  std::string name = "PersonSeek";
  int period_ms = 10;            // ms
  double fixed_priority = 1.0;   // on the Head arbitrator (low: any other module may take the head)
  double search_rate = 0.25;     // Hz: a new search location (§8.1.3)
  double waving_hold = 5.0;      // s: back to the face after watching the waving this long (§8.1.3)
  double search_distance = 1.5;  // m: search locations are looked at this far away (ours)
  double scan_theta = 0.7;       // rad: without face data, scan θ ∈ [−this, this] (ours)
  double scan_phi_min = -0.1;    // rad: ... and φ in [min, max] (ours)
  double scan_phi_max = 0.35;
  double head_stiffness = 1.0;              // Kps of the head joints
  kinematics::HeadControllerParams head{};  // the gaze controller (§4.5.2); image size of the eyes
  attention::EgoSphereParams ses{};         // the SES frame (origin) to turn x_S into world points
  std::uint64_t seed = 3;                   // VisualSearch's random scan

  void validate() const;
};

class PersonSeek final : public slate::Module {
 public:
  PersonSeek(slate::Process& p, robot::RobotBridge& bridge, slate::Wire<PersonState>& person,
             const body::RobotModel& model, const PersonSeekParams& params = {});

  SeekMode mode() const noexcept { return mode_; }
  const Vec3& gazeTarget() const noexcept { return target_W_; }
  std::uint64_t searchRedirects() const noexcept { return redirects_; }
  const PersonSeekParams& params() const noexcept { return params_; }

 private:
  void update() noexcept;

  PersonSeekParams params_;
  robot::RobotBridge& bridge_;
  slate::Reader<PersonState> person_;
  slate::Writer<robot::HeadCommand> head_;
  kinematics::HeadController controller_;
  attention::EgoSphereFrame frame_;
  Rng rng_;
  SeekMode mode_ = SeekMode::search;
  Vec3 target_W_ = Vec3(1.5, 0.0, 0.6);
  double next_search_ = 0.0;
  double waving_since_ = -1.0;
  bool waving_suppressed_ = false;
  std::uint64_t redirects_ = 0;
};

}  // namespace domo::skills
