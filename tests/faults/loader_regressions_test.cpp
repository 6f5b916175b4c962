// Every input kept in tests/faults/regressions/<case>/ — what a fuzzer or the mutation campaign
// once found, and the hostile inputs of docs/reliability.md "Bad input" — loaded by its loader
// case: each must be handled (rejected with the documented error, or accepted clean). A new
// finding is added as a file here with the fix.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "loader_cases.hpp"

namespace domo::faults {
namespace {

TEST(LoaderRegressions, EveryKeptInputIsHandled) {
  const std::filesystem::path root = std::filesystem::path(DOMO_FAULTS_REGRESSIONS_DIR);
  ASSERT_TRUE(std::filesystem::is_directory(root)) << root;
  int inputs = 0;
  for (const auto& dir : std::filesystem::directory_iterator(root)) {
    if (!dir.is_directory()) continue;
    const std::string name = dir.path().filename().string();
#ifndef DOMO_FAULTS_WITH_SIM
    if (name == "scenario") continue;
#endif
    const LoaderCase& c = loaderCase(name);  // a directory must name a case
    for (const auto& f : std::filesystem::directory_iterator(dir.path())) {
      if (!f.is_regular_file() || f.path().filename().string().rfind("README", 0) == 0) continue;
      ++inputs;
      const LoadOutcome o = c.load(readText(f.path().string()));
      EXPECT_TRUE(o.failure.empty()) << f.path() << ": " << o.failure;
      EXPECT_TRUE(o.rejected) << f.path() << " was accepted: every kept input is hostile";
    }
  }
  EXPECT_GE(inputs, 6) << "the regression inputs are missing";
}

TEST(LoaderRegressions, TheSeedsLoadClean) {
  // The fuzzers start from these; a seed that is rejected would make the corpus useless.
  for (const LoaderCase& c : loaderCases()) {
    for (const std::string& s : c.seeds()) {
      const LoadOutcome o = c.load(s);
      EXPECT_FALSE(o.rejected) << c.name << ": a seed is rejected";
      EXPECT_TRUE(o.failure.empty()) << c.name << ": " << o.failure;
    }
  }
}

}  // namespace
}  // namespace domo::faults
