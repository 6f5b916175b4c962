// Canonical postures: k-means, posture files, the FCL-checked look-up and φ smoothing (§4.3.3).
#include "domo/kinematics/canonical_postures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "allocation_counter.hpp"
#include "domo/body/self_collision.hpp"
#include "domo/core/data_path.hpp"
#include "domo/core/random.hpp"
#include "domo/core/se3.hpp"

namespace domo::kinematics {
namespace {

const body::RobotModel& domo() {
  static const body::RobotModel m = body::RobotModel::loadDefault();
  return m;
}

std::string tempFile(const std::string& name) { return ::testing::TempDir() + name; }

void writeText(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
}

TEST(ClusterPostures, FindsTheMeansOfSeparatedClusters) {
  // three tight clusters of 50 postures each about known centres
  const ArmVec c[3] = {(ArmVec() << 0.0, 0.1, 0.2, 1.0, 0.5, -0.5).finished(),
                       (ArmVec() << 1.5, 0.5, -0.3, 0.4, 0.0, 0.0).finished(),
                       (ArmVec() << 0.8, 1.2, 0.6, 2.0, -0.4, 0.3).finished()};
  Rng rng(11);
  std::vector<ArmVec> samples;
  ArmVec mean[3];
  for (int j = 0; j < 3; ++j) {
    mean[j].setZero();
    for (int i = 0; i < 50; ++i) {
      ArmVec q = c[j];
      for (Eigen::Index d = 0; d < 6; ++d) q[d] += rng.uniform(-0.05, 0.05);
      samples.push_back(q);
      mean[j] += q / 50.0;
    }
  }
  PostureClusteringParams p;
  p.k = 3;
  const std::vector<ArmVec> centres = clusterPostures(samples, p);
  ASSERT_EQ(centres.size(), 3u);
  for (int j = 0; j < 3; ++j) {
    double best = 1e9;
    for (const ArmVec& x : centres) best = std::min(best, (x - mean[j]).norm());
    EXPECT_LT(best, 1e-12) << "cluster " << j;  // the centre is the mean of its members, wrist included
  }
  // same seed, same centres
  EXPECT_EQ(clusterPostures(samples, p), centres);
}

TEST(ClusterPostures, RejectsBadInput) {
  std::vector<ArmVec> few(5, ArmVec::Zero());
  PostureClusteringParams p;
  EXPECT_THROW(clusterPostures(few, p), std::invalid_argument);  // 5 samples, k = 100
  p.k = 2;
  few[3][1] = NAN;
  EXPECT_THROW(clusterPostures(few, p), std::invalid_argument);
  few[3][1] = 0.0;
  p.dimensions = 7;
  EXPECT_THROW(clusterPostures(few, p), std::invalid_argument);
}

TEST(PostureFile, RoundTripsAndNamesTheProblem) {
  const std::string path = tempFile("postures_roundtrip.csv");
  const std::vector<ArmVec> q = {(ArmVec() << 0.1, -0.2, 0.3, 1.25, -0.5, 0.75).finished(),
                                 (ArmVec() << 1.0, 0.0, 0.0, 0.5, 0.0, 0.0).finished()};
  writePostureFile(path, body::Side::left, q, {"a comment"});
  const std::vector<ArmVec> r = readPostureFile(path, body::Side::left);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_LT((r[0] - q[0]).norm(), 1e-9);
  EXPECT_LT((r[1] - q[1]).norm(), 1e-9);
  // the other arm's file
  try {
    readPostureFile(path, body::Side::right);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path + ":2:"), std::string::npos) << m;
    EXPECT_NE(m.find("right_shoulder_pitch"), std::string::npos) << m;
  }
  const std::string header =
      "right_shoulder_pitch,right_shoulder_roll,right_shoulder_yaw,right_elbow_pitch,"
      "right_wrist_roll,right_wrist_pitch\n";
  const std::string bad = tempFile("postures_bad.csv");
  writeText(bad, header + "0,0,0,0,0,0\n0,0,0,x,0,0\n");
  try {
    readPostureFile(bad, body::Side::right);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(bad + ":3:"), std::string::npos) << m;
    EXPECT_NE(m.find("value 4"), std::string::npos) << m;
  }
  writeText(bad, header + "0,0,0,0,0\n");
  EXPECT_THROW(readPostureFile(bad, body::Side::right), std::runtime_error);
  writeText(bad, header + "0,0,0,0,0,nan\n");
  EXPECT_THROW(readPostureFile(bad, body::Side::right), std::runtime_error);
  writeText(bad, header);
  EXPECT_THROW(readPostureFile(bad, body::Side::right), std::runtime_error);
  EXPECT_THROW(readPostureFile(tempFile("does_not_exist.csv"), body::Side::right), std::runtime_error);
}

TEST(PostureFile, AbsurdAnglesAndRowCountsAreRefused) {
  const std::string header =
      "right_shoulder_pitch,right_shoulder_roll,right_shoulder_yaw,right_elbow_pitch,"
      "right_wrist_roll,right_wrist_pitch\n";
  const std::string bad = tempFile("postures_absurd.csv");
  // 1e300 rad is finite but no posture; 1e400 overflows strtod to inf
  for (const char* v : {"1e300", "-6.2832", "1e400"}) {
    writeText(bad, header + "0,0,0," + v + ",0,0\n");
    try {
      readPostureFile(bad, body::Side::right);
      ADD_FAILURE() << v << " accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(bad + ":2: value 4"), std::string::npos) << e.what();
    }
  }
  writeText(bad, header + "0,0,0,6.2831,0,0\n");  // just inside 2π
  EXPECT_EQ(readPostureFile(bad, body::Side::right).size(), 1u);
  std::string many = header;
  for (std::size_t i = 0; i <= kMaxPostureRows; ++i) many += "0,0,0,0,0,0\n";
  writeText(bad, many);
  try {
    readPostureFile(bad, body::Side::right);
    ADD_FAILURE() << "accepted " << kMaxPostureRows + 1 << " rows";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("more than 100000 postures"), std::string::npos) << e.what();
  }
  std::remove(bad.c_str());
}

TEST(CanonicalPostures, ShippedSetFollowsFromTheShippedSamples) {
  for (body::Side side : {body::Side::right, body::Side::left}) {
    const std::vector<ArmVec> samples = readPostureFile(dataPath(CanonicalPostures::samplesFile(side)), side);
    const std::vector<ArmVec> shipped = readPostureFile(dataPath(CanonicalPostures::defaultFile(side)), side);
    EXPECT_GE(samples.size(), 3500u);  // "approximately 4000 joint angle samples" (§4.3.3)
    ASSERT_EQ(shipped.size(), 100u);   // k = 100
    PostureClusteringParams p;         // k = 100, seed 2007, as domo_make_postures
    const std::vector<ArmVec> again = clusterPostures(samples, p);
    ASSERT_EQ(again.size(), shipped.size());
    for (std::size_t i = 0; i < again.size(); ++i) EXPECT_LT((again[i] - shipped[i]).cwiseAbs().maxCoeff(), 1e-8);
  }
}

TEST(CanonicalPostures, ComputesHandElbowAndSwivelOfEachPosture) {
  const body::ArmModel arm(domo(), body::Side::right);
  const SwivelIK ik(arm);
  const CanonicalPostures table = CanonicalPostures::loadDefault(ik, domo());
  EXPECT_EQ(table.size(), 100u);
  EXPECT_GE(table.usableCount(), 90u);
  for (const CanonicalPosture& c : table.postures()) {
    body::ArmModel::Kinematics k;
    arm.forwardKinematics(c.q, k);
    EXPECT_LT((k.T_W_H.translation() - c.hand).norm(), 1e-12);
    EXPECT_LT((body::ArmModel::elbow(k) - c.elbow).norm(), 1e-12);
    // φ reproduces the posture's elbow through the IK
    const IkSolution s = ik.solve(c.hand, c.phi, c.q.tail<2>(), c.q);
    EXPECT_LT((s.elbow - c.elbow).norm(), 1e-9);
  }
}

TEST(CanonicalPostures, SolvesAtTheSwivelAngleOfTheNearestPosture) {
  const body::ArmModel arm(domo(), body::Side::right);
  const SwivelIK ik(arm);
  const CanonicalPostures table = CanonicalPostures::loadDefault(ik, domo());
  // At a usable posture's own hand position the solution is that posture (its swivel angle, its wrist).
  for (const CanonicalPosture& c : table.postures()) {
    if (!c.usable()) continue;
    const IkSolution s = solveAtNearestPosture(ik, table, c.hand, c.q.tail<2>());
    ASSERT_TRUE(s.ok());
    EXPECT_LT((arm.handPose(s.q).translation() - c.hand).norm(), 1e-9);
    EXPECT_NEAR(ik.swivelAngle(s.q), table.nearest(c.hand).phi, 1e-6);
    break;
  }
  const IkSolution bad = solveAtNearestPosture(ik, table, Vec3(NAN, 0, 0));
  EXPECT_EQ(bad.status, IkStatus::invalid_input);
}

// Postures with the right arm pressed into the torso (shoulder roll at its inner limit, forearm
// folded across the chest).
std::vector<ArmVec> collidingPostures(const body::ArmModel& arm) {
  std::vector<ArmVec> out;
  for (double pitch : {0.0, 0.3, 0.6}) {
    for (double yaw : {0.8, 1.2, 1.5}) out.push_back((ArmVec() << pitch, -0.35, yaw, 2.2, 0.0, 0.0).finished());
  }
  (void)arm;
  return out;
}

TEST(CanonicalPostures, LookupNeverReturnsACollidingPosture) {
  const body::ArmModel arm(domo(), body::Side::right);
  const SwivelIK ik(arm);
  std::vector<ArmVec> postures =
      readPostureFile(dataPath(CanonicalPostures::defaultFile(body::Side::right)), body::Side::right);
  const std::vector<ArmVec> bad = collidingPostures(arm);
  postures.insert(postures.end(), bad.begin(), bad.end());
  const CanonicalPostures table(ik, domo(), postures);

  // independent check of each posture with FCL
  body::SelfCollisionParams cp;
  cp.arm_vs_arm = false;
  body::SelfCollision fcl(domo(), cp);
  auto collides = [&](const ArmVec& q) {
    VecX q29 = VecX::Zero(29);
    q29.head<6>() = q;
    const body::SelfCollisionResult r = fcl.check(q29);
    return r.inCollision() || r.min_distance <= table.params().collision_margin;
  };
  int flagged = 0;
  for (std::size_t i = 100; i < table.size(); ++i) {
    EXPECT_TRUE(collides(table.postures()[i].q)) << "posture " << i << " was meant to collide";
    EXPECT_FALSE(table.postures()[i].usable());
    flagged += !table.postures()[i].collision_free;
  }
  EXPECT_EQ(flagged, static_cast<int>(bad.size()));

  Rng rng(4310);
  for (int t = 0; t < 3000; ++t) {
    // targets all over, and exactly at the colliding postures' hands
    const Vec3 x = t % 3 == 0 ? table.postures()[100 + static_cast<std::size_t>(t / 3) % bad.size()].hand
                              : Vec3(ik.shoulder() + rng.uniformInBox(Vec3(-0.3, -0.6, -0.6), Vec3(0.6, 0.4, 0.5)));
    const CanonicalMatch m = table.nearest(x);
    ASSERT_TRUE(m.ok());
    const CanonicalPosture& c = table.postures()[static_cast<std::size_t>(m.index)];
    ASSERT_TRUE(c.usable());
    ASSERT_FALSE(collides(c.q));
    // and it is the nearest usable one
    double best = 1e9;
    for (const CanonicalPosture& o : table.postures()) {
      if (o.usable()) best = std::min(best, (o.hand - x).norm());
    }
    EXPECT_DOUBLE_EQ(m.distance, best);
    EXPECT_EQ(m.phi, c.phi);
  }
}

TEST(CanonicalPostures, ReportsNoEstimateWithoutUsablePostures) {
  const body::ArmModel arm(domo(), body::Side::right);
  const SwivelIK ik(arm);
  const CanonicalPostures table(ik, domo(), collidingPostures(arm));
  EXPECT_EQ(table.usableCount(), 0u);
  EXPECT_EQ(table.nearest(Vec3(0.3, -0.2, 0.2)).status, Status::no_estimate);
  EXPECT_EQ(table.nearest(Vec3(NAN, 0, 0)).status, Status::invalid_input);
  // a posture outside the joint limits is not usable either
  const CanonicalPostures limits(ik, domo(), {(ArmVec() << 0.5, 0.3, 0.0, 2.9, 0.0, 0.0).finished()});
  EXPECT_FALSE(limits.postures()[0].within_limits);
  EXPECT_EQ(limits.usableCount(), 0u);
}

TEST(CanonicalPostures, CanonicalSwivelGivesReachablePosturesNearTheWorkspace) {
  const body::ArmModel arm(domo(), body::Side::left);
  const SwivelIK ik(arm);
  const CanonicalPostures table = CanonicalPostures::loadDefault(ik, domo());
  Rng rng(4311);
  int ok = 0, n = 0;
  for (const CanonicalPosture& c : table.postures()) {
    if (!c.usable()) continue;
    // a target 3 cm from a canonical hand: the canonical φ gives a posture inside the limits
    const Vec3 x = c.hand + 0.03 * rng.unitVector();
    const CanonicalMatch m = table.nearest(x);
    const IkSolution s = ik.solve(x, m.phi, Vec2::Zero(), table.postures()[static_cast<std::size_t>(m.index)].q);
    ok += s.ok();
    ++n;
  }
  EXPECT_GT(ok, n * 9 / 10);
}

TEST(SwivelSmoother, IsAFirstOrderLowPassOnTheCircle) {
  SwivelSmoothingParams p;
  p.time_constant = 0.5;
  p.max_rate = 0.0;  // off
  SwivelSmoother s(p);
  EXPECT_DOUBLE_EQ(s.update(0.2, 0.01), 0.2);  // first value is taken as is
  const double v = s.update(1.2, 0.1);
  EXPECT_NEAR(v, 0.2 + (1.0 - std::exp(-0.1 / 0.5)) * 1.0, 1e-15);
  // across ±π it goes the short way
  s.reset(3.0);
  const double w = s.update(-3.0, 0.5);  // the short way is +0.283 rad through π
  EXPECT_NEAR(wrapAngle(w - 3.0), (1.0 - std::exp(-1.0)) * (2 * M_PI - 6.0), 1e-12);
  // invalid input leaves it unchanged
  const double before = s.value();
  EXPECT_EQ(s.update(NAN, 0.01), before);
  EXPECT_EQ(s.update(0.0, -1.0), before);
  // the rate limit
  SwivelSmoothingParams q;
  q.time_constant = 0.01;
  q.max_rate = 2.0;
  SwivelSmoother r(q);
  r.reset(0.0);
  EXPECT_NEAR(r.update(1.0, 0.1), 0.2, 1e-15);
}

TEST(CanonicalSwivel, TracksAMovingTargetSmoothlyWithoutAllocating) {
  const body::ArmModel arm(domo(), body::Side::right);
  const SwivelIK ik(arm);
  const CanonicalPostures table = CanonicalPostures::loadDefault(ik, domo());
  SwivelSmoothingParams p;
  CanonicalSwivel swivel(table, p);
  const double dt = 0.01;
  double prev = 0.0;
  int ok = 0;
  test::AllocationCounter count;
  for (int t = 0; t < 1000; ++t) {
    // a hand target moving on a 15 cm circle in front of the right shoulder
    const double a = 2 * M_PI * t * dt / 5.0;
    const Vec3 x = ik.shoulder() + Vec3(0.35, -0.05 + 0.15 * std::cos(a), -0.1 + 0.15 * std::sin(a));
    const CanonicalSwivel::Result r = swivel.update(x, dt);
    ASSERT_TRUE(r.ok());
    if (t > 0) {
      EXPECT_LE(std::abs(wrapAngle(r.phi - prev)), p.max_rate * dt + 1e-12);
    }
    prev = r.phi;
    ok += ik.solve(x, r.phi).ok();
  }
  EXPECT_EQ(count.allocations(), 0u);
  EXPECT_GT(ok, 900);
  const Vec3 x0 = Vec3::Zero();
  static_assert(noexcept(swivel.update(x0, 0.0)));
  static_assert(noexcept(table.nearest(x0)));
}

}  // namespace
}  // namespace domo::kinematics
