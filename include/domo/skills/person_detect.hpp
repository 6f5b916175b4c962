#pragma once
// PersonDetect (thesis §8.1.2, Appendix A 18: "Detects the face or hand waving of a person") as a
// Slate module. The image processing (PersonDetector) runs outside the tick and hands its results
// over through a LatestValue<PersonPercept>; in the tick this module takes the newest percept,
// keeps the face in its Sensory EgoSphere ("the location of a tracked face is continually
// refreshed within the SES": low-pass filtered, forgotten 1 s after the last sighting, §6.3.1) and
// publishes the person on the wire "PersonDetect.Person" (PersonState) for PersonSeek, PersonReach
// and the skills. The tick never allocates.
#include <string>

#include "domo/attention/sensory_egosphere.hpp"
#include "domo/skills/latest_value.hpp"
#include "domo/skills/percepts.hpp"
#include "domo/slate/module.hpp"

namespace domo::skills {

struct PersonDetectParams {
  std::string name = "PersonDetect";  // module name; the output wire is "<name>.Person"
  int period_ms = 10;                 // update period, ms
  attention::EgoSphereParams ses{};   // SES frame origin, the 1 s feature timeout, the filter
  double waving_timeout = 0.5;        // s: waving is reported while a percept saying so is younger than this (ours)

  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

class PersonDetect final : public slate::Module {
 public:
  /// Declares the module, its thread and its output wire.
  PersonDetect(slate::Process& p, LatestValue<PersonPercept>& source, const PersonDetectParams& params = {});

  slate::Wire<PersonState>& output() noexcept { return *output_; }
  const attention::SensoryEgoSphere& egoSphere() const noexcept { return ses_; }
  /// The newest percept taken from the front end.
  const PersonPercept& percept() const noexcept { return percept_; }
  std::int64_t perceptsTaken() const noexcept { return taken_; }
  const PersonDetectParams& params() const noexcept { return params_; }

 private:
  void update() noexcept;

  PersonDetectParams params_;
  LatestValue<PersonPercept>& source_;
  attention::SensoryEgoSphere ses_;
  attention::FeatureId face_id_ = 0;
  slate::Wire<PersonState>* output_ = nullptr;
  slate::Writer<PersonState> writer_;
  PersonPercept percept_;
  double percept_time_ = -1.0;  // process time the newest percept was taken
  double last_face_ = -1.0;
  std::int64_t taken_ = 0;
};

}  // namespace domo::skills
