#include "domo/sim/sim_robot.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "domo/body/kinematics.hpp"
#include "domo/safety/safety_monitor.hpp"
#include "object_geometry.hpp"
#include "person_model.hpp"
#include "renderer.hpp"
#include "sea_physics.hpp"
#include "speech_synth.hpp"
#include "world.hpp"

namespace domo::sim {

using actuation::JointArray;
using actuation::JointCommand;
using actuation::JointMeasurement;
using actuation::JointOutput;

namespace {

struct MimicJoint {
  int qpos = -1;
  std::size_t master = 0;
  double multiplier = 1.0;
  double offset = 0.0;
};

struct ExternalForce {
  int body = -1;
  Vec3 force = Vec3::Zero();
  Vec3 point = Vec3::Zero();
};

struct EyeBuffer {
  std::vector<std::uint8_t> rgb;
  double stamp = 0.0;
  std::int64_t index = -1;
  Iso3 T_W_C = Iso3::Identity();
  int camera = -1;
  int link = -1;
};

/// A small, fast, deterministic noise source (xorshift64*), approximately Gaussian by summing
/// four uniforms; used for sensor noise inside the physics loop (no allocation).
struct FastNoise {
  std::uint64_t s;
  explicit FastNoise(std::uint64_t seed) : s(seed ? seed : 0x9E3779B97F4A7C15ull) {}
  std::uint64_t next() noexcept {
    s ^= s >> 12;
    s ^= s << 25;
    s ^= s >> 27;
    return s * 0x2545F4914F6CDD1Dull;
  }
  /// Zero mean, unit variance (sum of 4 uniforms, scaled).
  double gaussian() noexcept {
    double acc = 0.0;
    for (int i = 0; i < 4; ++i) acc += static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0);
    return (acc - 2.0) * 1.7320508075688772;  // var of the sum is 4/12
  }
};

body::RobotModel checkedModel(const body::RobotModel& m) {
  if (m.actuatedCount() != body::kJointCount) {
    throw std::invalid_argument("domo::sim::SimRobot: the robot model must have Domo's 29 actuated joints");
  }
  return m;
}

std::vector<std::int16_t> synthCallback(const std::string& text, void*) {
  return detail::synthesiseSpeech(text, 16000, 140);
}

}  // namespace

struct SimRobot::Impl {
  Scenario scenario;
  SimParams params;
  body::RobotModel model;
  body::RobotData data;
  VecX q29;
  detail::World world;
  actuation::JointControllerParams ctrl_params;
  actuation::JointController controller;
  safety::SafetyMonitor safety;
  detail::SeaPhysics sea;
  JointArray<JointCommand> commands{};
  JointArray<JointCommand> filtered{};
  JointArray<JointMeasurement> meas{};
  JointArray<double> gravity{};
  JointArray<JointOutput> out{};
  std::vector<MimicJoint> mimics;
  body::Matrix6X arm_jacobian;           // workspace of the 100 Hz HIC speed limit
  std::array<const body::Chain*, 2> arm_chain{};
  std::array<safety::ArmVector, 2> nominal_arm_speed{};
  std::int64_t steps = 0;
  std::int64_t dt_ns = 1000000;
  double dt = 1e-3;
  bool watchdog_expired = true;
  std::size_t instabilities = 0;
  int bad_qacc_seen = 0;
  int head_body = -1;
  // Cameras.
  std::unique_ptr<detail::Renderer> renderer;
  EyeBuffer eyes[2];
  std::int64_t next_frame = 0;  // index of the next scheduled frame
  FastNoise image_noise;
  vision::CameraIntrinsics intrinsics;
  // World scripting.
  std::vector<ExternalForce> forces;
  std::unique_ptr<detail::PersonModel> person;
  int shelf_mocap = -1;
  Vec3 shelf_from = Vec3::Zero(), shelf_to = Vec3::Zero();
  double shelf_t0 = 0.0, shelf_duration = 0.0;
  std::size_t shelf_next_move = 0;
  // Microphone.
  std::vector<std::int16_t> mic;  // ring buffer
  std::size_t mic_write = 0, mic_read = 0;
  FastNoise mic_noise;
  double mic_sigma = 95.0;
  const std::vector<std::int16_t>* playing = nullptr;
  std::size_t play_pos = 0;
  double mic_accum = 0.0;
  std::size_t audio_read = 0;      // next spoken event to play
  std::size_t utterance_read = 0;  // next spoken event to report
  bool speech_audio = false;
  // Robot speech output (robot::Robot::say): a ring of fixed-size records, no allocation.
  struct SpeechRecord {
    double time = 0.0;
    std::array<char, 128> text{};
  };
  std::array<SpeechRecord, 32> said{};
  std::size_t said_total = 0;
  double speaking_until = 0.0;
  std::uint64_t state_sequence = 0;
  std::int64_t last_state_step = -1;
  std::size_t audio_chunk_read = 0;  // microphone read position of the robot interface
  std::vector<HeardSpeech> pending_utterances;

  Impl(const body::RobotModel& m, const Scenario& s, const SimParams& p)
      : scenario(s),
        params(p),
        model(checkedModel(m)),
        data(model),
        q29(VecX::Zero(static_cast<Eigen::Index>(body::kJointCount))),
        world(model, scenario, params),
        ctrl_params(makeControllerParams(p)),
        controller(ctrl_params),
        safety(safety::SafetyMonitorParams{}),
        sea(ctrl_params, p.drive),
        image_noise(s.seed * 0x9E37u + 11u),
        mic_noise(s.seed * 0x85EBu + 13u) {
    validateParams(p);
    dt = 1.0 / p.physics_rate_hz;
    dt_ns = static_cast<std::int64_t>(std::llround(1e9 / p.physics_rate_hz));
    intrinsics = p.eye_intrinsics.scaled(static_cast<double>(p.image_width) / p.eye_intrinsics.width);
    intrinsics.width = p.image_width;
    intrinsics.height = p.image_height;
    mjModel* mm = world.m();
    for (const body::JointInfo& J : model.joints()) {
      if (!J.isMimic()) continue;
      const int jid = mj_name2id(mm, mjOBJ_JOINT, J.name.c_str());
      if (jid < 0) continue;
      mimics.push_back(MimicJoint{mm->jnt_qposadr[jid], static_cast<std::size_t>(J.master), J.multiplier, J.offset});
    }
    head_body = world.bodyOrMinus1("head_link");
    arm_jacobian.setZero(6, static_cast<Eigen::Index>(body::kArmDof));
    arm_chain[0] = &model.armChain(body::Side::right);
    arm_chain[1] = &model.armChain(body::Side::left);
    for (int side = 0; side < 2; ++side) {
      nominal_arm_speed[static_cast<std::size_t>(side)] =
          safety::SafetyMonitor::nominalArmSpeeds(static_cast<body::Side>(side), ctrl_params);
    }
    for (int e = 0; e < 2; ++e) {
      eyes[e].camera = world.camera(detail::kEyeCamera[e]);
      eyes[e].link = world.body(e == 0 ? "right_camera" : "left_camera");
      eyes[e].rgb.assign(static_cast<std::size_t>(p.image_width * p.image_height * 3), 0);
    }
    shelf_mocap = world.mocapOf(world.bodyOrMinus1(detail::kShelfBody));
    forces.reserve(16);
    speech_audio = p.speech_audio && detail::speechSynthesisAvailable();
    // Microphone noise floor: a nominal speech level (RMS 3000) over the person's SNR.
    mic_sigma = 3000.0 / std::pow(10.0, s.person.speech_noise_db / 20.0);
    mic.assign(static_cast<std::size_t>(p.microphone_rate_hz * 30.0), 0);  // 30 s ring
    pending_utterances.reserve(64);

    // Initial posture.
    JointArray<double> q0{};
    for (const auto& [name, angle] : s.robot.initial_posture) {
      const auto j = body::jointFromName(name);
      if (j) q0[body::index(*j)] = angle;
    }
    setPosture(q0);

    person = std::make_unique<detail::PersonModel>(world, scenario, s.seed * 0x2545u + 7u);
    if (speech_audio) {
      person->synthesise = synthCallback;
      // Texts enqueued by the constructor's script need audio too.
      for (int i = 0; static_cast<std::size_t>(i) < person->audio().size(); ++i) {
        person->audio()[static_cast<std::size_t>(i)] = detail::synthesiseSpeech(person->text(i));
      }
    }
    mj_forward(mm, world.d());
    measure();
  }

  static actuation::JointControllerParams makeControllerParams(const SimParams& p) {
    actuation::JointControllerParams c = actuation::domoJointControllerParams();
    c.rate_hz = p.physics_rate_hz;
    return c;
  }

  static void validateParams(const SimParams& p) {
    auto bad = [](const char* field, const char* why) {
      throw std::invalid_argument(std::string("SimParams: ") + field + ": " + why);
    };
    if (!(p.physics_rate_hz >= 100.0 && p.physics_rate_hz <= 10000.0)) bad("physics_rate_hz", "must be in [100, 10000]");
    if (!(p.camera_rate_hz > 0.0 && p.camera_rate_hz <= p.physics_rate_hz)) bad("camera_rate_hz", "must be in (0, physics_rate_hz]");
    if (p.image_width <= 0 || p.image_height <= 0) bad("image_width/height", "must be > 0");
    if (p.image_width * p.eye_intrinsics.height != p.image_height * p.eye_intrinsics.width) {
      bad("image_width/height", "must have the aspect ratio of eye_intrinsics");
    }
    if (p.external_width <= 0 || p.external_height <= 0) bad("external_width/height", "must be > 0");
    if (!(p.image_noise_stddev >= 0.0)) bad("image_noise_stddev", "must be >= 0");
  }

  void setPosture(const JointArray<double>& q) {
    mjModel* m = world.m();
    mjData* d = world.d();
    for (std::size_t j = 0; j < body::kJointCount; ++j) {
      d->qpos[world.jointQpos()[j]] = q[j];
      d->qvel[world.jointDof()[j]] = 0.0;
    }
    for (const MimicJoint& mj : mimics) d->qpos[mj.qpos] = mj.multiplier * q[mj.master] + mj.offset;
    mj_forward(m, d);
    computeGravity();
    for (std::size_t j = 0; j < body::kJointCount; ++j) {
      // The spring holds the joint against gravity: k (θm − θ) = G(Θ), the holding torque.
      sea.place(j, q[j], gravity[j]);
      commands[j] = JointCommand{q[j], 0.0, 0.0, actuation::JointMode::zero_force};
    }
    controller.reset();
    measure();
  }

  void measure() noexcept {
    const mjData* d = world.d();
    for (std::size_t j = 0; j < body::kJointCount; ++j) {
      const double q = d->qpos[world.jointQpos()[j]];
      meas[j].angle = q;
      meas[j].velocity = d->qvel[world.jointDof()[j]];
      meas[j].spring_torque = sea.springTorque(j, q);
    }
  }

  void computeGravity() noexcept {
    const mjData* d = world.d();
    for (std::size_t j = 0; j < body::kJointCount; ++j) q29[static_cast<Eigen::Index>(j)] = d->qpos[world.jointQpos()[j]];
    body::forwardKinematics(model, data, q29);
    const VecX& hold = body::computeGravityTorques(model, data);  // ∂U/∂Θ, the holding torque
    for (std::size_t j = 0; j < body::kJointCount; ++j) {
      gravity[j] = hold[static_cast<Eigen::Index>(j)];  // actuation takes the holding torque G (gravity_compensation.hpp)
    }
  }

  double time() const noexcept { return static_cast<double>(steps) * dt; }

  void tick() noexcept {
    mjModel* m = world.m();
    mjData* d = world.d();
    const double t = time();
    // World scripting: external forces, shelf motion, the person.
    mju_zero(d->xfrc_applied, 6 * m->nbody);
    for (const ExternalForce& f : forces) {
      if (f.body < 0) continue;
      mjtNum* x = d->xfrc_applied + 6 * f.body;
      const Vec3 com(d->xipos[3 * f.body], d->xipos[3 * f.body + 1], d->xipos[3 * f.body + 2]);
      const Vec3 tq = (f.point - com).cross(f.force);
      for (int i = 0; i < 3; ++i) {
        x[i] += f.force[i];
        x[3 + i] += tq[i];
      }
    }
    updateShelf(t);
    measure();
    person->update(t, dt, meas);
    // DSP layer (§5.1): safety monitor, then the joint controller of Eq. 4.2-4.4, on G(Θ).
    computeGravity();  // forward kinematics of this tick's posture, then G(Θ)
    if (params.run_safety_monitor && params.hic_speed_limit && steps % 10 == 0) updateSpeedLimits();
    if (params.run_safety_monitor) {
      watchdog_expired = safety.filter(t, commands, filtered);
    } else {
      filtered = commands;
      watchdog_expired = false;
    }
    controller.step(filtered, meas, gravity, out);
    // Physical layer: spring torques on the SEA joints, motor torques on the stiff joints.
    for (std::size_t j = 0; j < body::kJointCount; ++j) {
      const int dof = world.jointDof()[j];
      if (sea.joint(j).is_sea) {
        const double tau_s = meas[j].spring_torque;
        d->qfrc_applied[dof] = tau_s;
        sea.integrate(j, out[j].motor_command, tau_s, dt);
      } else {
        d->qfrc_applied[dof] = out[j].motor_command;
      }
    }
    mj_step(m, d);
    if (d->warning[mjWARN_BADQACC].number != bad_qacc_seen) {
      // MuJoCo reset the state; relax the motors onto the reset posture so the springs do not snap.
      bad_qacc_seen = d->warning[mjWARN_BADQACC].number;
      ++instabilities;
      for (std::size_t j = 0; j < body::kJointCount; ++j) sea.place(j, d->qpos[world.jointQpos()[j]], 0.0);
      controller.reset();
    }
    ++steps;
    measure();  // what the DSPs will sample at the next tick (and what jointState() reports)
    if (speech_audio) recordMicrophone(t);
    if (params.render_eyes) {
      const double frame_time = static_cast<double>(next_frame) / params.camera_rate_hz;
      if (time() + 1e-9 >= frame_time) {
        captureEyes();
        ++next_frame;
      }
    }
  }

  /// §4.6.1: joint speed limits that keep each hand below the HIC-derived hand speed (0.84 m/s),
  /// from the arm's position Jacobian at the current posture; 100 Hz, written into the DSP controller.
  /// Needs the forward kinematics of computeGravity() (this tick's posture).
  void updateSpeedLimits() noexcept {
    for (int side = 0; side < 2; ++side) {
      const body::Side s = static_cast<body::Side>(side);
      body::chainJacobian(model, data, *arm_chain[static_cast<std::size_t>(side)], arm_jacobian);
      const safety::ArmJacobian Jp = arm_jacobian.topRows<3>();
      const safety::ArmVector limits = safety.armSpeedLimits(Jp, nominal_arm_speed[static_cast<std::size_t>(side)]);
      safety::SafetyMonitor::applyArmSpeedLimits(s, limits, controller);
    }
  }

  void updateShelf(double t) noexcept {
    if (shelf_mocap < 0) return;
    const auto& moves = scenario.shelf.moves;
    if (shelf_next_move < moves.size() && t >= moves[shelf_next_move].time) {
      shelf_from = currentShelfPosition();
      shelf_to = moves[shelf_next_move].position;
      shelf_t0 = t;
      shelf_duration = moves[shelf_next_move].duration;
      ++shelf_next_move;
    }
    if (shelf_duration > 0.0) {
      const double s = std::clamp((t - shelf_t0) / shelf_duration, 0.0, 1.0);
      const Vec3 p = shelf_from + s * (shelf_to - shelf_from);
      mjtNum* mp = world.d()->mocap_pos + 3 * shelf_mocap;
      mp[0] = p.x();
      mp[1] = p.y();
      mp[2] = p.z();
      if (s >= 1.0) shelf_duration = 0.0;
    }
  }

  Vec3 currentShelfPosition() const noexcept {
    const mjtNum* mp = world.d()->mocap_pos + 3 * shelf_mocap;
    return Vec3(mp[0], mp[1], mp[2]);
  }

  void ensureRenderer() {
    if (!renderer) renderer = std::make_unique<detail::Renderer>(world.m(), params.shadows);
  }

  void captureEyes() noexcept {
    if (!renderer) return;  // created by the owner (SimRobot) before the first due frame
    for (int e = 0; e < 2; ++e) renderEyeInto(e, eyes[e]);
  }

  void renderEyeInto(int e, EyeBuffer& b) noexcept {
    mjModel* m = world.m();
    mjData* d = world.d();
    if (!renderer->render(m, d, b.camera, params.image_width, params.image_height, b.rgb.data())) return;
    if (params.image_noise_stddev > 0.0) {
      const double s = params.image_noise_stddev;
      for (std::uint8_t& px : b.rgb) {
        const double v = px + s * image_noise.gaussian();
        px = static_cast<std::uint8_t>(v < 0 ? 0 : (v > 255 ? 255 : v + 0.5));
      }
    }
    b.stamp = time();
    b.T_W_C = world.bodyPose(b.link);
    b.index = next_frame;
    (void)e;
  }

  /// Fills a frame from an eye buffer; reuses f.image when it has the right size and type.
  void frameInto(const EyeBuffer& b, int e, CameraFrame& f) const {
    f.stamp = b.stamp;
    f.index = b.index;
    f.eye = static_cast<Eye>(e);
    f.T_W_C = b.T_W_C;
    f.intrinsics = intrinsics;
    const cv::Mat rgb(params.image_height, params.image_width, CV_8UC3, const_cast<std::uint8_t*>(b.rgb.data()));
    f.image.create(params.image_height, params.image_width, CV_8UC3);
    cv::cvtColor(rgb, f.image, cv::COLOR_RGB2BGR);
  }
  CameraFrame frameFrom(const EyeBuffer& b, int e) const {
    CameraFrame f;
    frameInto(b, e, f);
    return f;
  }

  void recordMicrophone(double t) noexcept {
    // Start playing newly spoken utterances.
    const std::size_t total = person->spokenTotal();
    if (total > audio_read + 64) audio_read = total - 64;
    if (audio_read < total) {
      const detail::SpokenEvent& ev = person->spoken(audio_read);
      if (t >= ev.time) {
        playing = person->audioFor(ev.text_index);
        play_pos = 0;
        ++audio_read;
      }
    }
    mic_accum += params.microphone_rate_hz * dt;
    while (mic_accum >= 1.0) {
      mic_accum -= 1.0;
      double v = mic_sigma * mic_noise.gaussian();
      if (playing && play_pos < playing->size()) {
        v += (*playing)[play_pos++];
      } else {
        playing = nullptr;
      }
      mic[mic_write % mic.size()] = static_cast<std::int16_t>(std::clamp(v, -32768.0, 32767.0));
      ++mic_write;
    }
  }

  Iso3 bodyPose(const std::string& name) const { return world.bodyPose(world.body(name)); }

  const detail::ObjectIds& object(const std::string& name) const {
    const detail::ObjectIds* o = world.object(name);
    if (!o) throw std::out_of_range("domo::sim: no object named '" + name + "'");
    return *o;
  }

  void collectUtterances() {
    const std::size_t total = person->spokenTotal();
    if (total > utterance_read + 64) utterance_read = total - 64;
    for (; utterance_read < total; ++utterance_read) {
      const detail::SpokenEvent& ev = person->spoken(utterance_read);
      pending_utterances.push_back(HeardSpeech{ev.time, person->text(ev.text_index)});
    }
  }
};

// ------------------------------------------------------------------------------------------------

SimRobot::SimRobot(const Scenario& scenario, const SimParams& params)
    : SimRobot(body::RobotModel::loadDefault(), scenario, params) {}

SimRobot::SimRobot(const body::RobotModel& model, const Scenario& scenario, const SimParams& params)
    : robot::Robot(robot::CommandLimits::fromModel(model)),
      impl_(std::make_unique<Impl>(model, scenario, params)),
      person_(impl_->person.get()) {
  if (params.render_eyes) impl_->ensureRenderer();
}

SimRobot::~SimRobot() = default;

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

Status SimRobot::doCommand(const robot::RobotCommand& cmd) noexcept {
  for (std::size_t j = 0; j < body::kJointCount; ++j) {
    if ((cmd.mask >> j) & 1u) impl_->commands[j] = cmd.joints[j];
  }
  impl_->safety.commandReceived(impl_->time());
  return Status::ok;
}

Status SimRobot::doReadState(robot::RobotState& out) noexcept {
  Impl& I = *impl_;
  const bool fresh = I.steps != I.last_state_step;
  if (fresh) {
    I.last_state_step = I.steps;
    ++I.state_sequence;
  }
  out.stamp = I.time();
  out.sequence = I.state_sequence;
  for (std::size_t j = 0; j < body::kJointCount; ++j) {
    const auto k = static_cast<Eigen::Index>(j);
    out.angle[k] = I.meas[j].angle;
    out.velocity[k] = I.meas[j].velocity;
    out.torque[k] = I.meas[j].spring_torque;
  }
  out.head_gyro = headGyro();
  out.zero_force_watchdog = I.watchdog_expired;
  return fresh ? Status::ok : Status::stale;
}

Status SimRobot::doGrabFrame(Eye eye, CameraFrame& out) {
  const int e = static_cast<int>(eye);
  if (impl_->eyes[e].index < 0) return Status::no_estimate;
  impl_->frameInto(impl_->eyes[e], e, out);
  return Status::ok;
}

Status SimRobot::doGrabStereo(robot::StereoFrame& out) {
  // Both eyes are rendered from the same physics state, so the latest pair is synchronised.
  if (impl_->eyes[0].index < 0 || impl_->eyes[1].index < 0) return Status::no_estimate;
  impl_->frameInto(impl_->eyes[0], 0, out.right);
  impl_->frameInto(impl_->eyes[1], 1, out.left);
  return Status::ok;
}

Status SimRobot::doReadAudio(robot::AudioChunk& out) noexcept {
  Impl& I = *impl_;
  out.sample_rate = static_cast<int>(I.params.microphone_rate_hz);
  out.count = 0;
  if (!I.speech_audio) return Status::no_estimate;
  if (I.mic_write - I.audio_chunk_read > I.mic.size()) I.audio_chunk_read = I.mic_write - I.mic.size();
  out.stamp = I.time() - static_cast<double>(I.mic_write - I.audio_chunk_read) / I.params.microphone_rate_hz;
  while (out.count < robot::AudioChunk::kCapacity && I.audio_chunk_read < I.mic_write) {
    out.samples[out.count++] = I.mic[I.audio_chunk_read++ % I.mic.size()];
  }
  return Status::ok;
}

Status SimRobot::doSay(std::string_view utterance) noexcept {
  Impl& I = *impl_;
  Impl::SpeechRecord& r = I.said[I.said_total % I.said.size()];
  r.time = I.time();
  const std::size_t n = std::min(utterance.size(), r.text.size() - 1);
  for (std::size_t i = 0; i < n; ++i) r.text[i] = utterance[i];
  r.text[n] = '\0';
  ++I.said_total;
  int words = 1;
  for (char c : utterance) words += c == ' ';
  I.speaking_until = I.time() + 0.35 * words;  // about 0.35 s per word
  return Status::ok;
}

bool SimRobot::doSpeaking() const noexcept { return impl_->time() < impl_->speaking_until; }

std::vector<RobotSpeech> SimRobot::robotSpeech() const {
  std::vector<RobotSpeech> out;
  const Impl& I = *impl_;
  const std::size_t first = I.said_total > I.said.size() ? I.said_total - I.said.size() : 0;
  for (std::size_t i = first; i < I.said_total; ++i) {
    const Impl::SpeechRecord& r = I.said[i % I.said.size()];
    out.push_back(RobotSpeech{r.time, std::string(r.text.data())});
  }
  return out;
}
const JointArray<JointCommand>& SimRobot::commands() const noexcept { return impl_->commands; }

std::int64_t SimRobot::timeNs() const noexcept { return impl_->steps * impl_->dt_ns; }
double SimRobot::time() const noexcept { return impl_->time(); }
const JointArray<JointMeasurement>& SimRobot::measurements() const noexcept { return impl_->meas; }
const JointArray<JointOutput>& SimRobot::controllerOutputs() const noexcept { return impl_->out; }
const JointArray<double>& SimRobot::gravityTorques() const noexcept { return impl_->gravity; }

SimJointState SimRobot::jointState(body::Joint joint) const noexcept {
  const std::size_t j = body::index(joint);
  SimJointState s;
  s.angle = impl_->meas[j].angle;
  s.velocity = impl_->meas[j].velocity;
  s.spring_torque = impl_->meas[j].spring_torque;
  const detail::SeaJoint& m = impl_->sea.joint(j);
  s.motor_angle = m.is_sea ? m.angle : s.angle;
  s.motor_velocity = m.is_sea ? m.velocity : s.velocity;
  s.desired_torque = impl_->out[j].desired_torque;
  s.motor_command = impl_->out[j].motor_command;
  s.status = impl_->out[j].status.bits;
  return s;
}

Vec3 SimRobot::headGyro() const noexcept {
  if (impl_->head_body < 0) return Vec3::Zero();
  mjtNum v[6];
  mj_objectVelocity(impl_->world.m(), impl_->world.d(), mjOBJ_BODY, impl_->head_body, v, 1);
  return Vec3(v[0], v[1], v[2]);
}

bool SimRobot::watchdogExpired() const noexcept { return impl_->watchdog_expired; }
std::size_t SimRobot::instabilityCount() const noexcept { return impl_->instabilities; }
int SimRobot::contactCount() const noexcept { return impl_->world.d()->ncon; }

void SimRobot::step() noexcept { impl_->tick(); }

void SimRobot::advance(std::int64_t t_ns, std::int64_t dt_ns) noexcept {
  // Step until the simulated time reaches t_ns + dt_ns (whole physics steps).
  const std::int64_t end = t_ns + dt_ns;
  while (timeNs() + impl_->dt_ns / 2 < end) impl_->tick();
}

void SimRobot::run(double seconds) noexcept {
  const std::int64_t n = static_cast<std::int64_t>(std::llround(seconds / impl_->dt));
  for (std::int64_t i = 0; i < n; ++i) impl_->tick();
}

double SimRobot::dt() const noexcept { return impl_->dt; }

vision::CameraIntrinsics SimRobot::eyeIntrinsics() const { return impl_->intrinsics; }

CameraFrame SimRobot::latestFrame(Eye eye) const {
  const int e = static_cast<int>(eye);
  return impl_->frameFrom(impl_->eyes[e], e);
}

std::int64_t SimRobot::latestFrameIndex(Eye eye) const noexcept { return impl_->eyes[static_cast<int>(eye)].index; }

CameraFrame SimRobot::renderEye(Eye eye) {
  impl_->ensureRenderer();
  const int e = static_cast<int>(eye);
  EyeBuffer b;
  b.camera = impl_->eyes[e].camera;
  b.link = impl_->eyes[e].link;
  b.rgb.assign(impl_->eyes[e].rgb.size(), 0);
  mj_forward(impl_->world.m(), impl_->world.d());
  impl_->renderEyeInto(e, b);
  b.index = -1;
  return impl_->frameFrom(b, e);
}

cv::Mat SimRobot::renderExternal() {
  impl_->ensureRenderer();
  const SimParams& p = impl_->params;
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(p.external_width * p.external_height * 3));
  const int cam = impl_->world.camera(detail::kExternalCamera);
  impl_->renderer->render(impl_->world.m(), impl_->world.d(), cam, p.external_width, p.external_height, rgb.data());
  cv::Mat out;
  cv::cvtColor(cv::Mat(p.external_height, p.external_width, CV_8UC3, rgb.data()), out, cv::COLOR_RGB2BGR);
  return out;
}

Iso3 SimRobot::cameraPose(Eye eye) const noexcept {
  return impl_->world.bodyPose(impl_->eyes[static_cast<int>(eye)].link);
}

const Scenario& SimRobot::scenario() const noexcept { return impl_->scenario; }
const SimParams& SimRobot::params() const noexcept { return impl_->params; }
const body::RobotModel& SimRobot::robotModel() const noexcept { return impl_->model; }

Iso3 SimRobot::bodyPose(const std::string& name) const { return impl_->bodyPose(name); }

Iso3 SimRobot::objectPose(const std::string& object) const {
  return impl_->world.bodyPose(impl_->object(object).body);
}

Vec3 SimRobot::objectVelocity(const std::string& object) const {
  const detail::ObjectIds& o = impl_->object(object);
  const mjtNum* v = impl_->world.d()->qvel + o.dof;
  return Vec3(v[0], v[1], v[2]);
}

void SimRobot::setObjectPose(const std::string& object, const Iso3& T) {
  const detail::ObjectIds& o = impl_->object(object);
  mjData* d = impl_->world.d();
  const Quat q(T.rotation());
  mjtNum* p = d->qpos + o.qpos;
  p[0] = T.translation().x();
  p[1] = T.translation().y();
  p[2] = T.translation().z();
  p[3] = q.w();
  p[4] = q.x();
  p[5] = q.y();
  p[6] = q.z();
  for (int i = 0; i < 6; ++i) d->qvel[o.dof + i] = 0.0;
  mj_forward(impl_->world.m(), d);
}

Vec3 SimRobot::objectFeaturePoint(const std::string& object) const {
  const detail::ObjectIds& o = impl_->object(object);
  return impl_->world.bodyPose(o.body) * detail::objectFeaturePoint(o.spec);
}

Iso3 SimRobot::handPose(body::Side side) const noexcept {
  return impl_->world.bodyPose(impl_->world.handFrameBody(static_cast<int>(side)));
}

Vec3 SimRobot::graspPoint(body::Side side, double radius) const noexcept {
  const int s = static_cast<int>(side);
  return impl_->world.bodyPose(impl_->world.palmBody(s)) * impl_->world.graspPointInPalm(s, radius);
}

bool SimRobot::objectInHand(const std::string& object, body::Side side, int min_links) const {
  const detail::ObjectIds& o = impl_->object(object);
  const mjModel* m = impl_->world.m();
  const mjData* d = impl_->world.d();
  const int s = static_cast<int>(side);
  std::vector<int> bodies;
  for (int c = 0; c < d->ncon; ++c) {
    const int g1 = d->contact[c].geom1, g2 = d->contact[c].geom2;
    int hg = -1;
    if (m->geom_bodyid[g1] == o.body && impl_->world.isHandGeom(s, g2)) hg = g2;
    if (m->geom_bodyid[g2] == o.body && impl_->world.isHandGeom(s, g1)) hg = g1;
    if (hg < 0) continue;
    const int b = m->geom_bodyid[hg];
    if (std::find(bodies.begin(), bodies.end(), b) == bodies.end()) bodies.push_back(b);
  }
  return static_cast<int>(bodies.size()) >= min_links;
}

void SimRobot::fixObjectToPalm(const std::string& object, body::Side side, bool fixed) {
  const detail::ObjectIds& o = impl_->object(object);
  const int eq = o.palm_fix[static_cast<std::size_t>(side)];
  if (fixed) {
    mj_forward(impl_->world.m(), impl_->world.d());
    impl_->world.activateWeld(eq);
  } else {
    impl_->world.deactivateWeld(eq);
  }
}

void SimRobot::applyExternalForce(const std::string& body, const Vec3& force_W, const Vec3& point_W) {
  impl_->forces.push_back(ExternalForce{impl_->world.body(body), force_W, point_W});
}
void SimRobot::clearExternalForces() { impl_->forces.clear(); }

void SimRobot::moveShelf(const Vec3& position, double duration) {
  if (impl_->shelf_mocap < 0) throw std::logic_error("domo::sim: the scenario has no shelf");
  impl_->shelf_from = impl_->currentShelfPosition();
  impl_->shelf_to = position;
  impl_->shelf_t0 = impl_->time();
  impl_->shelf_duration = std::max(duration, impl_->dt);
}

std::array<Vec3, 2> SimRobot::fiducialPositions() const {
  std::array<Vec3, 2> p{};
  for (int i = 0; i < 2; ++i) {
    const int g = impl_->world.geom("shelf_fiducial_" + std::to_string(i));
    const mjtNum* x = impl_->world.d()->geom_xpos + 3 * g;
    p[static_cast<std::size_t>(i)] = Vec3(x[0], x[1], x[2]);
  }
  return p;
}

void SimRobot::setPosture(const JointArray<double>& angles) { impl_->setPosture(angles); }

SimPerson& SimRobot::person() noexcept { return person_; }

std::vector<HeardSpeech> SimRobot::takeUtterances() {
  impl_->collectUtterances();
  std::vector<HeardSpeech> out;
  out.swap(impl_->pending_utterances);
  impl_->pending_utterances.reserve(64);
  return out;
}

std::size_t SimRobot::readMicrophone(std::int16_t* out, std::size_t max_samples) {
  Impl& I = *impl_;
  if (I.mic_write - I.mic_read > I.mic.size()) I.mic_read = I.mic_write - I.mic.size();  // overrun: drop oldest
  std::size_t n = 0;
  while (n < max_samples && I.mic_read < I.mic_write) out[n++] = I.mic[I.mic_read++ % I.mic.size()];
  return n;
}

bool SimRobot::speechAudioEnabled() const noexcept { return impl_->speech_audio; }

std::string SimRobot::stateJson() const {
  using nlohmann::json;
  const Impl& I = *impl_;
  json j;
  j["t"] = I.time();
  json joints = json::object();
  for (std::size_t k = 0; k < body::kJointCount; ++k) {
    const detail::SeaJoint& s = I.sea.joint(k);
    json jj = json::array({I.meas[k].angle, I.meas[k].velocity, I.meas[k].spring_torque,
                           s.is_sea ? s.angle : I.meas[k].angle, I.out[k].motor_command});
    joints[std::string(body::kJointNames[k])] = jj;
  }
  j["joints"] = joints;  // [angle, velocity, spring torque, motor angle, motor command]
  json objects = json::object();
  for (const detail::ObjectIds& o : I.world.objects()) {
    const mjtNum* q = I.world.d()->qpos + o.qpos;
    objects[o.name] = json::array({q[0], q[1], q[2], q[3], q[4], q[5], q[6]});
  }
  j["objects"] = objects;  // [x, y, z, qw, qx, qy, qz]
  const detail::PersonModel& p = *I.person;
  const Vec3 head = p.headPosition();
  j["person"] = {{"action", p.currentName()},
                 {"head", {head.x(), head.y(), head.z()}},
                 {"right_hand", {p.handPosition(0).x(), p.handPosition(0).y(), p.handPosition(0).z()}},
                 {"left_hand", {p.handPosition(1).x(), p.handPosition(1).y(), p.handPosition(1).z()}},
                 {"holding", {p.holdingObject(0) >= 0 ? p.objectName(p.holdingObject(0)) : "",
                              p.holdingObject(1) >= 0 ? p.objectName(p.holdingObject(1)) : ""}}};
  j["watchdog_expired"] = I.watchdog_expired;
  j["contacts"] = I.world.d()->ncon;
  j["constraints"] = I.world.d()->nefc;
  return j.dump();
}

const std::string& SimRobot::mjcf() const noexcept { return impl_->world.xml(); }

SimRobot::ModelJoint SimRobot::modelJoint(const std::string& joint) const {
  const mjModel* m = impl_->world.m();
  const mjData* d = impl_->world.d();
  const int j = mj_name2id(m, mjOBJ_JOINT, joint.c_str());
  if (j < 0) throw std::out_of_range("domo::sim: no joint named '" + joint + "'");
  ModelJoint out;
  out.axis_W = Vec3(d->xaxis[3 * j], d->xaxis[3 * j + 1], d->xaxis[3 * j + 2]);
  out.anchor_W = Vec3(d->xanchor[3 * j], d->xanchor[3 * j + 1], d->xanchor[3 * j + 2]);
  out.limited = m->jnt_limited[j] != 0;
  out.lower = m->jnt_range[2 * j];
  out.upper = m->jnt_range[2 * j + 1];
  out.armature = m->dof_armature[m->jnt_dofadr[j]];
  return out;
}

double SimRobot::modelBodyMass(const std::string& body) const {
  return impl_->world.m()->body_mass[impl_->world.body(body)];
}

std::size_t SimRobot::mujocoWarnings() noexcept { return detail::mujocoWarningCount(); }

// ---- SimPerson facade ----

void SimPerson::enqueue(const PersonAction& a) { impl_->enqueue(a); }
void SimPerson::clear() { impl_->clear(); }
bool SimPerson::idle() const noexcept { return impl_->idle(); }
std::string SimPerson::currentAction() const { return impl_->currentName(); }
int SimPerson::currentIndex() const noexcept { return impl_->currentIndex(); }
int SimPerson::finishedCount() const noexcept { return impl_->finished(); }
int SimPerson::failedCount() const noexcept { return impl_->failed(); }
Vec3 SimPerson::headPosition() const noexcept { return impl_->headPosition(); }
Vec3 SimPerson::faceNormal() const noexcept { return impl_->faceNormal(); }
double SimPerson::headWidth() const noexcept { return impl_->headWidth(); }
Vec3 SimPerson::handPosition(int hand) const noexcept { return impl_->handPosition(hand); }
Vec3 SimPerson::feetPosition() const noexcept { return impl_->feet(); }
std::string SimPerson::holding(int hand) const {
  const int o = impl_->holdingObject(hand);
  return o >= 0 ? impl_->objectName(o) : std::string();
}
double SimPerson::lastHandOverError() const noexcept { return impl_->lastHandOverError(); }

}  // namespace domo::sim
