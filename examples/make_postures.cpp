// domo_make_postures: records about 4000 natural arm postures for each arm and clusters them into
// the k = 100 canonical postures of thesis §4.3.3, writing data/postures/<side>_arm_samples.csv
// and data/postures/<side>_arm_canonical.csv. Reproducible: the same --seed gives the same files.
//
// The thesis recorded the postures while a person moved the arm, in zero-gravity mode, "through
// naturalistic arm poses within the safely reachable workspace". This program stands in for the
// person with a documented procedure (docs/kinematics.md, "How the posture set was made"):
//   - the arm is guided slowly and smoothly: each joint follows an Ornstein–Uhlenbeck random walk
//     (correlation time 2 s, sampled at 10 Hz) about a relaxed posture (arm forward and slightly
//     out, elbow bent), with per-joint spreads chosen so the hand covers the space in front of the
//     body; a person rarely pushes a joint to its stop, so each joint is reflected at 90 % of its
//     range;
//   - postures in which the arm comes within 2 cm of the torso, neck or head (FCL, body model) or
//     the hand goes behind the torso or far below its base are not part of the safe workspace: the
//     guide steps back (the step is discarded) and no sample is recorded;
//   - every accepted step is one sample, until 4000 are recorded;
//   - k-means (k-means++ seeding, the same seed) over shoulder pitch, roll, yaw and elbow gives
//     the canonical postures.
//
// usage: domo_make_postures [--seed N] [--samples N] [--k N] [--out DIR]
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "domo/body/arm_model.hpp"
#include "domo/body/robot_model.hpp"
#include "domo/body/self_collision.hpp"
#include "domo/core/data_path.hpp"
#include "domo/core/random.hpp"
#include "domo/kinematics/canonical_postures.hpp"
#include "domo/kinematics/swivel_ik.hpp"
#include "support/cli.hpp"
#include "support/output.hpp"

using namespace domo;
using kinematics::ArmVec;

namespace {

struct RecordingParams {
  double sample_period = 0.1;     // s between recorded samples (10 Hz)
  double correlation_time = 2.0;  // s, how long the guide keeps moving in one direction
  // relaxed posture the guide returns to (rad): shoulder pitch, roll, yaw, elbow, wrist roll, pitch
  ArmVec rest = (ArmVec() << 0.7, 0.25, 0.0, 1.1, 0.0, 0.0).finished();
  // stationary spread of each joint about the rest posture (rad)
  ArmVec spread = (ArmVec() << 0.75, 0.35, 0.45, 0.55, 0.6, 0.45).finished();
  double range_fraction = 0.9;   // joints are reflected at this fraction of their range, centred
  double body_clearance = 0.02;  // m, the arm keeps this far from the torso, neck and head
  double min_hand_x = -0.05;     // m, the hand stays in front of this plane ({W} x)
  double min_hand_z = -0.2;      // m, and above this height
  std::size_t samples = 4000;    // thesis: "approximately 4000 joint angle samples"
};

double reflect(double q, double lo, double hi) {
  for (int i = 0; i < 8 && (q < lo || q > hi); ++i) q = q < lo ? 2 * lo - q : 2 * hi - q;
  return std::min(std::max(q, lo), hi);
}

struct Recording {
  std::vector<ArmVec> samples;
  std::size_t rejected_collision = 0;
  std::size_t rejected_workspace = 0;
};

Recording record(const body::RobotModel& model, const body::ArmModel& arm, const RecordingParams& p, Rng& rng) {
  body::SelfCollisionParams cp;
  cp.arm_vs_arm = false;
  cp.contact_margin = p.body_clearance;
  cp.compute_distance = false;
  body::SelfCollision collision(model, cp);
  VecX q29 = VecX::Zero(static_cast<Eigen::Index>(body::kJointCount));
  const auto begin = static_cast<Eigen::Index>(body::armBegin(arm.side()));

  ArmVec lo, hi;
  for (Eigen::Index i = 0; i < 6; ++i) {
    const double mid = 0.5 * (arm.lowerLimits()[i] + arm.upperLimits()[i]);
    const double half = 0.5 * p.range_fraction * (arm.upperLimits()[i] - arm.lowerLimits()[i]);
    lo[i] = mid - half;
    hi[i] = mid + half;
  }
  const double a = std::exp(-p.sample_period / p.correlation_time);
  const double b = std::sqrt(1.0 - a * a);
  Recording rec;
  ArmVec q = p.rest;
  while (rec.samples.size() < p.samples) {
    ArmVec next;
    for (Eigen::Index i = 0; i < 6; ++i) {
      // exact Ornstein–Uhlenbeck step about the rest posture
      next[i] = p.rest[i] + a * (q[i] - p.rest[i]) + b * p.spread[i] * rng.normal();
      next[i] = reflect(next[i], lo[i], hi[i]);
    }
    const Vec3 hand = arm.handPose(next).translation();
    if (hand.x() < p.min_hand_x || hand.z() < p.min_hand_z) {
      ++rec.rejected_workspace;
      continue;
    }
    q29.segment<6>(begin) = next;
    if (collision.check(q29).inCollision()) {
      ++rec.rejected_collision;
      continue;
    }
    q = next;
    rec.samples.push_back(q);
  }
  return rec;
}

}  // namespace

int makePostures(std::uint64_t seed, const RecordingParams& rp, kinematics::PostureClusteringParams kp,
                 const std::string& out);

int main(int argc, char** argv) {
  std::uint64_t seed = 2007;
  RecordingParams rp;
  kinematics::PostureClusteringParams kp;
  kp.k = 100;
  std::string out = dataDirectory() + "/postures";
  CLI::App app{
      "Records natural arm postures for each arm and clusters them into the canonical postures of thesis "
      "§4.3.3: writes OUT/<side>_arm_samples.csv and OUT/<side>_arm_canonical.csv.",
      "domo_make_postures"};
  examples::addSeed(app, seed, "seed of the recording and the clustering");
  app.add_option("--samples", rp.samples, "postures recorded per arm")
      ->check(examples::wholeWithin(1, 1000000))
      ->capture_default_str();
  app.add_option("--k", kp.k, "canonical postures per arm (k-means k)")
      ->check(examples::wholeWithin(1, 100000))
      ->capture_default_str();
  app.add_option("--out", out, "output folder")->capture_default_str();
  if (const auto code = examples::parseCommandLine(app, argc, argv)) return *code;
  if (static_cast<std::size_t>(kp.k) > rp.samples) {
    std::cerr << "domo_make_postures: --k " << kp.k << " is more than the " << rp.samples << " samples\n";
    return 2;
  }
  return examples::reportErrors("domo_make_postures", [&] { return makePostures(seed, rp, kp, out); });
}

int makePostures(std::uint64_t seed, const RecordingParams& rp, kinematics::PostureClusteringParams kp,
                 const std::string& out) {
  examples::createFolder(out);

  const body::RobotModel model = body::RobotModel::loadDefault();
  Rng rng(seed);
  for (body::Side side : {body::Side::right, body::Side::left}) {
    const body::ArmModel arm(model, side);
    const kinematics::SwivelIK ik(arm);
    Rng arm_rng(rng.fork());
    const Recording rec = record(model, arm, rp, arm_rng);
    const std::string name(body::sideName(side));
    const std::string provenance = "made by domo_make_postures --seed " + std::to_string(seed) +
                                   " (examples/make_postures.cpp; procedure in docs/kinematics.md)";
    const std::string samples_path = out + "/" + name + "_arm_samples.csv";
    kinematics::writePostureFile(samples_path, side, rec.samples,
                                 {"libdomo: " + std::to_string(rec.samples.size()) + " natural postures of the " +
                                      name + " arm of data/domo.urdf (thesis §4.3.3), joint angles in rad",
                                  provenance,
                                  "guided random walk at 10 Hz; " + std::to_string(rec.rejected_collision) +
                                      " steps refused for body contact, " + std::to_string(rec.rejected_workspace) +
                                      " for leaving the workspace"},
                                 6);
    // cluster what the file holds, so the canonical set follows from the shipped samples alone
    kp.seed = seed;
    const std::vector<ArmVec> centres =
        kinematics::clusterPostures(kinematics::readPostureFile(samples_path, side), kp);
    const kinematics::CanonicalPostures table(ik, model, centres);
    kinematics::writePostureFile(out + "/" + name + "_arm_canonical.csv", side, centres,
                                 {"libdomo: the k = " + std::to_string(kp.k) + " canonical postures of the " + name +
                                      " arm (k-means over " + name + "_arm_samples.csv with seed " +
                                      std::to_string(seed) + ", dimensions 4, thesis §4.3.3), joint angles in rad",
                                  provenance});
    double mean_phi = 0.0;
    for (const auto& c : table.postures()) mean_phi += c.phi / static_cast<double>(table.size());
    std::printf(
        "%s arm: %zu samples (%zu refused for contact, %zu for workspace); %zu canonical postures, "
        "%zu usable (collision-free, within limits); mean swivel %.1f deg\n",
        name.c_str(), rec.samples.size(), rec.rejected_collision, rec.rejected_workspace, table.size(),
        table.usableCount(), mean_phi * 180.0 / M_PI);
  }
  std::printf("wrote %s/{right,left}_arm_{samples,canonical}.csv\n", out.c_str());
  return 0;
}
