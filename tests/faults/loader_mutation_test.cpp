// A seeded mutation campaign over libdomo's loaders (docs/reliability.md "Bad input"): each
// shipped data file (and a saved spatial distribution) is mutated a few hundred times — extreme
// numbers, flipped bytes, deleted, duplicated and truncated spans, deep nesting — and loaded. The
// loader must not crash, must throw only its documented error type, and whatever it accepts must
// hold only finite numbers (and give finite dynamics, predictions, probabilities). Bounded: each
// campaign stops after its mutant count or its time budget, whichever comes first. Failing
// mutants are written to the temporary directory to be reproduced.
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <typeinfo>
#include <vector>

#include "domo/attention/spatial_distribution.hpp"
#include "domo/body/arm_model.hpp"
#include "domo/body/kinematics.hpp"
#include "domo/body/robot_model.hpp"
#include "domo/core/data_path.hpp"
#include "domo/core/random.hpp"
#include "domo/kinematics/canonical_postures.hpp"
#include "domo/kinematics/swivel_ik.hpp"
#include "domo/learning/contact_detect.hpp"
#include "domo/learning/support_vector_regressor.hpp"
#include "domo/tip/task_prior.hpp"
#include "mutator.hpp"
#ifdef DOMO_FAULTS_WITH_SIM
#include "domo/sim/scenario.hpp"
#endif

namespace domo::faults {
namespace {

// Per campaign; DOMO_FAULTS_MUTANTS and DOMO_FAULTS_SECONDS raise them for a longer search
// (e.g. 20000 and 60), DOMO_FAULTS_SEED shifts every campaign's seed.
double envNumber(const char* name, double def) {
  const char* v = std::getenv(name);
  return v && *v ? std::atof(v) : def;
}
const int kMutants = static_cast<int>(envNumber("DOMO_FAULTS_MUTANTS", 300));
const double kBudgetSeconds = envNumber("DOMO_FAULTS_SECONDS", 1.0);
const auto kSeedShift = static_cast<std::uint64_t>(envNumber("DOMO_FAULTS_SEED", 0));

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string scratch(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("domo_faults_" + std::to_string(::getpid()) + "_" + name)).string();
}

struct Tally {
  int mutants = 0, rejected = 0, accepted = 0;
  std::vector<std::string> failures;
};

// Mutates the seeds and loads each mutant with load(text) → T; Documented is the loader's error
// type; check(const T&) returns what is wrong with an accepted object ("" if nothing).
template <typename Documented, typename T>
Tally campaign(const std::string& name, const std::vector<std::string>& seeds, std::uint64_t seed,
               const std::function<T(const std::string&)>& load, const std::function<std::string(const T&)>& check) {
  Tally t;
  Mutator m(seed + kSeedShift);
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < kMutants; ++i) {
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > kBudgetSeconds) break;
    const std::string text = m.mutate(seeds[static_cast<std::size_t>(i) % seeds.size()]);
    ++t.mutants;
    std::string failure;
    try {
      const T loaded = load(text);
      ++t.accepted;
      const std::string problem = check(loaded);
      if (!problem.empty()) failure = "accepted garbage: " + problem;
    } catch (const Documented&) {
      ++t.rejected;
    } catch (const std::exception& e) {
      failure = std::string("undocumented ") + typeid(e).name() + ": " + e.what();
    } catch (...) {
      failure = "a non-std exception";
    }
    if (!failure.empty() && t.failures.size() < 5) {
      const std::string keep = scratch(name + "_failure_" + std::to_string(i));
      std::ofstream(keep, std::ios::binary) << text;
      t.failures.push_back("mutant " + std::to_string(i) + " (" + keep + "): " + failure.substr(0, 400));
    }
  }
  std::printf("[faults] %s: %d mutants, %d rejected, %d accepted, %zu failures\n", name.c_str(), t.mutants, t.rejected,
              t.accepted, t.failures.size());
  return t;
}

void expectClean(const Tally& t) {
  EXPECT_GE(t.mutants, 30) << "too few mutants ran in the budget";
  EXPECT_GT(t.rejected, 0) << "no mutant was rejected: the campaign is not reaching the checks";
  for (const std::string& f : t.failures) ADD_FAILURE() << f;
}

// A file-based loader as a text loader: the mutant is written to a scratch file first.
template <typename T>
std::function<T(const std::string&)> viaFile(const std::string& name, std::function<T(const std::string&)> load) {
  return [name, load](const std::string& text) {
    const std::string path = scratch(name);
    std::ofstream(path, std::ios::binary) << text;
    T r = load(path);
    std::remove(path.c_str());
    return r;
  };
}

std::string finiteOr(bool ok, const std::string& what) { return ok ? std::string() : what; }

TEST(LoaderMutation, Urdf) {
  const std::vector<std::string> seeds = {readText(std::string(DOMO_TEST_DATA_DIR) + "/urdf/minimal_valid.urdf"),
                                          readText(dataPath("domo.urdf"))};
  const Tally t = campaign<body::ModelError, body::RobotModel>(
      "urdf", seeds, 20261222,
      [](const std::string& text) { return body::RobotModel::fromString(text, "mutant.urdf"); },
      [](const body::RobotModel& m) -> std::string {
        for (const body::LinkInfo& l : m.links()) {
          if (!std::isfinite(l.mass) || l.mass < 0 || !l.com.allFinite() || !l.inertia.allFinite())
            return "link " + l.name + " has a non-finite mass, COM or inertia";
        }
        for (const body::JointInfo& j : m.joints()) {
          if (!j.origin.matrix().allFinite()) return "joint " + j.name + " origin";
          if (j.isMovable() && std::abs(j.axis.norm() - 1.0) > 1e-9) return "joint " + j.name + " axis is not unit";
        }
        body::RobotData d(m);
        VecX q = VecX::Zero(29);
        for (Eigen::Index i = 0; i < 29; ++i) {
          const double lo = m.lowerLimits()[i], hi = m.upperLimits()[i];
          if (std::isfinite(lo) && std::isfinite(hi)) q[i] = 0.5 * (lo + hi);
        }
        body::forwardKinematics(m, d, q);
        if (!body::computeMassMatrix(m, d).allFinite()) return "mass matrix is not finite";
        if (!body::computeGravityTorques(m, d).allFinite()) return "gravity torques are not finite";
        return {};
      });
  expectClean(t);
}

#ifdef DOMO_FAULTS_WITH_SIM
TEST(LoaderMutation, Scenario) {
  std::vector<std::string> seeds;
  for (const char* dir : {"sim/scenarios", "skills/scenarios"}) {
    for (const auto& e : std::filesystem::directory_iterator(dataPath(dir))) seeds.push_back(readText(e.path()));
  }
  ASSERT_GE(seeds.size(), 5u);
  const Tally t = campaign<sim::ScenarioError, sim::Scenario>(
      "scenario", seeds, 7, [](const std::string& text) { return sim::parseScenario(text, "mutant.json"); },
      [](const sim::Scenario& s) -> std::string {
        for (const sim::ObjectSpec& o : s.objects) {
          if (!o.position.allFinite() || !o.rpy.allFinite() || !o.size.allFinite() || !std::isfinite(o.diameter) ||
              !std::isfinite(o.length) || !(o.mass > 0) || !std::isfinite(o.mass) || !std::isfinite(o.friction))
            return "object " + o.name + " has a non-finite or non-positive number";
        }
        return finiteOr(s.table.position.allFinite() && s.shelf.position.allFinite() && s.person.position.allFinite() &&
                            std::isfinite(s.person.height) && std::isfinite(s.robot.base_height) &&
                            std::isfinite(s.duration),
                        "table, shelf, person or robot has a non-finite number");
      });
  expectClean(t);
}
#endif

TEST(LoaderMutation, SvrModels) {
  const std::vector<std::string> seeds = {readText(dataPath("learning/contact_gv.json")),
                                          readText(dataPath("learning/grasp_aperture.json"))};
  const Tally t = campaign<learning::ModelError, learning::SupportVectorRegressor>(
      "svr", seeds, 11,
      viaFile<learning::SupportVectorRegressor>(
          "svr.json", [](const std::string& p) { return learning::SupportVectorRegressor::load(p); }),
      [](const learning::SupportVectorRegressor& r) -> std::string {
        for (double v : {0.0, 1.0, -3.0}) {
          const VecX x = VecX::Constant(r.inputDimension(), v);
          double y = 0.0;
          if (r.predict(x, y) == Status::ok && !std::isfinite(y)) return "predicts a non-finite value";
        }
        return {};
      });
  expectClean(t);
}

TEST(LoaderMutation, ContactModel) {
  const std::vector<std::string> seeds = {readText(dataPath("learning/contact_force.json"))};
  const Tally t = campaign<learning::ModelError, learning::ContactForceModel>(
      "contact", seeds, 13,
      viaFile<learning::ContactForceModel>("contact.json",
                                           [](const std::string& p) { return learning::ContactForceModel::load(p); }),
      [](const learning::ContactForceModel& m) -> std::string {
        for (std::size_t i = 0; i < 6; ++i) {
          if (!std::isfinite(m.threshold[i]) || m.threshold[i] < 0) return "a threshold is not finite";
          for (const learning::ErrorHistogram* h : {&m.free[i], &m.contact[i]}) {
            if (!std::isfinite(h->min) || !std::isfinite(h->max) || !(h->max > h->min)) return "a histogram range";
            for (double c : h->counts) {
              if (!std::isfinite(c) || c < 0) return "a histogram count";
            }
          }
        }
        return {};
      });
  expectClean(t);
}

TEST(LoaderMutation, Postures) {
  static const body::RobotModel model = body::RobotModel::loadDefault();
  static const body::ArmModel arm(model, body::Side::right);
  static const kinematics::SwivelIK ik(arm);
  const std::vector<std::string> seeds = {readText(dataPath("postures/right_arm_canonical.csv"))};
  const Tally t = campaign<std::runtime_error, kinematics::CanonicalPostures>(
      "postures", seeds, 17,
      viaFile<kinematics::CanonicalPostures>(
          "postures.csv", [](const std::string& p) { return kinematics::CanonicalPostures::load(ik, model, p); }),
      [](const kinematics::CanonicalPostures& c) -> std::string {
        for (const kinematics::CanonicalPosture& p : c.postures()) {
          if (!p.q.allFinite() || p.q.cwiseAbs().maxCoeff() > kinematics::kMaxPostureAngle || !p.hand.allFinite() ||
              !p.elbow.allFinite())
            return "a posture with a non-finite or absurd angle";
        }
        return {};
      });
  expectClean(t);
}

std::string histogramProblem(const attention::SpatialDistribution::Histogram& h) {
  double sum = 0.0;
  h.forEachBin([&](const auto&, double w) { sum += w; });
  if (!std::isfinite(h.totalWeight()) || h.totalWeight() < 0) return "the total weight is not finite";
  if (std::abs(sum - h.totalWeight()) > 1e-6 * std::max(1.0, sum)) return "the total weight disagrees with the bins";
  return {};
}

TEST(LoaderMutation, SpatialDistribution) {
  // A decaying distribution of faces and a plain (Δw = 0) one, saved by the library itself.
  std::vector<std::string> seeds;
  for (double decay : {0.02, 0.0}) {
    attention::SpatialDistributionParams p;
    p.bins = 20;
    p.decay_per_second = decay;
    attention::SpatialDistribution d(p);
    Rng rng(3);
    for (int i = 0; i < 40; ++i) d.add(attention::SesPoint{rng.normal(0.2, 0.3), rng.normal(-0.1, 0.2), 1.0}, 0.5 * i);
    const std::string path = scratch("seed_distribution.txt");
    d.save(path);
    seeds.push_back(readText(path));
    std::remove(path.c_str());
  }
  const Tally t = campaign<std::runtime_error, attention::SpatialDistribution>(
      "spatial_distribution", seeds, 19,
      viaFile<attention::SpatialDistribution>(
          "distribution.txt", [](const std::string& p) { return attention::SpatialDistribution::load(p); }),
      [](const attention::SpatialDistribution& d) -> std::string {
        const auto peak = d.argmax();
        if (peak && !(d.probability(*peak) >= 0.0 && d.probability(*peak) <= 1.0))
          return "the peak's probability is not in [0, 1]";
        return histogramProblem(d.histogram());
      });
  expectClean(t);
}

TEST(LoaderMutation, TipPriorAndItsParams) {
  const std::vector<std::string> seeds = {readText(dataPath("tip_priors/bottle.tipprior")),
                                          readText(dataPath("tip_priors/hose.tipprior"))};
  const Tally t = campaign<std::runtime_error, tip::TaskPrior>(
      "tip_prior", seeds, 23,
      viaFile<tip::TaskPrior>("prior.tipprior", [](const std::string& p) { return tip::TaskPrior::load(p); }),
      [](const tip::TaskPrior& prior) -> std::string {
        const tip::TaskPriorParams& p = prior.params();
        if (!std::isfinite(prior.totalWeight()) || prior.totalWeight() < 0) return "the total weight is not finite";
        if (!std::isfinite(p.k_ray + p.min_wrist_rotation + p.k_d + p.min_radius + p.max_radius + p.kmeans_separation))
          return "a parameter is not finite";
        if (prior.expectedTip()) {
          const double pr = prior.probability(*prior.expectedTip());
          if (!(pr >= 0.0 && pr <= 1.0)) return "the expected tip's probability is not in [0, 1]";
        }
        return {};
      });
  expectClean(t);
}

}  // namespace
}  // namespace domo::faults
