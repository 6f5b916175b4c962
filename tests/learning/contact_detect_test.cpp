// ContactDetect on synthetic data with known answers: the hand speed ‖JΘ̇‖ against finite
// differences, the motion detector's rule (§7.2.1), the error histograms, the force detector's
// τ_dyn = M(Θ)Θ̈ + G(Θ) against the body model (§7.2.2), the choice between them, file errors and
// allocation-free updates.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "allocation_counter.hpp"
#include "domo/body/arm_model.hpp"
#include "domo/core/random.hpp"
#include "domo/learning/contact_detect.hpp"

using namespace domo;
using namespace domo::learning;

namespace {

const body::RobotModel& model() {
  static const body::RobotModel m = body::RobotModel::loadDefault();
  return m;
}

/// g_v(Kps) = 0.2 + 0.6 Kps, learned from exact samples.
SupportVectorRegressor linearSpeedModel() {
  MatX X(21, 1);
  VecX y(21);
  for (int i = 0; i <= 20; ++i) {
    X(i, 0) = i / 20.0;
    y[i] = 0.2 + 0.6 * X(i, 0);
  }
  SvrParams p;
  p.C = 100.0;
  p.epsilon = 0.002;
  p.gamma = 0.5;
  return SupportVectorRegressor::train(X, y, p);
}

/// Histograms of a narrow free distribution N(0, 0.1) and a wide contact distribution N(0, 1.5).
ContactForceModel syntheticForceModel() {
  ContactForceModel m;
  Rng rng(1);
  for (std::size_t j = 0; j < 6; ++j) {
    m.free[j] = ErrorHistogram(-3.0, 3.0, 60);
    m.contact[j] = ErrorHistogram(-3.0, 3.0, 60);
    for (int i = 0; i < 5000; ++i) {
      m.free[j].add(rng.normal(0.0, 0.1));
      m.contact[j].add(rng.normal(0.0, 1.5));
    }
    m.threshold[j] = 0.4;
  }
  return m;
}

ArmVec reachingPosture() {
  ArmVec q;
  q << 0.7, 0.3, 0.2, 1.1, 0.1, 0.0;
  return q;
}

}  // namespace

TEST(ContactDetect, HandSpeedIsTheNormOfTheFiniteDifferenceOfTheHandPosition) {
  const body::ArmModel arm(model(), body::Side::right);
  Rng rng(2);
  for (int k = 0; k < 20; ++k) {
    ArmVec q = reachingPosture(), qd;
    for (int i = 0; i < 6; ++i) {
      q[i] += rng.uniform(-0.3, 0.3);
      qd[i] = rng.uniform(-1.0, 1.0);
    }
    const double h = 1e-6;
    const Vec3 p1 = arm.handPose(q + h * qd).translation(), p0 = arm.handPose(q - h * qd).translation();
    EXPECT_NEAR(handSpeed(arm, q, qd), ((p1 - p0) / (2 * h)).norm(), 1e-6);
  }
}

TEST(ContactDetect, MotionDetectorSignalsSpeedBeyondTheLearnedBoundAtLowStiffnessOnly) {
  const ContactMotionDetector d(linearSpeedModel(), ContactMotionParams{0.05, 0.5});
  EXPECT_NEAR(d.expectedSpeed(0.0), 0.2, 0.01);
  EXPECT_NEAR(d.expectedSpeed(0.5), 0.5, 0.01);
  EXPECT_NEAR(d.expectedSpeed(1.0), 0.8, 0.01);
  // Kps 0.3: g_v = 0.38 m/s.
  ContactMotionResult r = d.update(0.40, 0.3);
  EXPECT_EQ(r.status, Status::ok);
  EXPECT_TRUE(r.active);
  EXPECT_NEAR(r.excess, 0.02, 0.01);
  EXPECT_FALSE(r.contact);  // 0.02 < threshold 0.05
  r = d.update(0.50, 0.3);
  EXPECT_TRUE(r.contact);  // 0.12 > 0.05
  EXPECT_NEAR(r.expected, 0.38, 0.01);
  // Kps 0.8: the same excess is ignored (§7.2.1: Kps > 0.5).
  r = d.update(0.68 + 0.5, 0.8);
  EXPECT_FALSE(r.active);
  EXPECT_FALSE(r.contact);
  EXPECT_GT(r.excess, 0.3);
  // At exactly 0.5 it is still active.
  EXPECT_TRUE(d.update(0.5 + 0.2, 0.5).contact);
  EXPECT_EQ(d.update(NAN, 0.3).status, Status::invalid_input);
  EXPECT_EQ(d.update(0.1, 1.5).status, Status::invalid_input);
  EXPECT_FALSE(d.update(0.1, -0.2).contact);
}

TEST(ContactDetect, MotionDetectorRejectsAModelOfTheWrongShape) {
  MatX X = MatX::Random(10, 2);
  VecX y = VecX::Random(10);
  EXPECT_THROW(ContactMotionDetector(SupportVectorRegressor::train(X, y)), std::invalid_argument);
  EXPECT_THROW(ContactMotionDetector(SupportVectorRegressor{}), std::invalid_argument);
  EXPECT_THROW(ContactMotionDetector(linearSpeedModel(), ContactMotionParams{-1.0, 0.5}), std::invalid_argument);
}

TEST(ContactDetect, ErrorHistogramIsADensityWithAddOneSmoothing) {
  ErrorHistogram h(-1.0, 1.0, 4);  // bins of 0.5 N m
  h.add(-0.9);
  h.add(0.1);
  h.add(0.2);
  h.add(5.0);  // beyond the range: last bin
  EXPECT_EQ(h.binOf(-0.9), 0);
  EXPECT_EQ(h.binOf(0.1), 2);
  EXPECT_EQ(h.binOf(-7.0), 0);
  EXPECT_EQ(h.binOf(NAN), -1);
  EXPECT_DOUBLE_EQ(h.total(), 4.0);
  // (count + 1) / ((total + bins) · width): bin 2 has 2 → 3 / (8 · 0.5) = 0.75 per N m.
  EXPECT_DOUBLE_EQ(h.density(0.3), 0.75);
  EXPECT_DOUBLE_EQ(h.density(-0.3), 1.0 / 4.0);  // empty bin: never zero
  double integral = 0.0;
  for (int b = 0; b < 4; ++b) integral += h.density(-1.0 + 0.25 + 0.5 * b) * 0.5;
  EXPECT_NEAR(integral, 1.0, 1e-12);
}

TEST(ContactDetect, ForceDetectorPredictsTheSensedTorqueOfAnUnloadedArm) {
  // The arm follows q(t) = q0 + A sin(ωt); the "sensed" torque is exactly M(Θ)Θ̈ + G(Θ) of the
  // body model with the analytic Θ̈. The detector only sees q, Θ̇ and τ, and estimates Θ̈ itself.
  const body::ArmModel arm(model(), body::Side::right);
  ContactForceDetector d(arm, syntheticForceModel());
  const ArmVec q0 = reachingPosture();
  ArmVec A;
  A << 0.3, 0.2, 0.25, 0.3, 0.2, 0.2;
  const double w = 2.0;
  double worst = 0.0;
  int contacts = 0;
  for (int k = 0; k <= 400; ++k) {
    const double t = 0.01 * k;
    const ArmVec q = q0 + A * std::sin(w * t), qd = A * w * std::cos(w * t), qdd = -A * w * w * std::sin(w * t);
    const ArmVec tau = arm.inverseDynamics(q, qdd);
    const ContactForceResult r = d.update(q, qd, tau, t);
    if (k == 0) {
      EXPECT_EQ(r.status, Status::no_estimate);
      continue;
    }
    ASSERT_EQ(r.status, Status::ok);
    if (t > 0.3) worst = std::max(worst, r.error.cwiseAbs().maxCoeff());
    contacts += r.contact;
  }
  EXPECT_EQ(contacts, 0);
  EXPECT_LT(worst, 0.1);  // the filtered finite-difference Θ̈ lags a little
}

TEST(ContactDetect, ForceDetectorSignalsAnExternalTorqueOnTheShoulderNotOnTheElbow) {
  const body::ArmModel arm(model(), body::Side::right);
  const ArmVec q = reachingPosture(), qd = ArmVec::Zero();
  const ArmVec G = arm.gravityTorques(q);
  // A held arm (Θ̈ = 0): the spring carries G minus what the world supplies, so e = τ_ext.
  auto run = [&](ContactForceDetector& d, const ArmVec& tau_ext, double from, double to) {
    ContactForceResult last;
    for (int k = 0; k <= int(std::lround(to * 100)); ++k) {
      const double t = 0.01 * k;
      const ArmVec tau = G - (t >= from ? tau_ext : ArmVec::Zero());
      last = d.update(q, qd, tau, t);
    }
    return last;
  };
  ArmVec shoulder = ArmVec::Zero(), elbow = ArmVec::Zero();
  shoulder[0] = 1.5;
  elbow[3] = 3.0;
  {
    ContactForceDetector d(arm, syntheticForceModel());
    const ContactForceResult r = run(d, ArmVec::Zero(), 0.0, 1.0);
    EXPECT_FALSE(r.contact);
    EXPECT_LT(r.error.norm(), 1e-9);
  }
  {
    ContactForceDetector d(arm, syntheticForceModel());
    const ContactForceResult r = run(d, shoulder, 0.5, 1.0);
    EXPECT_TRUE(r.contact);
    EXPECT_TRUE(r.joint_contact[0]);
    EXPECT_NEAR(r.error[0], 1.5, 1e-6);
  }
  {
    ContactForceDetector d(arm, syntheticForceModel());
    const ContactForceResult r = run(d, elbow, 0.5, 1.0);
    EXPECT_NEAR(r.error[3], 3.0, 1e-6);
    EXPECT_FALSE(r.contact);  // the elbow does not signal (§7.2.2: shoulder pitch and yaw only)
  }
  {
    // Below the threshold (0.4 N m) nothing is signalled even where the free histogram is thin.
    ArmVec small = ArmVec::Zero();
    small[2] = 0.35;
    ContactForceDetector d(arm, syntheticForceModel());
    EXPECT_FALSE(run(d, small, 0.2, 1.0).contact);
  }
}

TEST(ContactDetect, TareRemovesAConstantLoadAndKeepsTheChangeDetectable) {
  const body::ArmModel arm(model(), body::Side::right);
  const ArmVec q = reachingPosture(), qd = ArmVec::Zero();
  const ArmVec G = arm.gravityTorques(q);
  ArmVec load = ArmVec::Zero();
  load[0] = -1.2;  // a held object's weight: the spring carries more than G
  ContactForceDetector d(arm, syntheticForceModel());
  ContactForceResult r;
  for (int k = 0; k < 50; ++k) r = d.update(q, qd, G - load, 0.01 * k);
  EXPECT_TRUE(r.contact);  // the untared load looks like contact
  d.tare();
  for (int k = 50; k < 100; ++k) r = d.update(q, qd, G - load, 0.01 * k);
  EXPECT_FALSE(r.contact);
  EXPECT_NEAR(r.error[0], 0.0, 1e-9);
  // The person takes the weight: the error changes by the load, which is signalled.
  for (int k = 100; k < 150; ++k) r = d.update(q, qd, G, 0.01 * k);
  EXPECT_TRUE(r.contact);
  EXPECT_NEAR(r.error[0], 1.2, 1e-6);
  d.clearTare();
  r = d.update(q, qd, G, 1.5);
  EXPECT_NEAR(r.error[0], 0.0, 1e-6);
}

TEST(ContactDetect, ForceDetectorRejectsBadInput) {
  const body::ArmModel arm(model(), body::Side::right);
  ContactForceDetector d(arm, syntheticForceModel());
  ArmVec q = reachingPosture();
  EXPECT_EQ(d.update(q, ArmVec::Zero(), ArmVec::Zero(), 0.0).status, Status::no_estimate);
  q[2] = NAN;
  const ContactForceResult r = d.update(q, ArmVec::Zero(), ArmVec::Zero(), 0.01);
  EXPECT_EQ(r.status, Status::invalid_input);
  EXPECT_FALSE(r.contact);
  ContactForceModel empty;
  EXPECT_THROW(ContactForceDetector(arm, empty), std::invalid_argument);
}

TEST(ContactDetect, CombinedDetectorUsesMotionAtLowStiffnessAndForceWhereAllowed) {
  const body::ArmModel arm(model(), body::Side::right);
  const ArmVec q = reachingPosture();
  const ArmVec G = arm.gravityTorques(q);
  ArmVec fast = ArmVec::Zero();
  fast[0] = 2.0;  // ~1 m/s at the hand
  ArmVec ext = ArmVec::Zero();
  ext[0] = 1.5;
  auto make = [&](double force_min) {
    return ContactDetect(arm, ContactMotionDetector(linearSpeedModel()),
                         ContactForceDetector(arm, syntheticForceModel()), ContactDetectParams{force_min});
  };
  {
    ContactDetect c = make(0.0);
    ContactResult r;
    for (int k = 0; k < 30; ++k) r = c.update(q, ArmVec::Zero(), G - ext, 0.2, 0.01 * k);
    EXPECT_TRUE(r.contact);
    EXPECT_EQ(r.source, ContactSource::force);  // held arm, torque error
  }
  {
    ContactDetect c = make(0.5);  // the thesis's exclusive choice: no force detector at Kps 0.2
    ContactResult r;
    for (int k = 0; k < 30; ++k) r = c.update(q, ArmVec::Zero(), G - ext, 0.2, 0.01 * k);
    EXPECT_FALSE(r.contact);
    for (int k = 30; k < 60; ++k) r = c.update(q, ArmVec::Zero(), G - ext, 0.8, 0.01 * k);
    EXPECT_TRUE(r.contact);
  }
  {
    ContactDetect c = make(0.5);
    const ContactResult r = c.update(q, fast, G, 0.2, 0.0);
    EXPECT_TRUE(r.contact);
    EXPECT_EQ(r.source, ContactSource::motion);
    EXPECT_GT(r.motion.speed, 0.5);
  }
  {
    ContactDetect c = make(0.0);
    ArmVec bad = q;
    bad[0] = NAN;
    EXPECT_EQ(c.update(bad, ArmVec::Zero(), G, 0.2, 0.0).status, Status::invalid_input);
  }
}

TEST(ContactDetect, UpdatesDoNotAllocate) {
  const body::ArmModel arm(model(), body::Side::right);
  ContactDetect c(arm, ContactMotionDetector(linearSpeedModel()), ContactForceDetector(arm, syntheticForceModel()));
  const ArmVec q = reachingPosture();
  const ArmVec G = arm.gravityTorques(q);
  domo::test::AllocationCounter count;
  for (int k = 0; k < 500; ++k) (void)c.update(q, ArmVec::Constant(0.01 * (k % 7)), G, 0.3, 0.01 * k);
  c.tare();
  c.reset();
  EXPECT_EQ(count.allocations(), 0u);
}

TEST(ContactDetect, ForceModelFileRoundTripAndErrors) {
  ContactForceModel m = syntheticForceModel();
  m.provenance.program = "test";
  const std::string path = (std::filesystem::temp_directory_path() / "domo_contact_force_test.json").string();
  m.save(path);
  const ContactForceModel back = ContactForceModel::load(path);
  EXPECT_EQ(back.signals, m.signals);
  EXPECT_EQ(back.threshold, m.threshold);
  EXPECT_EQ(back.free[2].counts, m.free[2].counts);
  EXPECT_EQ(back.provenance.program, "test");
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  auto expectKey = [&](const std::string& content, const std::string& key) {
    std::ofstream(path) << content;
    try {
      ContactForceModel::load(path);
      ADD_FAILURE() << "no error for " << key;
    } catch (const ModelError& e) {
      EXPECT_EQ(e.key(), key) << e.what();
      EXPECT_EQ(e.file(), path);
    }
  };
  std::string t = text;
  t.replace(t.find("\"domo-contact-histograms\""), std::string("\"domo-contact-histograms\"").size(), "\"x\"");
  expectKey(t, "format");
  t = text;
  t.replace(t.find("\"signals\""), std::string("\"signals\"").size(), "\"signalz\"");
  expectKey(t, "signals");
  t = text;
  const auto pos = t.find("\"counts\": [") + std::string("\"counts\": [").size();
  t.insert(pos, "-1, ");
  expectKey(t, "contact[0].counts[0]");  // keys are written in order: contact before free
  expectKey("[1, 2", "<json>");
  std::remove(path.c_str());
}
