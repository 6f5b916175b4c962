// Camera poses the robot can know (docs/sim.md, "Camera poses and calibration error"): each eye
// frame carries the body model's forward kinematics of the joint angles measured at capture. With
// no calibration error that is the rendered camera's pose; with a realistic one (1° per head
// joint, 5 mm / 1° per eye mount, 2 % focal length) it differs by the modelled amount while the
// renderer keeps the true, perturbed camera. The draw is seeded; bad magnitudes are rejected.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "domo/body/kinematics.hpp"
#include "domo/sim/calibration.hpp"
#include "domo/sim/sim_robot.hpp"
#include "domo/vision/pinhole_camera.hpp"
#include "marker_scene.hpp"
#include "sim_test_util.hpp"

using namespace domo;
using namespace domo::sim;
using namespace domo::sim::test;
using actuation::JointArray;
using body::Joint;

namespace {

constexpr double kDeg = M_PI / 180.0;

double rotationAngle(const Iso3& a, const Iso3& b) {
  return Eigen::AngleAxisd(a.rotation().transpose() * b.rotation()).angle();
}

/// A head posture that moves every camera-chain joint.
JointArray<double> headPosture() {
  JointArray<double> q{};
  q[body::index(Joint::neck_pan)] = 0.12;
  q[body::index(Joint::neck_pitch)] = 0.05;
  q[body::index(Joint::head_pitch)] = -0.05;
  q[body::index(Joint::eye_tilt)] = 0.08;
  q[body::index(Joint::right_eye_pan)] = -0.06;
  q[body::index(Joint::left_eye_pan)] = 0.04;
  return q;
}

/// Forward kinematics of the URDF at joint angles q: the nominal {C} of eye e.
Iso3 urdfCamera(const body::RobotModel& model, const JointArray<double>& q, int e) {
  body::RobotData data(model);
  VecX q29(static_cast<Eigen::Index>(body::kJointCount));
  for (std::size_t j = 0; j < body::kJointCount; ++j) q29[static_cast<Eigen::Index>(j)] = q[j];
  body::forwardKinematics(model, data, q29);
  return body::framePose(model, data, e == 0 ? "right_camera" : "left_camera");
}

JointArray<double> measuredAngles(const SimRobot& r) {
  JointArray<double> q{};
  for (std::size_t j = 0; j < body::kJointCount; ++j) q[j] = r.measurements()[j].angle;
  return q;
}

SimParams realisticParams(int w, int h) {
  SimParams p = renderParams(w, h);
  p.calibration = CalibrationError::realistic();
  return p;
}

}  // namespace

TEST(SimCalibration, WithoutErrorTheFramePoseIsTheRenderedCameraPose) {
  // Default SimParams: no calibration error and no encoder noise (the simulated encoders read
  // qpos exactly), so the forward kinematics of the measured angles and MuJoCo's camera pose
  // differ only by the MJCF's 9 significant digits of the URDF origins (measured: below 1 nm and
  // 1 nrad over 12 frames of a moving head), checked to 1e-8.
  SimParams p = renderParams(160, 120);
  SimRobot r(markerScene(kMarkers), p);
  JointArray<actuation::JointCommand> c = hold(headPosture(), 1.0);
  c[body::index(Joint::neck_pan)].angle = 0.4;  // the head moves while frames are captured
  int checked = 0;
  double worst_m = 0.0, worst_rad = 0.0;
  for (int i = 0; i < 400; ++i) {
    if (i % 10 == 0) {
      ASSERT_TRUE(r.setCommands(c).ok());
    }
    const std::int64_t before = r.latestFrameIndex(Eye::right);
    r.step();
    if (r.latestFrameIndex(Eye::right) == before) continue;
    // Captured at the end of this step: the frame's pose against the camera's pose now.
    for (Eye eye : {Eye::right, Eye::left}) {
      const CameraFrame f = r.latestFrame(eye);
      const Iso3 truth = r.cameraPose(eye);
      worst_m = std::max(worst_m, (f.T_W_C.translation() - truth.translation()).norm());
      worst_rad = std::max(worst_rad, rotationAngle(f.T_W_C, truth));
    }
    ++checked;
  }
  EXPECT_GE(checked, 11);  // 0.4 s at 30 Hz
  EXPECT_LT(worst_m, 1e-8);
  EXPECT_LT(worst_rad, 1e-8);
  RecordProperty("worst_translation_nm", int(std::lround(1e9 * worst_m)));
  RecordProperty("worst_rotation_nrad", int(std::lround(1e9 * worst_rad)));
  EXPECT_NEAR(r.measurements()[body::index(Joint::neck_pan)].angle, 0.4, 0.05);  // it did move
  const CameraFrame now = r.renderEye(Eye::right);
  EXPECT_LT((now.T_W_C.translation() - r.cameraPose(Eye::right).translation()).norm(), 1e-8);
  EXPECT_LT(rotationAngle(now.T_W_C, r.cameraPose(Eye::right)), 1e-8);
}

TEST(SimCalibration, RealisticErrorSeparatesTheReportedPoseFromTheTrueOne) {
  SimRobot r(markerScene(kMarkers), realisticParams(320, 240));
  r.setPosture(headPosture());
  const CalibrationDraw& cal = r.calibration();
  const JointArray<double> measured = measuredAngles(r);
  JointArray<double> truth_q = measured;
  for (std::size_t j = 0; j < body::kJointCount; ++j) truth_q[j] -= cal.joint_offset[j];
  // The head servo sees the offset: setPosture put the true joints at headPosture(), the encoders
  // read them offset by the draw.
  EXPECT_NEAR(truth_q[body::index(Joint::neck_pan)], 0.12, 1e-12);
  for (int e = 0; e < 2; ++e) {
    const Eye eye = static_cast<Eye>(e);
    const CameraFrame f = r.renderEye(eye);
    // The frame carries the URDF forward kinematics of the measured angles ...
    const Iso3 fk = urdfCamera(r.robotModel(), measured, e);
    EXPECT_LT((f.T_W_C.translation() - fk.translation()).norm(), 1e-12);
    EXPECT_LT(rotationAngle(f.T_W_C, fk), 1e-12);
    // ... and the renderer's camera is the true joints' URDF pose moved by the mount error.
    const Iso3 truth = r.cameraPose(eye);
    const Iso3 expected = urdfCamera(r.robotModel(), truth_q, e) * cal.T_Cn_C[static_cast<std::size_t>(e)];
    EXPECT_LT((truth.translation() - expected.translation()).norm(), 1e-8);
    EXPECT_LT(rotationAngle(truth, expected), 1e-8);
    // The reported pose is off by about the modelled amount: seven 1° encoder offsets on the
    // chain and a 1° mount rotation (at most 8°; measured 2.64° right and 3.79° left with seed 1);
    // 5 mm of mount plus the offsets at the lever arms of the neck (measured 6.6 and 3.2 mm).
    const double angle = rotationAngle(f.T_W_C, truth);
    const double shift = (f.T_W_C.translation() - truth.translation()).norm();
    EXPECT_GT(angle, 0.5 * kDeg);
    EXPECT_LT(angle, 8.0 * kDeg);
    EXPECT_GT(shift, 0.001);
    EXPECT_LT(shift, 0.04);
    RecordProperty(std::string(e == 0 ? "right" : "left") + "_pose_error_mdeg", int(std::lround(1000 * angle / kDeg)));
    RecordProperty(std::string(e == 0 ? "right" : "left") + "_pose_error_um", int(std::lround(1e6 * shift)));
    // The frame's intrinsics stay nominal; the rendered focal length is 2 % off.
    EXPECT_EQ(f.intrinsics.f, r.eyeIntrinsics().f);
    EXPECT_NEAR(std::abs(r.trueEyeIntrinsics(eye).f / f.intrinsics.f - 1.0), 0.02, 1e-12);
  }
}

TEST(SimCalibration, RenderedPointsLandWhereTheTruePoseProjectsThem) {
  // The renderer uses the true, perturbed camera: a known world point appears where the true pose
  // and focal length project it (within 1 px, as without error), not where the reported pose and
  // the nominal intrinsics put it (13-21 px off).
  SimRobot r(markerScene(kMarkers), realisticParams(320, 240));
  r.setPosture(headPosture());
  for (Eye eye : {Eye::right, Eye::left}) {
    const CameraFrame f = r.renderEye(eye);
    const vision::PinholeCamera reported(f.intrinsics);
    const vision::PinholeCamera real(r.trueEyeIntrinsics(eye));
    const Iso3 truth = r.cameraPose(eye);
    int seen = 0;
    double worst_reported = 0.0;
    for (const Marker& m : kMarkers) {
      const auto px_true = real.project(truth, m.p);
      ASSERT_TRUE(px_true.has_value());
      if (!real.inImage(*px_true, 3.0)) continue;
      const auto found = centroid(f.image, m.bgr);
      ASSERT_TRUE(found.has_value()) << "marker at " << m.p.transpose() << " not visible";
      EXPECT_LT((*found - *px_true).norm(), 1.0) << "marker " << m.p.transpose();
      const auto px_reported = reported.project(f.T_W_C, m.p);
      ASSERT_TRUE(px_reported.has_value());
      worst_reported = std::max(worst_reported, (*found - *px_reported).norm());
      ++seen;
    }
    EXPECT_GE(seen, 4);
    // 2.6-3.8° of pose error at f = 277 px (measured: up to 13.3 px right, 20.8 px left).
    EXPECT_GT(worst_reported, 4.0);
    RecordProperty(std::string(eye == Eye::right ? "right" : "left") + "_worst_reported_px_x10",
                   int(std::lround(10 * worst_reported)));
  }
}

TEST(SimCalibration, TheHeadServoHoldsTheMeasuredAngle) {
  // The encoder offset is seen by the whole robot: the joint controller servos the measured angle,
  // so the true joint settles offset from the command by the draw.
  SimParams p = realisticParams(160, 120);
  p.render_eyes = false;
  SimRobot r(emptyScenario(), p);
  const JointArray<double> q = headPosture();
  runWith(r, hold(q, 1.0), 1.5);
  const std::size_t pan = body::index(Joint::neck_pan);
  EXPECT_NEAR(r.measurements()[pan].angle, q[pan], 0.01);
  // The true camera sits where the true (measured − offset) angles put it (renderEye brings
  // MuJoCo's poses to the current state first).
  const CameraFrame f = r.renderEye(Eye::right);
  JointArray<double> truth_q = measuredAngles(r);
  for (std::size_t j = 0; j < body::kJointCount; ++j) truth_q[j] -= r.calibration().joint_offset[j];
  const Iso3 expected = urdfCamera(r.robotModel(), truth_q, 0) * r.calibration().T_Cn_C[0];
  EXPECT_LT((r.cameraPose(Eye::right).translation() - expected.translation()).norm(), 1e-8);
  EXPECT_LT((f.T_W_C.translation() - urdfCamera(r.robotModel(), measuredAngles(r), 0).translation()).norm(), 1e-12);
}

TEST(SimCalibration, TheDrawIsSeededAndHasTheModelledMagnitudes) {
  const body::RobotModel model = body::RobotModel::loadDefault();
  const CalibrationError e = CalibrationError::realistic();
  const CalibrationDraw a = drawCalibration(e, model), b = drawCalibration(e, model);
  CalibrationError other = e;
  other.seed = 2;
  const CalibrationDraw c = drawCalibration(other, model);
  EXPECT_EQ(a.joint_offset, b.joint_offset);
  EXPECT_EQ(a.focal_scale, b.focal_scale);
  bool differs = a.joint_offset != c.joint_offset;
  for (std::size_t eye = 0; eye < 2; ++eye) {
    EXPECT_TRUE(a.T_Cn_C[eye].isApprox(b.T_Cn_C[eye], 0.0));
    differs = differs || !a.T_Cn_C[eye].isApprox(c.T_Cn_C[eye], 1e-9);
    EXPECT_NEAR(a.T_Cn_C[eye].translation().norm(), 0.005, 1e-15);
    EXPECT_NEAR(Eigen::AngleAxisd(a.T_Cn_C[eye].rotation()).angle(), 1.0 * kDeg, 1e-12);
    EXPECT_NEAR(std::abs(a.focal_scale[eye] - 1.0), 0.02, 1e-15);
  }
  EXPECT_TRUE(differs);
  // 1° on each head joint that moves a camera, nothing on the arms, hands or eyelids.
  int offset_joints = 0;
  for (std::size_t j = 0; j < body::kJointCount; ++j) {
    const bool on_chain = j >= body::kHeadBegin && j != body::index(Joint::eyelids);
    EXPECT_NEAR(std::abs(a.joint_offset[j]), on_chain ? 1.0 * kDeg : 0.0, 1e-15) << body::kJointNames[j];
    offset_joints += on_chain;
  }
  EXPECT_EQ(offset_joints, 8);
  // Zero error: the identity.
  const CalibrationDraw z = drawCalibration(CalibrationError{}, model);
  for (double o : z.joint_offset) EXPECT_EQ(o, 0.0);
  EXPECT_TRUE(z.T_Cn_C[0].isApprox(Iso3::Identity(), 0.0));
  EXPECT_EQ(z.focal_scale[1], 1.0);
  // Two robots with the same params see the same error: the same reported and true poses.
  SimParams p = realisticParams(160, 120);
  p.render_eyes = false;
  SimRobot r1(emptyScenario(), p), r2(emptyScenario(), p);
  EXPECT_TRUE(r1.cameraPose(Eye::left).isApprox(r2.cameraPose(Eye::left), 0.0));
  EXPECT_EQ(r1.measurements()[body::index(Joint::eye_tilt)].angle,
            r2.measurements()[body::index(Joint::eye_tilt)].angle);
}

TEST(SimCalibration, BadMagnitudesAreRejectedNamingTheField) {
  auto message = [](CalibrationError e) -> std::string {
    SimParams p;
    p.render_eyes = false;
    p.calibration = e;
    try {
      SimRobot r(emptyScenario(), p);
    } catch (const std::invalid_argument& x) {
      return x.what();
    }
    return "";
  };
  CalibrationError e;
  e.head_joint_offset = -0.01;
  EXPECT_NE(message(e).find("calibration.head_joint_offset"), std::string::npos) << message(e);
  e = CalibrationError{};
  e.mount_translation = NAN;
  EXPECT_NE(message(e).find("calibration.mount_translation"), std::string::npos);
  e = CalibrationError{};
  e.mount_rotation = INFINITY;
  EXPECT_NE(message(e).find("calibration.mount_rotation"), std::string::npos);
  e = CalibrationError{};
  e.focal_error = 0.5;  // a focal length 50 % short is not a calibration error
  EXPECT_NE(message(e).find("calibration.focal_error"), std::string::npos);
  EXPECT_THROW(validate(e), std::invalid_argument);
  EXPECT_NO_THROW(validate(CalibrationError::realistic()));
}
