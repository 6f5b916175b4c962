#pragma once
// A synthetic head camera watching a hand on a 2-DOF wrist, with ground truth, for the experiments
// of thesis §9.1.4 and §9.4.2, the tests and the benchmarks. Documented in docs/tip.md:
//   - {C} the head camera (CameraIntrinsics defaults: 320×240, f = 277.1 px);
//   - {W} the wrist base, fixed in {C} (the 11-DOF camera→wrist chain servoed to a fixed pose, §9.1.4):
//     origin at the wrist centre ~0.5 m in front of the camera, x_W the forearm's distal direction;
//   - {H} the hand, origin at the centre of the palm, T_W_H = Rot_x(roll) · Rot_z(pitch) · Trans(palm):
//     roll about the forearm, pitch across it, the palm 9 cm distal of the wrist centre; x_H points
//     along the fingers, a grasped tool extends roughly along +y_H (out of the thumb side of a power
//     grasp);
//   - the wrist is ramped smoothly to random (roll, pitch) within ±60°, sampled at 30 Hz (§9.1.4);
//   - detections: the true projection + 5 px Gaussian noise, or, with probability 0.5 (and always
//     when the tip is out of view), a false detection uniform over the image;
//   - the estimator is given the kinematic *model*: the camera pose perturbed by a rotation and a
//     translation, and offsets on the two wrist joints (the deliberate calibration error).
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "domo/core/random.hpp"
#include "domo/core/se3.hpp"
#include "domo/core/types.hpp"
#include "domo/tip/tip_likelihood.hpp"
#include "domo/vision/pinhole_camera.hpp"

namespace domo::tip::synthetic {

constexpr double kDeg = M_PI / 180.0;

struct WristRigParams {
  vision::CameraIntrinsics camera;                // the head camera
  Vec3 wrist_in_camera = Vec3(0.06, 0.11, 0.52);  // m, origin of {W} (the wrist centre) in {C}
  Vec3 forearm_axis = Vec3(-0.7, -0.1, 0.35);     // x_W in {C}: the forearm's distal direction (normalised)
  Vec3 up_hint = Vec3(0.0, -1.0, -0.25);          // y_W in {C}, orthogonalised against x_W
  Vec3 palm = Vec3(0.09, 0.0, 0.0);               // m, centre of the palm (origin of {H}) in {W}
  double max_angle = 60.0 * kDeg;                 // rad, wrist roll and pitch range (±, §9.1.4)
  double min_ramp = 0.3;                          // s, shortest ramp to a new random wrist target
  double max_ramp = 0.9;                          // s, longest ramp
  double sample_rate = 30.0;                      // Hz, joint angles and images (§9.1.4)
};

/// The difference between the kinematic model given to the estimator and the true chain.
struct CalibrationError {
  double camera_rotation = 3.0 * kDeg;                   // rad, rotation of the modelled camera about camera_axis
  Vec3 camera_axis = Vec3(0.6, -0.8, 0.0);               // rotation axis in {C} (normalised)
  Vec3 camera_translation = Vec3(0.006, -0.004, 0.007);  // m, offset of the modelled camera, in {C}
  double roll_offset = 1.5 * kDeg;                       // rad, error of the wrist roll encoder
  double pitch_offset = -1.5 * kDeg;                     // rad, error of the wrist pitch encoder

  static CalibrationError none() {
    CalibrationError e;
    e.camera_rotation = 0.0;
    e.camera_translation.setZero();
    e.roll_offset = e.pitch_offset = 0.0;
    return e;
  }
};

struct WristSample {
  double time = 0.0;                    // s
  double roll = 0.0, pitch = 0.0;       // rad, true wrist angles
  Iso3 T_C_H = Iso3::Identity();        // true pose of {H} in {C}
  Iso3 T_C_H_model = Iso3::Identity();  // pose the kinematic model reports (with calibration error)
};

/// T_W_H: the wrist's roll about x_W, then its pitch about z, then the palm offset.
inline Iso3 wristToHand(double roll, double pitch, const Vec3& palm) {
  const Mat3 R = rotX(roll) * rotZ(pitch);
  return makeTransform(R, R * palm);
}

class WristRig {
 public:
  explicit WristRig(const WristRigParams& p = {}, const CalibrationError& e = {}) : p_(p), e_(e), camera_(p.camera) {
    const Vec3 x = p.forearm_axis.normalized();
    const Vec3 y = (p.up_hint - p.up_hint.dot(x) * x).normalized();
    Mat3 R;
    R.col(0) = x;
    R.col(1) = y;
    R.col(2) = x.cross(y);
    T_C_W_ = makeTransform(R, p.wrist_in_camera);
    const Iso3 delta = makeTransform(rotationAbout(e.camera_axis, e.camera_rotation), e.camera_translation);
    T_C_W_model_ = delta * T_C_W_;
  }

  const WristRigParams& params() const noexcept { return p_; }
  const CalibrationError& calibrationError() const noexcept { return e_; }
  const vision::PinholeCamera& camera() const noexcept { return camera_; }
  const Iso3& T_C_W() const noexcept { return T_C_W_; }
  const Iso3& T_C_W_model() const noexcept { return T_C_W_model_; }

  WristSample sample(double time, double roll, double pitch) const {
    WristSample s;
    s.time = time;
    s.roll = roll;
    s.pitch = pitch;
    s.T_C_H = T_C_W_ * wristToHand(roll, pitch, p_.palm);
    s.T_C_H_model = T_C_W_model_ * wristToHand(roll + e_.roll_offset, pitch + e_.pitch_offset, p_.palm);
    return s;
  }

  /// §9.1.4: the wrist ramped smoothly (cosine profile) to random targets within ±max_angle,
  /// sampled at sample_rate, starting from (0, 0).
  std::vector<WristSample> ramp(int samples, Rng& rng) const {
    std::vector<WristSample> out;
    out.reserve(static_cast<std::size_t>(std::max(0, samples)));
    double r0 = 0.0, p0 = 0.0, t0 = 0.0;
    double r1 = rng.uniform(-p_.max_angle, p_.max_angle), p1 = rng.uniform(-p_.max_angle, p_.max_angle);
    double dur = rng.uniform(p_.min_ramp, p_.max_ramp);
    for (int k = 0; k < samples; ++k) {
      const double t = k / p_.sample_rate;
      while (t > t0 + dur) {
        t0 += dur;
        r0 = r1;
        p0 = p1;
        r1 = rng.uniform(-p_.max_angle, p_.max_angle);
        p1 = rng.uniform(-p_.max_angle, p_.max_angle);
        dur = rng.uniform(p_.min_ramp, p_.max_ramp);
      }
      const double s = 0.5 - 0.5 * std::cos(M_PI * (t - t0) / dur);
      out.push_back(sample(t, r0 + s * (r1 - r0), p0 + s * (p1 - p0)));
    }
    return out;
  }

  /// The true pixel of a point of {H}, if it is in view.
  std::optional<Vec2> trueProjection(const WristSample& s, const Vec3& x_H) const {
    const auto k = camera_.project(s.T_C_H * x_H);
    if (!k || !camera_.inImage(*k)) return std::nullopt;
    return k;
  }

 private:
  WristRigParams p_;
  CalibrationError e_;
  vision::PinholeCamera camera_;
  Iso3 T_C_W_ = Iso3::Identity();
  Iso3 T_C_W_model_ = Iso3::Identity();
};

struct DetectionNoise {
  double sigma = 5.0;             // px, noise of a true detection
  double outlier_fraction = 0.5;  // probability of a false detection, uniform over the image
};

/// A motion-style detection of x_H in sample s, paired with the *model* configuration.
inline TipObservation detectTip(const WristRig& rig, const WristSample& s, const Vec3& x_H, const DetectionNoise& n,
                                Rng& rng) {
  const auto& k = rig.camera().intrinsics();
  const auto seen = rig.trueProjection(s, x_H);
  TipObservation o;
  o.T_C_H = s.T_C_H_model;
  if (!seen || rng.bernoulli(n.outlier_fraction)) {
    o.pixel = Vec2(rng.uniform(-0.5, k.width - 0.5), rng.uniform(-0.5, k.height - 0.5));
  } else {
    o.pixel = *seen + Vec2(rng.normal(0.0, n.sigma), rng.normal(0.0, n.sigma));
  }
  return o;
}

/// The detections of the §9.4.2 prior experiments: the object's tip, or — when the hand hides it —
/// a fingertip of the robot's own hand (handFeatures()[1]), or a false detection anywhere.
struct PriorDetectionMix {
  double hand = 0.5;             // probability that the detector fires on the hand (the hand hides the tip)
  double false_detection = 0.1;  // probability of a false detection, uniform over the image
  double sigma = 5.0;            // px, noise of the tip and hand detections
};

/// A tool (or grasped object) and the position of its tip in {H}.
struct Tool {
  std::string name;
  Vec3 tip;             // m, in {H}
  double tip_diameter;  // m, size of the (generalised) tip
};

/// The tools of the §9.1.4 experiment (Fig. 9-3), tip positions in {H} (palm centre) for a power
/// grasp.
inline const std::vector<Tool>& thesisTools() {
  static const std::vector<Tool> v{
      {"pen", Vec3(0.000, 0.110, 0.005), 0.004},          {"finger", Vec3(0.075, 0.025, 0.030), 0.018},
      {"pliers", Vec3(0.005, 0.160, 0.020), 0.010},       {"electrical plug", Vec3(0.030, 0.080, 0.030), 0.020},
      {"scissors", Vec3(-0.010, 0.150, -0.020), 0.006},   {"bottle", Vec3(0.000, 0.170, 0.000), 0.030},
      {"hot-glue gun", Vec3(0.100, 0.070, 0.000), 0.008}, {"screwdriver", Vec3(0.010, 0.200, 0.000), 0.005},
      {"hammer", Vec3(0.040, 0.270, 0.000), 0.030},       {"brush", Vec3(0.020, 0.230, 0.040), 0.040},
  };
  return v;
}

/// The four task categories of §9.4.2, three objects each; every tip lies within the k_d = 500 mm
/// histogram cube of §9.4.1 (|x|, |y|, |z| < 250 mm).
struct TaskCategory {
  std::string name;
  std::vector<Tool> objects;
};

inline const std::vector<TaskCategory>& thesisTaskCategories() {
  static const std::vector<TaskCategory> v{
      {"shelf_place",
       {{"mug", Vec3(-0.005, 0.100, 0.010), 0.08},
        {"paper cup", Vec3(0.000, 0.110, 0.000), 0.07},
        {"water bottle", Vec3(0.000, 0.125, 0.005), 0.03}}},
      {"surface_cover",
       {{"duster", Vec3(0.020, 0.235, 0.050), 0.08},
        {"large paint brush", Vec3(0.010, 0.215, 0.030), 0.06},
        {"hand broom", Vec3(0.035, 0.225, 0.060), 0.10}}},
      {"point",
       {{"hot-glue gun", Vec3(0.110, 0.060, -0.010), 0.01},
        {"heat gun", Vec3(0.140, 0.070, 0.000), 0.03},
        {"toy gun", Vec3(0.120, 0.050, -0.020), 0.01}}},
      {"insert",
       {{"large stirring spoon", Vec3(0.005, 0.240, -0.030), 0.04},
        {"small stirring spoon", Vec3(0.000, 0.200, -0.025), 0.03},
        {"condiment bottle", Vec3(0.005, 0.190, -0.035), 0.02}}},
  };
  return v;
}

/// Points of the hand that the motion detector fires on when the object's tip is hidden (§9.4.2):
/// the knuckles and a fingertip, in {H}.
inline const std::vector<Vec3>& handFeatures() {
  static const std::vector<Vec3> v{Vec3(0.035, -0.020, 0.040), Vec3(0.060, 0.020, 0.045), Vec3(0.030, 0.030, 0.035)};
  return v;
}

/// One detection for the §9.4.2 protocol (see PriorDetectionMix).
inline TipObservation detectForPrior(const WristRig& rig, const WristSample& s, const Vec3& tip,
                                     const PriorDetectionMix& mix, Rng& rng) {
  const double u = rng.uniform();
  if (u < mix.hand) return detectTip(rig, s, handFeatures()[1], {mix.sigma, 0.0}, rng);
  if (u < mix.hand + mix.false_detection) return detectTip(rig, s, tip, {mix.sigma, 1.0}, rng);
  return detectTip(rig, s, tip, {mix.sigma, 0.0}, rng);
}

}  // namespace domo::tip::synthetic
