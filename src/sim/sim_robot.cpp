// SimRobot: the robot interface, stepping, the sensors and world scripting, delegated to the
// stages of SimRobot::Impl (sim_robot_impl.hpp). The truth accessors are in sim_truth.cpp.
#include "domo/sim/sim_robot.hpp"

#include <cmath>

#include "sim_robot_impl.hpp"

namespace domo::sim {

using actuation::JointArray;
using actuation::JointCommand;
using actuation::JointMeasurement;
using actuation::JointOutput;

SimRobot::SimRobot(const Scenario& scenario, const SimParams& params)
    : SimRobot(body::RobotModel::loadDefault(), scenario, params) {}

SimRobot::SimRobot(const body::RobotModel& model, const Scenario& scenario, const SimParams& params)
    : robot::Robot(robot::CommandLimits::fromModel(model)),
      impl_(std::make_unique<Impl>(model, scenario, params)),
      person_(&impl_->script.person()) {
  if (params.render_eyes) impl_->eyes.ensureRenderer();
}

SimRobot::~SimRobot() = default;

// ---- DSP seam ----

robot::CommandCheck SimRobot::setCommands(const JointArray<JointCommand>& c) noexcept {
  robot::RobotCommand cmd;
  cmd.joints = c;
  cmd.mask = (1u << body::kJointCount) - 1u;
  return command(cmd);
}
robot::CommandCheck SimRobot::setCommand(body::Joint j, const JointCommand& c) noexcept {
  robot::RobotCommand cmd;
  cmd.set(j, c);
  return command(cmd);
}
const JointArray<JointCommand>& SimRobot::commands() const noexcept { return impl_->physics.commands(); }

// ---- robot::Robot ----

Status SimRobot::doCommand(const robot::RobotCommand& cmd) noexcept {
  impl_->physics.command(cmd);
  return Status::ok;
}

Status SimRobot::doReadState(robot::RobotState& out) noexcept {
  Impl& I = *impl_;
  const detail::Physics& ph = I.physics;
  const bool fresh = ph.steps() != I.last_state_step;
  if (fresh) {
    I.last_state_step = ph.steps();
    ++I.state_sequence;
  }
  out.stamp = ph.time();
  out.sequence = I.state_sequence;
  const JointArray<JointMeasurement>& meas = ph.measurements();
  for (std::size_t j = 0; j < body::kJointCount; ++j) {
    const auto k = static_cast<Eigen::Index>(j);
    out.angle[k] = meas[j].angle;
    out.velocity[k] = meas[j].velocity;
    out.torque[k] = meas[j].spring_torque;
  }
  out.head_gyro = ph.headGyro();
  out.zero_force_watchdog = ph.watchdogExpired();
  return fresh ? Status::ok : Status::stale;
}

Status SimRobot::doGrabFrame(Eye eye, CameraFrame& out) {
  const int e = static_cast<int>(eye);
  if (impl_->eyes.latestIndex(e) < 0) return Status::no_estimate;
  impl_->eyes.latestInto(e, out);
  return Status::ok;
}

Status SimRobot::doGrabStereo(robot::StereoFrame& out) {
  // Both eyes are rendered from the same physics state, so the latest pair is synchronised.
  const detail::Eyes& eyes = impl_->eyes;
  if (eyes.latestIndex(0) < 0 || eyes.latestIndex(1) < 0) return Status::no_estimate;
  eyes.latestInto(0, out.right);
  eyes.latestInto(1, out.left);
  return Status::ok;
}

Status SimRobot::doReadAudio(robot::AudioChunk& out) noexcept {
  return impl_->microphone.readChunk(out, impl_->physics.time());
}

Status SimRobot::doSay(std::string_view utterance) noexcept {
  impl_->speaker.say(utterance, impl_->physics.time());
  return Status::ok;
}

bool SimRobot::doSpeaking() const noexcept { return impl_->speaker.speaking(impl_->physics.time()); }

// ---- state out ----

std::int64_t SimRobot::timeNs() const noexcept { return impl_->physics.steps() * impl_->physics.dtNs(); }
double SimRobot::time() const noexcept { return impl_->physics.time(); }
const JointArray<JointMeasurement>& SimRobot::measurements() const noexcept { return impl_->physics.measurements(); }
const JointArray<JointOutput>& SimRobot::controllerOutputs() const noexcept { return impl_->physics.outputs(); }
const JointArray<double>& SimRobot::gravityTorques() const noexcept { return impl_->physics.gravity(); }

SimJointState SimRobot::jointState(body::Joint joint) const noexcept {
  const detail::Physics& ph = impl_->physics;
  const std::size_t j = body::index(joint);
  const JointMeasurement& meas = ph.measurements()[j];
  const JointOutput& out = ph.outputs()[j];
  SimJointState s;
  s.angle = meas.angle;
  s.velocity = meas.velocity;
  s.spring_torque = meas.spring_torque;
  const detail::SeaJoint& m = ph.sea().joint(j);
  s.motor_angle = m.is_sea ? m.angle : s.angle;
  s.motor_velocity = m.is_sea ? m.velocity : s.velocity;
  s.desired_torque = out.desired_torque;
  s.motor_command = out.motor_command;
  s.status = out.status.bits;
  return s;
}

Vec3 SimRobot::headGyro() const noexcept { return impl_->physics.headGyro(); }
bool SimRobot::watchdogExpired() const noexcept { return impl_->physics.watchdogExpired(); }
const safety::InvariantMonitor& SimRobot::invariants() const noexcept { return impl_->physics.invariants(); }
std::size_t SimRobot::instabilityCount() const noexcept { return impl_->physics.instabilities(); }
int SimRobot::contactCount() const noexcept { return impl_->physics.world().d()->ncon; }

// ---- stepping ----

void SimRobot::step() noexcept { impl_->tick(); }

void SimRobot::advance(std::int64_t t_ns, std::int64_t dt_ns) noexcept {
  // Step until the simulated time reaches t_ns + dt_ns (whole physics steps).
  const std::int64_t end = t_ns + dt_ns;
  while (timeNs() + impl_->physics.dtNs() / 2 < end) impl_->tick();
}

void SimRobot::run(double seconds) noexcept {
  const std::int64_t n = static_cast<std::int64_t>(std::llround(seconds / impl_->physics.dt()));
  for (std::int64_t i = 0; i < n; ++i) impl_->tick();
}

double SimRobot::dt() const noexcept { return impl_->physics.dt(); }

// ---- the eyes ----

vision::CameraIntrinsics SimRobot::eyeIntrinsics() const { return impl_->eyes.intrinsics(); }

CameraFrame SimRobot::latestFrame(Eye eye) const {
  CameraFrame f;
  impl_->eyes.latestInto(static_cast<int>(eye), f);
  return f;
}

std::int64_t SimRobot::latestFrameIndex(Eye eye) const noexcept {
  return impl_->eyes.latestIndex(static_cast<int>(eye));
}

CameraFrame SimRobot::renderEye(Eye eye) {
  return impl_->eyes.renderNow(static_cast<int>(eye), time(), impl_->physics.measurements());
}

cv::Mat SimRobot::renderExternal() { return impl_->eyes.renderExternal(); }

// ---- the person and speech ----

SimPerson& SimRobot::person() noexcept { return person_; }
std::vector<HeardSpeech> SimRobot::takeUtterances() { return impl_->microphone.takeUtterances(); }
std::vector<RobotSpeech> SimRobot::robotSpeech() const { return impl_->speaker.said(); }
std::size_t SimRobot::readMicrophone(std::int16_t* out, std::size_t max_samples) {
  return impl_->microphone.read(out, max_samples);
}
bool SimRobot::speechAudioEnabled() const noexcept { return impl_->microphone.audioEnabled(); }

// ---- world scripting ----

void SimRobot::setPosture(const JointArray<double>& angles) { impl_->physics.setPosture(angles); }
void SimRobot::setObjectPose(const std::string& object, const Iso3& T_W_O) {
  impl_->script.setObjectPose(object, T_W_O);
}
void SimRobot::fixObjectToPalm(const std::string& object, body::Side side, bool fixed) {
  impl_->script.fixObjectToPalm(object, side, fixed);
}
void SimRobot::applyExternalForce(const std::string& body, const Vec3& force_W, const Vec3& point_W) {
  impl_->script.applyExternalForce(body, force_W, point_W);
}
void SimRobot::clearExternalForces() { impl_->script.clearExternalForces(); }
void SimRobot::moveShelf(const Vec3& position, double duration) {
  impl_->script.moveShelf(position, duration, time(), dt());
}

// ---- configuration and logging ----

const Scenario& SimRobot::scenario() const noexcept { return impl_->scenario; }
const SimParams& SimRobot::params() const noexcept { return impl_->params; }
const body::RobotModel& SimRobot::robotModel() const noexcept { return impl_->physics.model(); }
std::string SimRobot::stateJson() const { return impl_->logger.line(); }

}  // namespace domo::sim
