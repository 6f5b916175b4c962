// A libFuzzer target over one loader case of tests/faults/loader_cases.cpp (the case is chosen at
// build time by DOMO_FUZZ_CASE; docs/reliability.md "Fuzzing"). A loader that crashes, hangs,
// throws anything but its documented error, or accepts an input holding a non-finite or
// inconsistent number aborts the run, and libFuzzer keeps the input.
//
// DOMO_FUZZ_WRITE_SEEDS=DIR writes the case's seed inputs into DIR first (tools/fuzz.sh makes the
// starting corpus that way, from the shipped data files).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "loader_cases.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  if (const char* dir = std::getenv("DOMO_FUZZ_WRITE_SEEDS")) {
    const auto seeds = domo::faults::loaderCase(DOMO_FUZZ_CASE).seeds();
    for (std::size_t i = 0; i < seeds.size(); ++i)
      std::ofstream(std::string(dir) + "/seed_" + std::to_string(i), std::ios::binary) << seeds[i];
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const domo::faults::LoaderCase& loader = domo::faults::loaderCase(DOMO_FUZZ_CASE);
  const domo::faults::LoadOutcome o = loader.load(std::string(reinterpret_cast<const char*>(data), size));
  if (!o.failure.empty()) {
    std::fprintf(stderr, "domo_fuzz_%s: %s\n", DOMO_FUZZ_CASE, o.failure.c_str());
    std::abort();
  }
  return 0;
}
