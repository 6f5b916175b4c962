// The task-specific prior p(x_t | q) of thesis §9.4 (Eq. 9.11 and Eq. 9.12).
#include "domo/tip/task_prior.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "domo/core/se3.hpp"
#include "test_data.hpp"

namespace domo::tip {
namespace {

namespace fs = std::filesystem;

TEST(TaskPrior, BinsAreEq911CubesOfKdOverKbCentredOnTheHand) {
  const TaskPrior prior("t");  // k_b = 64 over k_d = 0.5 m: bins of 7.8125 mm, cube [−0.25, 0.25)³
  const auto b = prior.binOf(Vec3(0.0, 0.1, -0.2));
  ASSERT_TRUE(b);
  // floor((0.0 + 0.25)/0.0078125) = 32, floor(0.35/0.0078125) = 44.8 → 44, floor(0.05/…) = 6.4 → 6.
  EXPECT_EQ((*b)[0], 32);
  EXPECT_EQ((*b)[1], 44);
  EXPECT_EQ((*b)[2], 6);
  EXPECT_NEAR((prior.binCentre(*b) - Vec3(0.00390625, 0.09765625, -0.19921875)).norm(), 0.0, 1e-12);
  EXPECT_FALSE(prior.binOf(Vec3(0.25, 0.0, 0.0)));  // the cube's far faces are outside
  EXPECT_TRUE(prior.binOf(Vec3(-0.25, 0.0, 0.0)));
  EXPECT_FALSE(prior.binOf(Vec3(std::nan(""), 0.0, 0.0)));
}

TEST(TaskPrior, WeightIsZeroNearTheHandAndFarFromIt) {
  const TaskPrior prior("t");  // 50 mm < ‖x‖ < 500 mm
  EXPECT_EQ(prior.weight(Vec3(0.049, 0, 0)), 0.0);
  EXPECT_EQ(prior.weight(Vec3(0.051, 0, 0)), 1.0);
  EXPECT_EQ(prior.weight(Vec3(0.2, 0.2, 0.2)), 1.0);
  EXPECT_EQ(prior.weight(Vec3(0.3, 0.3, 0.3)), 0.0);  // 520 mm
}

TEST(TaskPrior, Eq912IsTheNormalisedBinWeight) {
  TaskPrior prior("t");
  const Vec3 a(0.1, 0.1, 0.1), b(-0.1, 0.05, 0.0);
  EXPECT_TRUE(prior.add(a));
  EXPECT_TRUE(prior.add(a + Vec3(0.001, 0.001, 0.001)));  // same bin
  EXPECT_TRUE(prior.add(b));
  EXPECT_FALSE(prior.add(Vec3(0.01, 0.0, 0.0)));  // w = 0
  EXPECT_FALSE(prior.add(Vec3(0.3, 0.0, 0.0)));   // outside the cube
  EXPECT_DOUBLE_EQ(prior.totalWeight(), 3.0);
  EXPECT_DOUBLE_EQ(prior.probability(a), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(prior.probability(b), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(prior.probability(Vec3(0.0, -0.1, 0.1)), 0.0);
  ASSERT_TRUE(prior.expectedTip());
  EXPECT_NEAR((*prior.expectedTip() - prior.binCentre(*prior.binOf(a))).norm(), 0.0, 1e-12);
}

std::vector<TipObservation> detections(const synthetic::WristRig& rig, const std::vector<Vec3>& points, int n,
                                       std::uint64_t seed) {
  Rng rng(seed);
  std::vector<TipObservation> obs;
  int k = 0;
  for (const auto& s : rig.ramp(n, rng))
    obs.push_back(synthetic::detectTip(rig, s, points[k++ % points.size()], {5.0, 0.0}, rng));
  return obs;
}

TEST(TaskPrior, RayPairsFollowTheSection942Rules) {
  const synthetic::WristRig rig({}, synthetic::CalibrationError::none());
  const vision::PinholeCamera& cam = rig.camera();
  const Vec3 tip(0.0, 0.15, 0.02);
  auto view = [&](double roll, double pitch, const Vec3& x) {
    const auto s = rig.sample(0.0, roll, pitch);
    return TipObservation{*cam.project(s.T_C_H_model * x), s.T_C_H_model};
  };
  // Two exact views 20° apart meet at the tip; 10° apart is too little wrist rotation; a detection
  // 20 px off passes the tip ray farther than k_ray = 10 mm.
  RayPairStats st;
  auto X = collectRayPairCandidates(cam.intrinsics(), {view(0.0, 0.0, tip), view(0.35, 0.0, tip)}, {}, &st);
  ASSERT_EQ(X.size(), 1u);
  EXPECT_NEAR((X[0] - tip).norm(), 0.0, 1e-6);
  EXPECT_EQ(st.pairs, 1);
  X = collectRayPairCandidates(cam.intrinsics(), {view(0.0, 0.0, tip), view(0.17, 0.0, tip)}, {}, &st);
  EXPECT_TRUE(X.empty());
  EXPECT_EQ(st.small_rotation, 1);
  TipObservation off = view(0.35, 0.3, tip);
  off.pixel += Vec2(20.0, 0.0);
  X = collectRayPairCandidates(cam.intrinsics(), {view(0.0, 0.0, tip), off}, {}, &st);
  EXPECT_TRUE(X.empty());
  EXPECT_EQ(st.too_far_apart, 1);
  // n detections give n(n−1)/2 pairs.
  collectRayPairCandidates(cam.intrinsics(), detections(rig, {tip}, 50, 1), {}, &st);
  EXPECT_EQ(st.pairs, 50 * 49 / 2);
  EXPECT_EQ(st.pairs, st.small_rotation + st.not_on_rays + st.too_far_apart + st.accepted);
  EXPECT_GT(st.accepted, 200);
}

TEST(TaskPrior, TheClusterNearestTheHandIsDropped) {
  // A dense hand cluster (more candidates than the tip's) and a tip cluster: without the 2-means
  // the maximum is on the hand; with it, on the tip.
  Rng rng(4);
  const Vec3 hand(0.06, 0.02, 0.04), tip(0.02, 0.2, 0.0);
  std::vector<Vec3> X;
  for (int i = 0; i < 300; ++i) X.push_back(hand + rng.normal3(0.003));
  for (int i = 0; i < 200; ++i) X.push_back(tip + rng.normal3(0.004));
  for (int i = 0; i < 100; ++i) X.push_back(rng.uniformInBox(Vec3::Constant(-0.25), Vec3::Constant(0.25)));
  TaskPriorParams keep;
  keep.drop_hand_cluster = false;
  const TaskPrior plain = TaskPrior::fromCandidates("t", X, keep);
  EXPECT_LT((*plain.expectedTip() - hand).norm(), 0.01);
  TaskPriorClusters cl;
  const TaskPrior prior = TaskPrior::fromCandidates("t", X, {}, &cl);
  ASSERT_TRUE(prior.expectedTip());
  EXPECT_LT((*prior.expectedTip() - tip).norm(), 0.01);
  EXPECT_LT((cl.centres[1] - hand).norm(), 0.03);
  EXPECT_LT((cl.centres[0] - tip).norm(), 0.03);
  EXPECT_GE(cl.dropped.size(), 300u);
  EXPECT_EQ(cl.kept.size() + cl.dropped.size() + cl.outside.size(), X.size());
}

double priorError(const synthetic::WristRig& rig, const synthetic::TaskCategory& cat, int trial, bool drop,
                  Vec3* x_q = nullptr) {
  // §9.4.2: three objects of a category, 50 detections each (tip, hand, false detections).
  std::vector<std::vector<TipObservation>> objects;
  for (std::size_t k = 0; k < cat.objects.size(); ++k) {
    Rng rng(1000 * trial + 10 * k + 7);
    std::vector<TipObservation> obs;
    for (const auto& s : rig.ramp(50, rng))
      obs.push_back(synthetic::detectForPrior(rig, s, cat.objects[k].tip, {}, rng));
    objects.push_back(obs);
  }
  TaskPriorParams p;
  p.drop_hand_cluster = drop;
  const TaskPrior prior = TaskPrior::learn(cat.name, rig.camera().intrinsics(), objects, p);
  if (!prior.expectedTip()) return 1.0;
  if (x_q) *x_q = *prior.expectedTip();
  double nearest = 1.0;
  for (const auto& o : cat.objects) nearest = std::min(nearest, (*prior.expectedTip() - o.tip).norm());
  return nearest;
}

TEST(TaskPrior, LearnsWhereTheCategoryTipsAre) {
  // With the hand hiding the tip half the time, x_q lands within 30 mm of one of the category's
  // tips in most trials, and dropping the cluster nearest the hand is what makes it so.
  const synthetic::WristRig rig({}, synthetic::CalibrationError::none());
  int with = 0, without = 0;
  for (const auto& cat : synthetic::thesisTaskCategories()) {
    int ok = 0;
    for (int trial = 0; trial < 10; ++trial) {
      Vec3 x_q = Vec3::Zero();
      const double err = priorError(rig, cat, trial, true, &x_q);
      ok += err < 0.03;
      without += priorError(rig, cat, trial, false) < 0.03;
      if (err < 0.03) {  // ... and closer to its own tips than to any other category's
        for (const auto& other : synthetic::thesisTaskCategories()) {
          if (other.name == cat.name) continue;
          for (const auto& o : other.objects) EXPECT_GT((x_q - o.tip).norm(), err) << cat.name << " vs " << o.name;
        }
      }
    }
    EXPECT_GE(ok, 6) << cat.name;
    with += ok;
  }
  EXPECT_GE(with, 32);
  EXPECT_LT(without, with - 8);
}

TEST(TaskPrior, SavesAndLoadsPerCategory) {
  const fs::path dir = fs::temp_directory_path() / "domo_task_prior_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  Rng rng(5);
  TaskPriorLibrary lib;
  for (const char* name : {"shelf_place", "point"}) {
    std::vector<Vec3> X;
    const Vec3 c = rng.uniformInBox(Vec3(0.05, 0.05, 0.0), Vec3(0.15, 0.2, 0.05));
    for (int i = 0; i < 100; ++i) X.push_back(c + rng.normal3(0.01));
    lib.add(TaskPrior::fromCandidates(name, X));
  }
  lib.save(dir.string());
  const TaskPriorLibrary back = TaskPriorLibrary::load(dir.string());
  ASSERT_EQ(back.size(), 2u);
  for (const std::string name : {"shelf_place", "point"}) {
    const TaskPrior* a = lib.find(name);
    const TaskPrior* b = back.find(name);
    ASSERT_TRUE(a && b) << name;
    EXPECT_EQ(*a->expectedTip(), *b->expectedTip());
    EXPECT_EQ(a->occupiedBins(), b->occupiedBins());
    EXPECT_DOUBLE_EQ(a->probability(*a->expectedTip()), b->probability(*a->expectedTip()));
  }
  EXPECT_EQ(back.find("insert"), nullptr);
  fs::remove_all(dir);
}

std::string writeFile(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / name;
  std::ofstream(p) << text;
  return p.string();
}

TEST(TaskPrior, LoadNamesTheFileTheLineAndTheProblem) {
  TaskPrior good("insert");
  good.add(Vec3(0.0, 0.2, 0.0));
  const std::string path = (fs::temp_directory_path() / "domo_prior_good.tipprior").string();
  good.save(path);
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto expectError = [&](const std::string& bad, const std::string& needle) {
    const std::string p = writeFile("domo_prior_bad.tipprior", bad);
    try {
      TaskPrior::load(p);
      ADD_FAILURE() << "no error for " << needle;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expectError("not a prior\n", "line 1");
  std::string t = text;
  t.replace(t.find("k_b 64"), 6, "k_b -3");
  expectError(t, "k_b must be");
  t = text;
  t.replace(t.find("\n32 57 32 1"), 11, "\n32 99 32 1");
  expectError(t, "bin index out of range");
  t = text.substr(0, text.find("bins"));
  expectError(t, "missing 'bins'");
  t = text;
  t.replace(t.find("category insert"), 15, "category in sert");
  expectError(t, "line 2");
  EXPECT_THROW(TaskPrior::load("/nonexistent/prior.tipprior"), std::runtime_error);
  EXPECT_NO_THROW(TaskPrior::load(path));
}

TEST(TaskPrior, RejectsBadCategoriesAndParameters) {
  EXPECT_THROW(TaskPrior(""), std::invalid_argument);
  EXPECT_THROW(TaskPrior("shelf place"), std::invalid_argument);
  EXPECT_THROW(TaskPrior("../x"), std::invalid_argument);
  TaskPriorParams p;
  p.k_b = 0;
  EXPECT_THROW(TaskPrior("t", p), std::invalid_argument);
  p = {};
  p.min_radius = 0.6;
  EXPECT_THROW(TaskPrior("t", p), std::invalid_argument);
}

}  // namespace
}  // namespace domo::tip
