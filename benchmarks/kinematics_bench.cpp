// Kinematics speed: the swivel-angle IK and the canonical look-up (thesis §4.3.3) against KDL's
// Levenberg–Marquardt position IK on the same arm and the same position-only targets, plus the
// head controller and the wrist aim. Success rates are reported as counters, so the speed ratio
// and what it buys are read from one run.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "domo/body/arm_model.hpp"
#include "domo/body/robot_model.hpp"
#include "domo/core/random.hpp"
#include "domo/kinematics/canonical_postures.hpp"
#include "domo/kinematics/head_controller.hpp"
#include "domo/kinematics/swivel_ik.hpp"
#include "domo/kinematics/wrist_aim.hpp"

#ifdef DOMO_HAVE_KDL
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>
#endif

namespace {

using namespace domo;
using kinematics::ArmVec;

const body::RobotModel& model() {
  static const body::RobotModel m = body::RobotModel::loadDefault();
  return m;
}
const body::ArmModel& arm() {
  static const body::ArmModel a(model(), body::Side::right);
  return a;
}
const kinematics::SwivelIK& ik() {
  static const kinematics::SwivelIK s(arm());
  return s;
}
const kinematics::CanonicalPostures& canonical() {
  static const kinematics::CanonicalPostures c = kinematics::CanonicalPostures::loadDefault(ik(), model());
  return c;
}

// 1000 position targets: the hands of random postures inside the joint limits (so every target is
// reachable), with each posture's own swivel angle (so a solution inside the limits exists).
struct Target {
  Vec3 x;
  double phi;
  ArmVec q;
};
const std::vector<Target>& targets() {
  static const std::vector<Target> t = [] {
    Rng rng(777);
    std::vector<Target> out;
    for (int i = 0; i < 1000; ++i) {
      ArmVec q;
      for (Eigen::Index j = 0; j < 6; ++j) q[j] = rng.uniform(arm().lowerLimits()[j], arm().upperLimits()[j]);
      out.push_back({arm().handPose(q).translation(), ik().swivelAngle(q), q});
    }
    return out;
  }();
  return t;
}

void BM_SwivelIK(benchmark::State& state) {
  const auto& ts = targets();
  std::size_t i = 0;
  for (auto _ : state) {
    const Target& t = ts[i++ % ts.size()];
    const kinematics::IkSolution s = ik().solve(t.x, t.phi);
    benchmark::DoNotOptimize(s);
  }
  // success: within the limits and FK(IK(x, φ)) = x to 1e-9 m
  int ok = 0;
  for (const Target& t : ts) {
    const kinematics::IkSolution s = ik().solve(t.x, t.phi);
    ok += s.ok() && (arm().handPose(s.q).translation() - t.x).norm() < 1e-9;
  }
  state.counters["success"] = static_cast<double>(ok) / static_cast<double>(ts.size());
}
BENCHMARK(BM_SwivelIK);

void BM_CanonicalSwivel(benchmark::State& state) {
  const auto& ts = targets();
  const auto& table = canonical();
  std::size_t i = 0;
  for (auto _ : state) {
    const kinematics::CanonicalMatch m = table.nearest(ts[i++ % ts.size()].x);
    benchmark::DoNotOptimize(m);
  }
  state.counters["k"] = static_cast<double>(table.usableCount());
}
BENCHMARK(BM_CanonicalSwivel);

// The thesis's pipeline: canonical φ for x, then the IK.
void BM_CanonicalSwivelIK(benchmark::State& state) {
  const auto& ts = targets();
  const auto& table = canonical();
  std::size_t i = 0;
  for (auto _ : state) {
    const Vec3& x = ts[i++ % ts.size()].x;
    const kinematics::IkSolution s = ik().solve(x, table.nearest(x).phi);
    benchmark::DoNotOptimize(s);
  }
  int ok = 0;
  for (const Target& t : ts) ok += ik().solve(t.x, table.nearest(t.x).phi).ok();
  state.counters["within_limits"] = static_cast<double>(ok) / static_cast<double>(ts.size());
}
BENCHMARK(BM_CanonicalSwivelIK);

// The same with the φ search that finds a solution inside the limits.
void BM_CanonicalSwivelIKWithinLimits(benchmark::State& state) {
  const auto& ts = targets();
  const auto& table = canonical();
  std::size_t i = 0;
  for (auto _ : state) {
    const Vec3& x = ts[i++ % ts.size()].x;
    const kinematics::CanonicalMatch m = table.nearest(x);
    const kinematics::IkSolution s =
        ik().solveWithinLimits(x, m.phi, Vec2::Zero(), table.postures()[static_cast<std::size_t>(m.index)].q);
    benchmark::DoNotOptimize(s);
  }
  int ok = 0;
  for (const Target& t : ts) {
    const kinematics::CanonicalMatch m = table.nearest(t.x);
    ok += ik().solveWithinLimits(t.x, m.phi, Vec2::Zero(), table.postures()[static_cast<std::size_t>(m.index)].q).ok();
  }
  state.counters["within_limits"] = static_cast<double>(ok) / static_cast<double>(ts.size());
}
BENCHMARK(BM_CanonicalSwivelIKWithinLimits);

void BM_WristAim(benchmark::State& state) {
  const kinematics::WristAim aim(arm());
  const auto& ts = targets();
  std::size_t i = 0;
  for (auto _ : state) {
    const Target& t = ts[i++ % ts.size()];
    const kinematics::WristAimResult r = aim.aim(t.q, kinematics::kPalmNormal_H, Vec3(0.3, 1.0, 0.1), Vec2::Zero());
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_WristAim);

void BM_HeadControllerStep(benchmark::State& state) {
  kinematics::HeadController head(model());
  kinematics::HeadVec q = kinematics::HeadVec::Zero();
  int t = 0;
  for (auto _ : state) {
    const double a = 0.01 * t++;
    const kinematics::GazeCommand c = head.step(q, Vec3(1.0, 0.3 * std::cos(a), 0.7 + 0.2 * std::sin(a)), 0.01);
    for (Eigen::Index i = 0; i < 9; ++i) {
      if (c.commanded[static_cast<std::size_t>(i)]) q[i] = c.angle[i];
    }
    benchmark::DoNotOptimize(q);
  }
}
BENCHMARK(BM_HeadControllerStep);

#ifdef DOMO_HAVE_KDL
KDL::Frame kdlFrame(const Iso3& T) {
  const Mat3& R = T.linear();
  const Vec3& p = T.translation();
  return KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2)),
                    KDL::Vector(p.x(), p.y(), p.z()));
}

// The right arm as a KDL chain, from the RobotModel's URDF joints between the arm chain's base and
// {H} (as kdl_parser builds it: each segment is a joint at its URDF origin, the axis in the parent
// frame). Checked against ArmModel's forward kinematics before any timing.
const KDL::Chain& kdlArm() {
  static const KDL::Chain chain = [] {
    const body::RobotModel& m = model();
    const body::Chain& c = m.armChain(body::Side::right);
    std::vector<int> joints;  // from the tip up to the base, every joint (fixed ones included)
    for (int link = c.tip_link; link != c.base_link;) {
      const int j = m.link(link).parent_joint;
      joints.insert(joints.begin(), j);
      link = m.joint(j).parent_link;
    }
    KDL::Chain out;
    // the base link's pose in {W} (identity for Domo's torso, kept for generality)
    std::vector<int> base_path;
    for (int link = c.base_link; m.link(link).parent_joint >= 0;) {
      const int j = m.link(link).parent_joint;
      base_path.insert(base_path.begin(), j);
      link = m.joint(j).parent_link;
    }
    Iso3 T_W_base = Iso3::Identity();
    for (int j : base_path) T_W_base = T_W_base * m.joint(j).origin;
    out.addSegment(KDL::Segment("base", KDL::Joint(KDL::Joint::None), kdlFrame(T_W_base)));
    for (int j : joints) {
      const body::JointInfo& ji = m.joint(j);
      const KDL::Frame F = kdlFrame(ji.origin);
      if (ji.isMovable()) {
        const Vec3 a = ji.axis;
        out.addSegment(KDL::Segment(
            ji.name, KDL::Joint(ji.name, F.p, F.M * KDL::Vector(a.x(), a.y(), a.z()), KDL::Joint::RotAxis), F));
      } else {
        out.addSegment(KDL::Segment(ji.name, KDL::Joint(KDL::Joint::None), F));
      }
    }
    KDL::ChainFkSolverPos_recursive fk(out);
    KDL::JntArray q(6);
    KDL::Frame F;
    for (const Target& t : targets()) {
      for (unsigned i = 0; i < 6; ++i) q(i) = t.q[static_cast<Eigen::Index>(i)];
      fk.JntToCart(q, F);
      const Vec3 p(F.p.x(), F.p.y(), F.p.z());
      if ((p - t.x).norm() > 1e-12) {
        std::fprintf(stderr, "KDL chain and ArmModel disagree by %g m: not the same arm\n", (p - t.x).norm());
        std::abort();
      }
    }
    return out;
  }();
  return chain;
}

// KDL's Levenberg–Marquardt IK, position only (rotation weights 0), from one fixed start posture
// (the relaxed posture the arm returns to), on the same 1000 targets.
void BM_KdlIkLma(benchmark::State& state) {
  Eigen::Matrix<double, 6, 1> L;
  L << 1.0, 1.0, 1.0, 0.0, 0.0, 0.0;
  KDL::ChainIkSolverPos_LMA solver(kdlArm(), L);
  const auto& ts = targets();
  KDL::JntArray q0(6), q(6);
  const ArmVec rest = (ArmVec() << 0.7, 0.25, 0.0, 1.1, 0.0, 0.0).finished();
  for (unsigned i = 0; i < 6; ++i) q0(i) = rest[static_cast<Eigen::Index>(i)];
  std::vector<KDL::Frame> frames;
  for (const Target& t : ts) frames.push_back(KDL::Frame(KDL::Vector(t.x.x(), t.x.y(), t.x.z())));
  std::size_t i = 0;
  for (auto _ : state) {
    const int rc = solver.CartToJnt(q0, frames[i++ % frames.size()], q);
    benchmark::DoNotOptimize(rc);
    benchmark::DoNotOptimize(q);
  }
  int ok = 0, within = 0;
  for (std::size_t k = 0; k < ts.size(); ++k) {
    const int rc = solver.CartToJnt(q0, frames[k], q);
    ArmVec qa;
    for (unsigned j = 0; j < 6; ++j) qa[static_cast<Eigen::Index>(j)] = q(j);
    const bool reached = rc >= 0 && (arm().handPose(qa).translation() - ts[k].x).norm() < 1e-5;
    ok += reached;
    within += reached && (qa.array() >= arm().lowerLimits().array()).all() &&
              (qa.array() <= arm().upperLimits().array()).all();
  }
  state.counters["success"] = static_cast<double>(ok) / static_cast<double>(ts.size());
  state.counters["within_limits"] = static_cast<double>(within) / static_cast<double>(ts.size());
}
BENCHMARK(BM_KdlIkLma);
#endif

}  // namespace

BENCHMARK_MAIN();
