// The trials of ContactDetect's experiment on the simulated right arm (thesis §7.2).
#include "support/contact_trials.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "domo/core/data_path.hpp"
#include "domo/core/random.hpp"
#include "domo/sim/sim_robot.hpp"

namespace domo::examples {

namespace {

using ArmVec = body::ArmModel::ArmVec;
constexpr body::Side kSide = body::Side::right;
constexpr std::size_t kArm0 = body::armBegin(kSide);
constexpr double kCycle = 0.01;           // s: the detectors run at 100 Hz, as the Slate module
constexpr int kAgreeingCycles = 2;        // ContactDetectModuleParams::min_cycles
constexpr double kAfter = 0.3;            // s after the push or grab that a signal still counts
constexpr double kRamp = 0.2;             // s: the person's force ramps (person_actions.cpp)
constexpr double kGrabStiffness = 300.0;  // N/m: the person's grab_arm spring
constexpr double kMaxForce = 60.0;        // N: the cap on the person's force
constexpr double kScoreFrom = 0.5;        // s: the first half second after the posture is set is not scored

ArmVec field(const sim::SimRobot& r, int which) {
  ArmVec v;
  for (int i = 0; i < 6; ++i) {
    const actuation::JointMeasurement& m = r.measurements()[kArm0 + std::size_t(i)];
    v[i] = which == 0 ? m.angle : which == 1 ? m.velocity : m.spring_torque;
  }
  return v;
}

ArmVec reference(const sim::SimRobot& r) {
  ArmVec v;
  for (int i = 0; i < 6; ++i) v[i] = r.controllerOutputs()[kArm0 + std::size_t(i)].reference;
  return v;
}

/// The right arm at q with stiffness kps; every other joint held at its command with Kps 1.
void command(sim::SimRobot& r, const ArmVec& q, double kps) {
  actuation::JointArray<actuation::JointCommand> c = r.commands();
  for (std::size_t j = 0; j < body::kJointCount; ++j) c[j] = {c[j].angle, 1.0, 0.0, actuation::JointMode::angle};
  for (int i = 0; i < 6; ++i) c[kArm0 + std::size_t(i)] = {q[i], kps, 0.0, actuation::JointMode::angle};
  r.setCommands(c);
}

void startAt(sim::SimRobot& r, const ArmVec& q) {
  actuation::JointArray<double> start{};
  for (int i = 0; i < 6; ++i) start[kArm0 + std::size_t(i)] = q[i];
  r.setPosture(start);
}

/// Debounces one detector's per-cycle signal as the Slate module does (two agreeing cycles).
struct Debounce {
  int agreeing = 0;
  bool on = false;
  bool rose = false;
  void update(bool raw) {
    agreeing = raw ? agreeing + 1 : 0;
    const bool now = agreeing >= kAgreeingCycles;
    rose = now && !on;
    on = now;
  }
};

struct Signals {
  Debounce motion, force, combined;
  void update(const learning::ContactResult& res, double kps, const learning::ContactDetectParams& p) {
    motion.update(res.motion.status == Status::ok && res.motion.contact);
    force.update(res.force.status == Status::ok && res.force.contact && kps >= p.force_min_stiffness);
    combined.update(res.status == Status::ok && res.contact);
  }
};

/// A signal before the onset is a false alarm of the trial's reach; a detection is a signal that
/// begins between the onset and `end` (one already on at the onset does not count).
void score(DetectorOutcome& o, const Debounce& d, double t, double onset, double end) {
  if (d.on && t < onset) o.before = true;
  if (d.rose && t >= onset && t <= end && !o.detected) {
    o.detected = true;
    o.latency = t - onset;
  }
}

double signallingError(const learning::ContactResult& res, const learning::ContactForceModel& m) {
  double e = 0.0;
  for (int j = 0; j < 6; ++j) {
    if (m.signals[std::size_t(j)]) e = std::max(e, std::abs(res.force.error[j]));
  }
  return e;
}

/// The usable canonical postures with the hand in front of the body (the reaching targets of
/// domo_train_contact).
std::vector<ArmVec> reachTargets(const ContactArm& arm) {
  std::vector<ArmVec> out;
  for (const auto& p : arm.postures.postures()) {
    if (p.usable() && p.hand.x() > 0.15) out.push_back(p.q);
  }
  if (out.size() < 2) throw std::runtime_error("contact trials: fewer than two usable canonical postures");
  return out;
}

/// Reach `index`: a seeded pair of canonical postures whose hands are at least 0.25 m apart.
void reachPair(const ContactArm& arm, int index, ArmVec& from, ArmVec& to) {
  const std::vector<ArmVec> targets = reachTargets(arm);
  Rng rng(0xC0DE + std::uint64_t(index));
  for (int attempt = 0; attempt < 1000; ++attempt) {
    from = targets[std::size_t(rng.uniformInt(0, int(targets.size()) - 1))];
    to = targets[std::size_t(rng.uniformInt(0, int(targets.size()) - 1))];
    if ((arm.arm.handPose(from).translation() - arm.arm.handPose(to).translation()).norm() > 0.25) return;
  }
  throw std::runtime_error("contact trials: no reach of 0.25 m among the canonical postures");
}

}  // namespace

ContactArm::ContactArm(const body::RobotModel& model)
    : arm(model, kSide),
      ik(arm),
      postures(kinematics::CanonicalPostures::loadDefault(ik, model)),
      motion(learning::ContactMotionDetector::loadDefault()),
      force_model(learning::ContactForceModel::load(dataPath(learning::ContactForceModel::defaultFile()))) {}

learning::ContactDetect ContactArm::detector() const {
  return learning::ContactDetect(arm, motion, learning::ContactForceDetector(arm, force_model));
}

bool ContactArm::solve(const Vec3& x, ArmVec& q) const {
  const kinematics::IkSolution s = kinematics::solveAtNearestPosture(ik, postures, x);
  q = s.q;
  return s.ok();
}

RampPair rampPair(int index) {
  switch (index) {
    case 0: return {"lateral (the thesis's)", Vec3(0.35, -0.42, 0.20), Vec3(0.35, 0.08, 0.20)};
    case 1: return {"vertical", Vec3(0.45, -0.19, 0.52), Vec3(0.36, -0.26, 0.03)};
    case 2: return {"lateral, high", Vec3(0.34, -0.44, 0.56), Vec3(0.32, 0.05, 0.62)};
    case 3: return {"diagonal", Vec3(0.25, -0.46, 0.70), Vec3(0.40, -0.32, 0.24)};
    default: throw std::invalid_argument("rampPair: index out of range");
  }
}

const char* toString(ContactAction a) noexcept { return a == ContactAction::push ? "push" : "grab"; }
const char* toString(ArmCondition c) noexcept { return c == ArmCondition::still ? "still" : "reaching"; }

Vec3 contactDirection(int index) {
  static const Vec3 dirs[kContactDirections] = {Vec3::UnitX(),  -Vec3::UnitX(), Vec3::UnitY(),
                                                -Vec3::UnitY(), Vec3::UnitZ(),  -Vec3::UnitZ()};
  if (index < 0 || index >= kContactDirections) throw std::invalid_argument("contactDirection: index out of range");
  return dirs[index];
}

const char* contactDirectionName(int index) noexcept {
  static const char* names[kContactDirections] = {"+x", "-x", "+y", "-y", "+z", "-z"};
  return index >= 0 && index < kContactDirections ? names[index] : "?";
}

ContactTrialRecord runContactTrial(const ContactArm& arm, const ContactTrialSpec& spec) {
  if (!(spec.kps > 0.0 && spec.kps <= 1.0)) throw std::invalid_argument("ContactTrialSpec.kps: must be in (0, 1]");
  if (!(spec.duration > 2.0 * kRamp)) throw std::invalid_argument("ContactTrialSpec.duration: must exceed 0.4 s");
  ContactTrialRecord rec;
  rec.spec = spec;
  ArmVec from, to;
  reachPair(arm, spec.reach, from, to);
  sim::SimRobot r(sim::emptyScenario(), spec.params);
  startAt(r, from);
  learning::ContactDetect detect = arm.detector();
  Signals sig;
  const bool reaching = spec.condition == ArmCondition::reaching;
  const double reach_start = 1.0;             // s: the reach toward `to` is commanded
  const double onset = reaching ? 1.3 : 1.5;  // s: mid-reach, or after 1.5 s still
  const double end = onset + spec.duration;
  const Vec3 dir = contactDirection(spec.direction);
  const std::string body = spec.action == ContactAction::grab || spec.on_palm ? "right_palm" : "right_forearm";
  const Vec3 local = body == "right_palm" ? Vec3::Zero() : Vec3(0.0, 0.0, -0.135);  // forearm middle, or the wrist
  Vec3 anchor0 = Vec3::Zero(), p_prev = Vec3::Zero();  // the contact point at the onset; last cycle's
  bool have_anchor = false;
  const int steps = static_cast<int>(std::lround((end + kAfter) / kCycle));
  for (int i = 0; i < steps; ++i) {
    const double t = i * kCycle;
    command(r, reaching && t >= reach_start ? to : from, spec.kps);
    r.clearExternalForces();
    const Vec3 p = r.bodyPose(body) * local;  // the person's contact point (simulation truth)
    if (t >= onset && !have_anchor) {
      anchor0 = p;
      have_anchor = true;
    }
    if (t >= onset && t < end) {
      const double tp = t - onset;
      const double ramp = std::min(1.0, tp / kRamp) * std::min(1.0, std::max(0.0, (spec.duration - tp) / kRamp));
      Vec3 f = Vec3::Zero();
      if (spec.action == ContactAction::push) {
        f = spec.force * ramp * dir;
      } else {
        // The person pulls the grabbed wrist `pull` m along dir over the first half of the grab.
        const double s = std::min(1.0, tp / (0.5 * spec.duration));
        const Vec3 anchor = anchor0 + spec.pull * (s * s * (3.0 - 2.0 * s)) * dir;
        const Vec3 v = (p - p_prev) / kCycle;
        f = std::min(1.0, tp / 0.05) * (kGrabStiffness * (anchor - p) - 2.0 * std::sqrt(kGrabStiffness) * v);
      }
      if (f.norm() > kMaxForce) f *= kMaxForce / f.norm();
      if (f.norm() > 0.0) r.applyExternalForce(body, f, p);
      rec.peak_force = std::max(rec.peak_force, f.norm());
    }
    p_prev = p;
    r.run(kCycle);
    const ArmVec q = field(r, 0), qd = field(r, 1), tau = field(r, 2);
    const learning::ContactResult res = detect.update(q, qd, tau, spec.kps, r.time());
    sig.update(res, spec.kps, detect.params());
    if (r.time() < kScoreFrom) continue;
    score(rec.motion, sig.motion, t, onset, end + kAfter);
    score(rec.force, sig.force, t, onset, end + kAfter);
    score(rec.combined, sig.combined, t, onset, end + kAfter);
    if (t >= onset) {
      rec.peak_speed = std::max(rec.peak_speed, res.motion.speed);
      rec.peak_excess = std::max(rec.peak_excess, res.motion.excess);
      rec.peak_error = std::max(rec.peak_error, signallingError(res, arm.force_model));
      rec.displacement = std::max(rec.displacement, (r.bodyPose(body) * local - anchor0).norm());
    }
  }
  rec.stable = r.instabilityCount() == 0;
  return rec;
}

FreeReachRecord runFreeReach(const ContactArm& arm, const FreeReachSpec& spec) {
  if (!(spec.kps > 0.0 && spec.kps <= 1.0)) throw std::invalid_argument("FreeReachSpec.kps: must be in (0, 1]");
  if (!(spec.seconds > 1.0)) throw std::invalid_argument("FreeReachSpec.seconds: must exceed 1 s");
  FreeReachRecord rec;
  rec.spec = spec;
  const std::vector<ArmVec> targets = reachTargets(arm);
  Rng rng(spec.seed);
  ArmVec target = targets[std::size_t(rng.uniformInt(0, int(targets.size()) - 1))];
  sim::SimRobot r(sim::emptyScenario(), spec.params);
  startAt(r, target);
  learning::ContactDetect detect = arm.detector();
  Signals sig;
  double last_contact = -1e9;
  const int steps = static_cast<int>(std::lround(spec.seconds / kCycle));
  for (int i = 0; i < steps; ++i) {
    if (i > 0 && i % 200 == 0) {  // a new target every 2 s
      target = targets[std::size_t(rng.uniformInt(0, int(targets.size()) - 1))];
      ++rec.moves;
    }
    command(r, target, spec.kps);
    r.run(kCycle);
    const learning::ContactResult res = detect.update(field(r, 0), field(r, 1), field(r, 2), spec.kps, r.time());
    sig.update(res, spec.kps, detect.params());
    if (r.contactCount() > 0) last_contact = r.time();  // the label: the arm touched its own body
    if (r.time() < kScoreFrom) continue;
    rec.seconds += kCycle;
    const bool touching = r.time() - last_contact <= kAfter;
    rec.contact_seconds += r.contactCount() > 0 ? kCycle : 0.0;
    (touching ? rec.motion_contact : rec.motion_alarms) += sig.motion.rose;
    (touching ? rec.force_contact : rec.force_alarms) += sig.force.rose;
    (touching ? rec.combined_contact : rec.combined_alarms) += sig.combined.rose;
    rec.motion_alarm_seconds += sig.motion.on ? kCycle : 0.0;
    rec.force_alarm_seconds += sig.force.on ? kCycle : 0.0;
    rec.peak_speed = std::max(rec.peak_speed, res.motion.speed);
    rec.peak_excess = std::max(rec.peak_excess, res.motion.excess);
    rec.peak_error = std::max(rec.peak_error, signallingError(res, arm.force_model));
  }
  rec.stable = r.instabilityCount() == 0;
  return rec;
}

RampMoveRecord runRampMove(const ContactArm& arm, const RampMoveSpec& spec) {
  if (!(spec.kps > 0.0 && spec.kps <= 1.0)) throw std::invalid_argument("RampMoveSpec.kps: must be in (0, 1]");
  RampMoveRecord rec;
  rec.spec = spec;
  const RampPair pair = rampPair(spec.pair);
  const Vec3 xa = pair.a, xb = pair.b;
  ArmVec qa, qb;
  if (!arm.solve(xa, qa) || !arm.solve(xb, qb)) throw std::runtime_error("ramp targets are not reachable");
  sim::SimRobot r(sim::emptyScenario(), spec.params);
  startAt(r, qa);
  Vec3 ref_prev = arm.arm.handPose(qa).translation();
  const Vec3 ab = (xb - xa).normalized();
  for (int i = 0; i < 600; ++i) {  // 3 s to B, 3 s back (§7.2.1: a new target every 3 s)
    const bool to_b = i < 300;
    command(r, to_b ? qb : qa, spec.kps);
    r.run(kCycle);
    const double v = learning::handSpeed(arm.arm, field(r, 0), field(r, 1));
    (to_b ? rec.vmax_ab : rec.vmax_ba) = std::max(to_b ? rec.vmax_ab : rec.vmax_ba, v);
    const Vec3 ref = arm.arm.handPose(reference(r)).translation();
    if (i > 0) rec.reference_speed = std::max(rec.reference_speed, (ref - ref_prev).norm() / kCycle);
    ref_prev = ref;
    if (to_b) rec.reach_ab = std::max(rec.reach_ab, (arm.arm.handPose(field(r, 0)).translation() - xa).dot(ab));
  }
  return rec;
}

}  // namespace domo::examples
