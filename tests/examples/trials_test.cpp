// The experiments' trial runner (examples/support/trials.hpp): shards, threads and records.
#include "support/trials.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>

using domo::examples::parseShard;
using domo::examples::readRecords;
using domo::examples::runTrials;
using domo::examples::Shard;

TEST(Trials, ShardsParseAndSplitTheTrialsWithoutOverlap) {
  const Shard s = parseShard("2/3");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 3);
  std::set<std::size_t> seen;
  for (int i = 1; i <= 3; ++i) {
    const Shard si = parseShard(std::to_string(i) + "/3");
    for (std::size_t k = 0; k < 10; ++k) {
      if (si.owns(k)) {
        EXPECT_TRUE(seen.insert(k).second) << k;
      }
    }
  }
  EXPECT_EQ(seen.size(), 10u);  // every trial in exactly one shard
  for (const char* bad : {"0/3", "4/3", "1/0", "a/2", "2", "1/2x", ""}) {
    EXPECT_THROW(parseShard(bad), std::invalid_argument) << bad;
  }
}

TEST(Trials, RunOnThreadsKeepTrialOrderAndWriteEveryRecord) {
  const std::string path = (std::filesystem::temp_directory_path() / "domo_trials_test.jsonl").string();
  std::atomic<int> running{0}, most{0};
  auto run = [&](std::size_t k) {
    const int now = ++running;
    int m = most.load();
    while (now > m && !most.compare_exchange_weak(m, now)) {
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5 + 3 * static_cast<int>(k % 3)));
    --running;
    return "{\"trial\": " + std::to_string(k) + "}";
  };
  const auto out = runTrials(9, parseShard("1/1"), 3, run, path);
  ASSERT_EQ(out.size(), 9u);
  for (std::size_t k = 0; k < 9; ++k) EXPECT_EQ(out[k], "{\"trial\": " + std::to_string(k) + "}");
  EXPECT_GT(most.load(), 1);  // trials ran at once
  EXPECT_LE(most.load(), 3);
  const auto lines = readRecords({path});
  EXPECT_EQ(std::set<std::string>(lines.begin(), lines.end()), std::set<std::string>(out.begin(), out.end()));
  // A shard runs only its trials.
  const auto shard = runTrials(9, parseShard("2/4"), 2, run, "");
  ASSERT_EQ(shard.size(), 2u);  // trials 1 and 5
  EXPECT_EQ(shard[0], "{\"trial\": 1}");
  EXPECT_EQ(shard[1], "{\"trial\": 5}");
  std::filesystem::remove(path);
}

TEST(Trials, AFailingTrialStopsTheRunAndIsReported) {
  auto run = [](std::size_t k) -> std::string {
    if (k == 2) throw std::runtime_error("trial 2 broke");
    return "{}";
  };
  try {
    runTrials(20, parseShard("1/1"), 2, run, "");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "trial 2 broke");
  }
  EXPECT_THROW(readRecords({"/nonexistent/records.jsonl"}), std::runtime_error);
  EXPECT_THROW(runTrials(1, parseShard("1/1"), 1, run, "/nonexistent/dir/records.jsonl"), std::runtime_error);
}

TEST(Trials, AProgramRunsItsTrialsOrReadsThemBackWithFrom) {
  namespace fs = std::filesystem;
  const std::string default_path = (fs::temp_directory_path() / "domo_trials_default.jsonl").string();
  const std::string given_path = (fs::temp_directory_path() / "domo_trials_given.jsonl").string();
  int calls = 0;
  auto run = [&](std::size_t k) {
    ++calls;
    return "{\"trial\": " + std::to_string(k) + "}";
  };
  domo::examples::TrialOptions o;  // no --records: the program's default file
  const domo::examples::TrialRun a = domo::examples::runOrReadTrials(o, 4, default_path, run);
  ASSERT_EQ(a.lines.size(), 4u);
  EXPECT_EQ(calls, 4);
  EXPECT_GT(a.wall_seconds, 0.0);
  EXPECT_EQ(readRecords({default_path}).size(), 4u);
  o.records = given_path;  // --records wins over the default
  o.shard = "2/2";
  const domo::examples::TrialRun b = domo::examples::runOrReadTrials(o, 4, default_path, run);
  EXPECT_EQ(b.lines, (std::vector<std::string>{"{\"trial\": 1}", "{\"trial\": 3}"}));
  EXPECT_EQ(readRecords({given_path}).size(), 2u);
  EXPECT_EQ(readRecords({default_path}).size(), 4u);  // untouched
  o.from = {default_path, given_path};                // --from: nothing runs, the records are read in file order
  calls = 0;
  const domo::examples::TrialRun c = domo::examples::runOrReadTrials(o, 4, default_path, run);
  EXPECT_EQ(calls, 0);
  EXPECT_EQ(c.lines.size(), 6u);
  EXPECT_EQ(c.wall_seconds, 0.0);
  fs::remove(default_path);
  fs::remove(given_path);
}
