// A seeded mutation campaign over libdomo's loaders (docs/reliability.md "Bad input"): each
// shipped data file (and a saved spatial distribution) is mutated a few hundred times — extreme
// numbers, flipped bytes, deleted, duplicated and truncated spans, deep nesting — and loaded. The
// loader must not crash, must throw only its documented error type, and whatever it accepts must
// hold only finite numbers (and give finite dynamics, predictions, probabilities): the checks of
// loader_cases.cpp, which the libFuzzer targets (fuzz/) share. Bounded: each campaign stops after
// its mutant count or its time budget, whichever comes first. Failing mutants are written to the
// temporary directory to be reproduced (and kept in tests/faults/regressions/<case>/ once fixed).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "loader_cases.hpp"
#include "mutator.hpp"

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

struct Tally {
  int mutants = 0, rejected = 0, accepted = 0;
  std::vector<std::string> failures;
};

Tally campaign(const std::string& name, std::uint64_t seed) {
  const LoaderCase& c = loaderCase(name);
  const std::vector<std::string> seeds = c.seeds();
  Tally t;
  if (seeds.empty()) {
    t.failures.push_back("no seed inputs");
    return t;
  }
  Mutator m(seed + kSeedShift);
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < kMutants; ++i) {
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > kBudgetSeconds) break;
    const std::string text = m.mutate(seeds[static_cast<std::size_t>(i) % seeds.size()]);
    ++t.mutants;
    const LoadOutcome o = c.load(text);
    if (o.rejected) ++t.rejected;
    if (!o.rejected && o.failure.empty()) ++t.accepted;
    if (!o.failure.empty() && t.failures.size() < 5) {
      const std::string keep = scratchPath(name + "_failure_" + std::to_string(i));
      std::ofstream(keep, std::ios::binary) << text;
      t.failures.push_back("mutant " + std::to_string(i) + " (" + keep + "): " + o.failure.substr(0, 400));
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

TEST(LoaderMutation, Urdf) { expectClean(campaign("urdf", 20261222)); }
#ifdef DOMO_FAULTS_WITH_SIM
TEST(LoaderMutation, Scenario) {
  ASSERT_GE(loaderCase("scenario").seeds().size(), 5u);
  expectClean(campaign("scenario", 7));
}
#endif
TEST(LoaderMutation, SvrModels) { expectClean(campaign("svr", 11)); }
TEST(LoaderMutation, ContactModel) { expectClean(campaign("contact", 13)); }
TEST(LoaderMutation, Postures) { expectClean(campaign("postures", 17)); }
TEST(LoaderMutation, SpatialDistribution) { expectClean(campaign("spatial_distribution", 19)); }
TEST(LoaderMutation, TipPriorAndItsParams) { expectClean(campaign("tip_prior", 23)); }

}  // namespace
}  // namespace domo::faults
