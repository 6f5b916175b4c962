// PersonDetect and PersonSeek as Slate modules (thesis §8.1.2, §8.1.3).
#include <cmath>
#include <stdexcept>

#include "domo/skills/person_detect.hpp"
#include "domo/skills/person_seek.hpp"

namespace domo::skills {

// --- PersonDetect ---------------------------------------------------------------------------------

void PersonDetectParams::validate() const {
  if (name.empty()) throw std::invalid_argument("PersonDetectParams.name: must not be empty");
  if (!(waving_timeout > 0.0)) throw std::invalid_argument("PersonDetectParams.waving_timeout: must be > 0");
  ses.validate();
}

PersonDetect::PersonDetect(slate::Process& p, LatestValue<PersonPercept>& source, const PersonDetectParams& params)
    : Module(p, (params.validate(), params.name)), params_(params), source_(source), ses_(params.ses) {
  face_id_ = ses_.addFeature("face");
  output_ = &p.wire<PersonState>(params_.name + ".Person");
  writer_ = writes(*output_);
  addThread("update", params_.period_ms, [this] { update(); });
}

void PersonDetect::update() noexcept {
  const double t = now();
  if (source_.read(percept_)) {
    ++taken_;
    percept_time_ = t;
    if (percept_.face.present) {
      ses_.updateWorld(face_id_, percept_.face.x_W, t);  // refreshed within the SES (§8.1.2)
      last_face_ = t;
    }
  }
  PersonState s;
  s.face = ses_.feature(face_id_, t);
  if (s.face.ok()) s.face_W = ses_.frame().toWorld(s.face.value);
  s.last_face_seen = last_face_;
  const bool fresh = percept_time_ >= 0.0 && t - percept_time_ <= params_.waving_timeout;
  if (fresh && percept_.waving) {
    s.waving = Stamped<attention::SesPoint>::make(percept_time_, percept_.waving_at);
  } else {
    s.waving = Stamped<attention::SesPoint>::fail(percept_time_, Status::no_estimate);
  }
  s.search_target_valid = percept_.search_target_valid;
  s.search_target = percept_.search_target;
  s.frames = taken_;
  writer_.write(s);
}

// --- PersonSeek -------------------------------------------------------------------------------------

void PersonSeekParams::validate() const {
  if (name.empty()) throw std::invalid_argument("PersonSeekParams.name: must not be empty");
  if (!(search_rate > 0.0)) throw std::invalid_argument("PersonSeekParams.search_rate: must be > 0");
  if (!(waving_hold > 0.0)) throw std::invalid_argument("PersonSeekParams.waving_hold: must be > 0");
  if (!(search_distance > 0.2)) throw std::invalid_argument("PersonSeekParams.search_distance: must be > 0.2 m");
  if (!(head_stiffness >= 0.0 && head_stiffness <= 1.0))
    throw std::invalid_argument("PersonSeekParams.head_stiffness: must be in [0, 1]");
  if (!(scan_phi_max > scan_phi_min))
    throw std::invalid_argument("PersonSeekParams.scan_phi_max: must exceed scan_phi_min");
}

PersonSeek::PersonSeek(slate::Process& p, robot::RobotBridge& bridge, slate::Wire<PersonState>& person,
                       const body::RobotModel& model, const PersonSeekParams& params)
    : Module(p, (params.validate(), params.name)),
      params_(params),
      bridge_(bridge),
      person_(reads(person)),
      head_(bridge.claimHead(*this, params.fixed_priority)),
      controller_(model, params.head),
      frame_(params.ses.origin_W),
      rng_(params.seed) {
  addThread("gaze", params_.period_ms, [this] { update(); });
}

void PersonSeek::update() noexcept {
  const double t = now();
  const PersonState& person = *person_;
  // 3. Waving overrides the face, for at most waving_hold; then back to the face until it stops.
  const bool waving = person.waving.ok();
  if (!waving) {
    waving_since_ = -1.0;
    waving_suppressed_ = false;
  } else if (waving_since_ < 0.0 && !waving_suppressed_) {
    waving_since_ = t;
  }
  if (waving_since_ >= 0.0 && t - waving_since_ > params_.waving_hold) {
    waving_since_ = -1.0;
    waving_suppressed_ = true;  // "the robot's gaze is returned to the face after a 5 second timeout"
  }
  if (waving && waving_since_ >= 0.0) {
    mode_ = SeekMode::watch_waving;
    attention::SesPoint x = person.waving.value;
    x.r = person.face.ok() ? person.face.value.r : params_.search_distance;
    target_W_ = frame_.toWorld(x);
  } else if (person.face.ok()) {
    mode_ = SeekMode::track_face;  // 1. VisualFixate on the face
    target_W_ = person.face_W;
  } else {
    // 2. VisualSearch: a new location at 0.25 Hz, drawn from p(x_S | face) when there are data.
    if (mode_ != SeekMode::search || t >= next_search_) {
      attention::SesPoint x;
      if (person.search_target_valid) {
        x = person.search_target;
      } else {
        x.theta = rng_.uniform(-params_.scan_theta, params_.scan_theta);
        x.phi = rng_.uniform(params_.scan_phi_min, params_.scan_phi_max);
      }
      x.r = params_.search_distance;
      target_W_ = frame_.toWorld(x);
      next_search_ = t + 1.0 / params_.search_rate;
      ++redirects_;
    }
    mode_ = SeekMode::search;
  }
  // The head servo (§4.5.2) toward the chosen point.
  const robot::RobotState& s = bridge_.state();
  kinematics::HeadVec q = s.angle.segment<9>(static_cast<Eigen::Index>(body::kHeadBegin));
  const kinematics::GazeCommand g = controller_.step(q, target_W_, params_.period_ms * 1e-3);
  robot::HeadCommand cmd{};
  for (std::size_t i = 0; i < body::kHeadDof; ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    double angle = g.ok() && g.commanded[i] ? g.angle[k] : q[k];
    if (i == body::kHeadDof - 1 || i == 2 || i == 3) angle = 0.0;  // eyelids open, neck and head roll level
    cmd.joints[i] = robot::JointCommand{angle, params_.head_stiffness, 0.0, robot::JointMode::angle};
  }
  head_.write(cmd);
}

}  // namespace domo::skills
