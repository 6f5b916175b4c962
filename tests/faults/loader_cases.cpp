#include "loader_cases.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <typeinfo>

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
#ifdef DOMO_FAULTS_WITH_SIM
#include "domo/sim/scenario.hpp"
#endif

namespace domo::faults {

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string scratchPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("domo_faults_" + std::to_string(::getpid()) + "_" + name)).string();
}

namespace {

// Loads `text` with load(text) → T; Documented is the loader's error type; check(const T&) says what
// is wrong with an accepted object ("" if nothing).
template <typename Documented, typename T, typename Load, typename Check>
LoadOutcome attempt(const std::string& text, const Load& load, const Check& check) {
  LoadOutcome o;
  try {
    const T loaded = load(text);
    const std::string problem = check(loaded);
    if (!problem.empty()) o.failure = "accepted garbage: " + problem;
  } catch (const Documented&) {
    o.rejected = true;
  } catch (const std::exception& e) {
    o.failure = std::string("undocumented ") + typeid(e).name() + ": " + e.what();
  } catch (...) {
    o.failure = "a non-std exception";
  }
  return o;
}

// A file-based loader fed a text: the text is written to a scratch file first.
template <typename T, typename Load>
T viaFile(const std::string& name, const std::string& text, const Load& load) {
  const std::string path = scratchPath(name);
  std::ofstream(path, std::ios::binary) << text;
  struct Remove {
    const std::string& p;
    ~Remove() { std::remove(p.c_str()); }
  } remove{path};
  return load(path);
}

std::string finiteOr(bool ok, const std::string& what) { return ok ? std::string() : what; }

LoadOutcome loadUrdf(const std::string& text) {
  return attempt<body::ModelError, body::RobotModel>(
      text, [](const std::string& t) { return body::RobotModel::fromString(t, "mutant.urdf"); },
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
}

#ifdef DOMO_FAULTS_WITH_SIM
LoadOutcome loadScenario(const std::string& text) {
  return attempt<sim::ScenarioError, sim::Scenario>(
      text, [](const std::string& t) { return sim::parseScenario(t, "mutant.json"); },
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
}
#endif

LoadOutcome loadSvr(const std::string& text) {
  return attempt<learning::ModelError, learning::SupportVectorRegressor>(
      text,
      [](const std::string& t) {
        return viaFile<learning::SupportVectorRegressor>(
            "svr.json", t, [](const std::string& p) { return learning::SupportVectorRegressor::load(p); });
      },
      [](const learning::SupportVectorRegressor& r) -> std::string {
        for (double v : {0.0, 1.0, -3.0}) {
          const VecX x = VecX::Constant(r.inputDimension(), v);
          double y = 0.0;
          if (r.predict(x, y) == Status::ok && !std::isfinite(y)) return "predicts a non-finite value";
        }
        return {};
      });
}

LoadOutcome loadContactModel(const std::string& text) {
  return attempt<learning::ModelError, learning::ContactForceModel>(
      text,
      [](const std::string& t) {
        return viaFile<learning::ContactForceModel>(
            "contact.json", t, [](const std::string& p) { return learning::ContactForceModel::load(p); });
      },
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
}

LoadOutcome loadPostures(const std::string& text) {
  static const body::RobotModel model = body::RobotModel::loadDefault();
  static const body::ArmModel arm(model, body::Side::right);
  static const kinematics::SwivelIK ik(arm);
  return attempt<std::runtime_error, kinematics::CanonicalPostures>(
      text,
      [](const std::string& t) {
        return viaFile<kinematics::CanonicalPostures>(
            "postures.csv", t, [](const std::string& p) { return kinematics::CanonicalPostures::load(ik, model, p); });
      },
      [](const kinematics::CanonicalPostures& c) -> std::string {
        for (const kinematics::CanonicalPosture& p : c.postures()) {
          if (!p.q.allFinite() || p.q.cwiseAbs().maxCoeff() > kinematics::kMaxPostureAngle || !p.hand.allFinite() ||
              !p.elbow.allFinite())
            return "a posture with a non-finite or absurd angle";
        }
        return {};
      });
}

std::string histogramProblem(const attention::SpatialDistribution::Histogram& h) {
  double sum = 0.0;
  h.forEachBin([&](const auto&, double w) { sum += w; });
  if (!std::isfinite(h.totalWeight()) || h.totalWeight() < 0) return "the total weight is not finite";
  if (std::abs(sum - h.totalWeight()) > 1e-6 * std::max(1.0, sum)) return "the total weight disagrees with the bins";
  return {};
}

// A decaying distribution of faces and a plain (Δw = 0) one, saved by the library itself.
std::vector<std::string> spatialSeeds() {
  std::vector<std::string> seeds;
  for (double decay : {0.02, 0.0}) {
    attention::SpatialDistributionParams p;
    p.bins = 20;
    p.decay_per_second = decay;
    attention::SpatialDistribution d(p);
    Rng rng(3);
    for (int i = 0; i < 40; ++i) d.add(attention::SesPoint{rng.normal(0.2, 0.3), rng.normal(-0.1, 0.2), 1.0}, 0.5 * i);
    const std::string path = scratchPath("seed_distribution.txt");
    d.save(path);
    seeds.push_back(readText(path));
    std::remove(path.c_str());
  }
  return seeds;
}

LoadOutcome loadSpatialDistribution(const std::string& text) {
  return attempt<std::runtime_error, attention::SpatialDistribution>(
      text,
      [](const std::string& t) {
        return viaFile<attention::SpatialDistribution>(
            "distribution.txt", t, [](const std::string& p) { return attention::SpatialDistribution::load(p); });
      },
      [](const attention::SpatialDistribution& d) -> std::string {
        const auto peak = d.argmax();
        if (peak && !(d.probability(*peak) >= 0.0 && d.probability(*peak) <= 1.0))
          return "the peak's probability is not in [0, 1]";
        return histogramProblem(d.histogram());
      });
}

LoadOutcome loadTipPrior(const std::string& text) {
  return attempt<std::runtime_error, tip::TaskPrior>(
      text,
      [](const std::string& t) {
        return viaFile<tip::TaskPrior>("prior.tipprior", t,
                                       [](const std::string& p) { return tip::TaskPrior::load(p); });
      },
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
}

std::vector<std::string> files(std::initializer_list<std::string> paths) {
  std::vector<std::string> v;
  for (const std::string& p : paths) v.push_back(readText(p));
  return v;
}

std::vector<LoaderCase> makeCases() {
  std::vector<LoaderCase> c;
  c.push_back({"urdf",
               [] {
                 return files({std::string(DOMO_FAULTS_DATA_DIR) + "/urdf/minimal_valid.urdf", dataPath("domo.urdf")});
               },
               loadUrdf});
#ifdef DOMO_FAULTS_WITH_SIM
  c.push_back({"scenario",
               [] {
                 std::vector<std::string> seeds;
                 for (const char* dir : {"sim/scenarios", "skills/scenarios"}) {
                   for (const auto& e : std::filesystem::directory_iterator(dataPath(dir)))
                     seeds.push_back(readText(e.path().string()));
                 }
                 return seeds;
               },
               loadScenario});
#endif
  c.push_back({"svr",
               [] {
                 return files({dataPath("learning/contact_gv.json"), dataPath("learning/grasp_aperture.json")});
               },
               loadSvr});
  c.push_back({"contact", [] { return files({dataPath("learning/contact_force.json")}); }, loadContactModel});
  c.push_back({"postures", [] { return files({dataPath("postures/right_arm_canonical.csv")}); }, loadPostures});
  c.push_back({"spatial_distribution", spatialSeeds, loadSpatialDistribution});
  c.push_back({"tip_prior",
               [] {
                 return files({dataPath("tip_priors/bottle.tipprior"), dataPath("tip_priors/hose.tipprior")});
               },
               loadTipPrior});
  return c;
}

}  // namespace

const std::vector<LoaderCase>& loaderCases() {
  static const std::vector<LoaderCase> cases = makeCases();
  return cases;
}

const LoaderCase& loaderCase(const std::string& name) {
  std::string names;
  for (const LoaderCase& c : loaderCases()) {
    if (c.name == name) return c;
    names += (names.empty() ? "" : ", ") + c.name;
  }
  throw std::invalid_argument("loaderCase: unknown case '" + name + "' (one of: " + names + ")");
}

}  // namespace domo::faults
