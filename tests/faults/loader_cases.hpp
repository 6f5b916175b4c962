#pragma once
// libdomo's loaders as cases of one shape, shared by the seeded mutation campaign
// (loader_mutation_test.cpp), the kept regression inputs (loader_regressions_test.cpp) and the
// libFuzzer targets (fuzz/): each case loads a text, and a loader that crashes, throws anything but
// its documented error type, or accepts something holding a non-finite or inconsistent number is a
// failure (docs/reliability.md "Bad input").
#include <functional>
#include <string>
#include <vector>

namespace domo::faults {

/// What one input did to a loader.
struct LoadOutcome {
  bool rejected = false;  // the loader threw its documented error
  std::string failure;    // empty: no failure (rejected, or accepted and clean)
};

struct LoaderCase {
  std::string name;                                     // "urdf", "scenario", "svr", "contact", "postures", ...
  std::function<std::vector<std::string>()> seeds;      // valid inputs the campaign and the fuzzer start from
  std::function<LoadOutcome(const std::string&)> load;  // never throws
};

/// Every case (the scenario case only when built with domo::sim, DOMO_FAULTS_WITH_SIM).
const std::vector<LoaderCase>& loaderCases();
/// The case called `name`; throws std::invalid_argument listing the names.
const LoaderCase& loaderCase(const std::string& name);

/// A scratch path in the temporary directory, unique to this process.
std::string scratchPath(const std::string& name);
std::string readText(const std::string& path);

}  // namespace domo::faults
