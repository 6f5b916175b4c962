#pragma once
// ContactDetect (thesis §7.2): detecting that the arm touched the world from its proprioceptive
// state alone, without localising the contact. Two detectors:
//
//  * the motion detector (§7.2.1): at low stiffness a contact force becomes hand motion. g_v(Kps)
//    is the learned maximum hand speed the arm produces by itself at stiffness Kps (an SVR fitted
//    to the ramp experiment of Fig. 7-1: targets 0.5 m apart every 3 s while Kps is ramped from 1
//    to 0, and random reaches, the largest speed per Kps bin); contact when ‖JΘ̇‖ − g_v(Kps) >
//    threshold. Detections are ignored for Kps > 0.5, where the arm's own motion is too fast to
//    tell from a disturbance;
//  * the force detector (§7.2.2): the sensed SEA torques are compared with the prediction of a
//    simplified dynamic model, τ_dyn = M(Θ)Θ̈ + G(Θ) (V(Θ, Θ̇) = 0, point masses). Per joint, two
//    histograms of the error e = τ_dyn − τ_sense learned offline, during free reaching and during
//    reaching with contact (Fig. 7-4), tell an error due to contact from one due to unmodelled
//    reaching dynamics; only the shoulder pitch and yaw signal contact (where, in the thesis's data
//    as in ours, the two distributions differ).
//
// The thesis chooses the detector by the commanded stiffness (motion below 0.5, force above). Ours
// runs the force detector at every stiffness by default (ContactDetectParams::force_min_stiffness
// = 0), because on the simulated arm the arm's own hand speed, and so the learned g_v, stays near
// the HIC-derived hand speed limit down to very low stiffness (docs/experiments/contact_detect.md):
// the motion detector alone feels pushes of about 10 N and more at Kps 0.2 and would miss a gentle
// hand-over; set it to 0.5 for the thesis's exclusive choice.
//
// Everything after construction is noexcept and allocation-free (100 Hz). Models come from
// data/learning/ (written by examples/train_contact.cpp on the simulated robot).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "domo/body/arm_model.hpp"
#include "domo/core/status.hpp"
#include "domo/learning/support_vector_regressor.hpp"

namespace domo::learning {

using ArmVec = body::ArmModel::ArmVec;

/// ‖J_v Θ̇‖: the speed of the hand frame's origin (§7.2.1), from the arm's joint angles and rates.
double handSpeed(const body::ArmModel& arm, const ArmVec& q, const ArmVec& qd) noexcept;

// --- the motion detector (§7.2.1) ----------------------------------------------------------------

struct ContactMotionParams {
  double threshold = 0.04;  // m/s: contact when ‖JΘ̇‖ − g_v(Kps) exceeds this (ours; the thesis gives no value)
  double max_stiffness = 0.5;  // detections are ignored for Kps above this (§7.2.1)
};

struct ContactMotionResult {
  Status status = Status::no_estimate;  // ok; invalid_input for a non-finite speed or Kps ∉ [0, 1]
  bool active = false;                  // Kps ≤ max_stiffness: the detector may signal
  bool contact = false;                 // active and excess > threshold
  double speed = 0.0;                   // ‖JΘ̇‖, m/s
  double expected = 0.0;                // g_v(Kps), m/s
  double excess = 0.0;                  // speed − expected, m/s
};

class ContactMotionDetector {
 public:
  /// g_v must take one input (Kps); throws std::invalid_argument otherwise or for bad params.
  explicit ContactMotionDetector(SupportVectorRegressor g_v, const ContactMotionParams& params = {});
  /// The shipped model, data/learning/contact_gv.json (throws ModelError if it is missing or bad).
  static ContactMotionDetector loadDefault(const ContactMotionParams& params = {});
  static std::string defaultFile() { return "learning/contact_gv.json"; }

  ContactMotionResult update(double hand_speed, double kps) const noexcept;
  /// g_v(Kps), m/s (Kps clamped to [0, 1]).
  double expectedSpeed(double kps) const noexcept;

  const SupportVectorRegressor& model() const noexcept { return g_v_; }
  const ContactMotionParams& params() const noexcept { return params_; }

 private:
  SupportVectorRegressor g_v_;
  ContactMotionParams params_;
};

// --- the force detector (§7.2.2) -----------------------------------------------------------------

/// A histogram of torque-prediction errors e = τ_dyn − τ_sense of one joint (Fig. 7-4).
struct ErrorHistogram {
  double min = -3.0;           // N m, lower edge of the first bin
  double max = 3.0;            // N m, upper edge of the last bin (errors beyond go into the end bins)
  std::vector<double> counts;  // samples per bin

  ErrorHistogram() = default;
  ErrorHistogram(double lo, double hi, int bins) : min(lo), max(hi), counts(static_cast<std::size_t>(bins), 0.0) {}
  int bins() const noexcept { return static_cast<int>(counts.size()); }
  int binOf(double e) const noexcept;
  void add(double e) noexcept;
  double total() const noexcept;
  /// p(e): the bin's share of the samples with add-one smoothing (never 0), per N m.
  double density(double e) const noexcept;
};

/// The learned part of the force detector: per arm joint (arm order) the histograms of free and
/// contact reaching, which joints may signal, and the error magnitude each needs.
struct ContactForceModel {
  std::array<ErrorHistogram, 6> free;     // non-contact reaching (Fig. 7-4 left)
  std::array<ErrorHistogram, 6> contact;  // reaching with contact disturbances (Fig. 7-4 right)
  std::array<bool, 6> signals{true, false, true, false, false, false};  // shoulder pitch and yaw only (§7.2.2)
  std::array<double, 6> threshold{0.5, 0.5, 0.5, 0.5, 0.5, 0.5};        // N m: |e| above this may signal (ours)
  ModelProvenance provenance;

  /// JSON file (format "domo-contact-histograms", version 1).
  void save(const std::string& path) const;
  /// Throws ModelError("<path>", key, problem) for anything malformed or inconsistent.
  static ContactForceModel load(const std::string& path);
  static std::string defaultFile() { return "learning/contact_force.json"; }
};

struct ContactForceParams {
  // s: low-pass on the finite-difference Θ̈ (ours; the thesis notes Θ̈ is hard to measure)
  double acceleration_time_constant = 0.03;
  double error_time_constant = 0.02;        // s: low-pass on e (ours)
  double max_contact_posterior_free = 0.5;  // a joint signals when p(free | e) with equal priors is below this (ours)
};

struct ContactForceResult {
  Status status = Status::no_estimate;  // ok; no_estimate before two samples; invalid_input for bad input
  ArmVec error = ArmVec::Zero();        // e = τ_dyn − τ_sense (filtered, tare removed), N m
  ArmVec tau_dyn = ArmVec::Zero();      // M(Θ)Θ̈ + G(Θ), N m
  std::array<bool, 6>
      joint_contact{};   // per joint: signalling, |e| above its threshold and unlikely as reaching dynamics
  bool contact = false;  // any joint
};

class ContactForceDetector {
 public:
  /// `arm` is copied. Throws std::invalid_argument for histograms without bins or bad params.
  ContactForceDetector(const body::ArmModel& arm, ContactForceModel model, const ContactForceParams& params = {});
  ContactForceDetector(const body::ArmModel&&, ContactForceModel,
                       const ContactForceParams& = {}) = delete;  // referenced

  /// One sample at time t (s): joint angles, rates and sensed SEA torques of the arm.
  ContactForceResult update(const ArmVec& q, const ArmVec& qd, const ArmVec& tau_sensed, double t) noexcept;
  /// Forget the filters (e.g. after a pause in the samples).
  void reset() noexcept;
  /// From now on report e relative to its current value (ours: a held object's weight, which the
  /// body model does not include, would otherwise look like contact).
  void tare() noexcept { tare_ = filtered_error_; }
  void clearTare() noexcept { tare_.setZero(); }
  /// The raw (untared, unfiltered) error of the last sample, for training.
  const ArmVec& rawError() const noexcept { return raw_error_; }

  const ContactForceModel& model() const noexcept { return model_; }
  const ContactForceParams& params() const noexcept { return params_; }

 private:
  const body::ArmModel* arm_;  // not owned: the shared arm model (e.g. a kinematics::ArmKit's)
  ContactForceModel model_;
  ContactForceParams params_;
  bool have_previous_ = false;
  bool have_error_ = false;
  double t_prev_ = 0.0;
  ArmVec qd_prev_ = ArmVec::Zero();
  ArmVec qdd_ = ArmVec::Zero();
  ArmVec raw_error_ = ArmVec::Zero();
  ArmVec filtered_error_ = ArmVec::Zero();
  ArmVec tare_ = ArmVec::Zero();
};

// --- ContactDetect ---------------------------------------------------------------------------------

struct ContactDetectParams {
  double force_min_stiffness = 0.0;  // the force detector signals only for Kps ≥ this (thesis: 0.5; ours 0, see above)
};

enum class ContactSource : std::uint8_t { none, motion, force };

struct ContactResult {
  Status status = Status::no_estimate;  // ok once both detectors have estimates
  bool contact = false;
  ContactSource source = ContactSource::none;  // which detector signalled (motion first)
  ContactMotionResult motion;
  ContactForceResult force;
};

class ContactDetect {
 public:
  ContactDetect(const body::ArmModel& arm, ContactMotionDetector motion, ContactForceDetector force,
                const ContactDetectParams& params = {});
  ContactDetect(const body::ArmModel&&, ContactMotionDetector, ContactForceDetector,
                const ContactDetectParams& = {}) = delete;
  /// The shipped models for one arm (the arm model is referenced: it must outlive the detector).
  static ContactDetect loadDefault(const body::ArmModel& arm, const ContactDetectParams& params = {});
  static ContactDetect loadDefault(const body::ArmModel&&, const ContactDetectParams& = {}) = delete;  // referenced

  /// One sample: arm state, sensed torques, the commanded arm stiffness Kps and the time (s).
  ContactResult update(const ArmVec& q, const ArmVec& qd, const ArmVec& tau_sensed, double kps, double t) noexcept;
  void reset() noexcept { force_.reset(); }
  void tare() noexcept { force_.tare(); }
  void clearTare() noexcept { force_.clearTare(); }

  const ContactMotionDetector& motion() const noexcept { return motion_; }
  const ContactForceDetector& force() const noexcept { return force_; }
  const ContactDetectParams& params() const noexcept { return params_; }

 private:
  const body::ArmModel* arm_;  // not owned: the shared arm model (e.g. a kinematics::ArmKit's)
  ContactMotionDetector motion_;
  ContactForceDetector force_;
  ContactDetectParams params_;
};

}  // namespace domo::learning
