#pragma once
// Experiments as independent trials: run on several threads (--jobs), split across machines
// (--shard i/n), each trial's result kept as one JSON line in a records file, and the report made
// from the records (--from merges the shards' files), never from numbers typed in.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace domo::examples {

/// Which trials this run owns: trial k belongs to shard (k mod count), shards numbered from 1.
struct Shard {
  int index = 1;  // 1-based
  int count = 1;
  bool owns(std::size_t trial) const noexcept {
    return static_cast<int>(trial % static_cast<std::size_t>(count)) + 1 == index;
  }
};

/// Parses "i/n" with 1 <= i <= n; throws std::invalid_argument naming the problem.
Shard parseShard(const std::string& text);

struct TrialOptions {
  int jobs = 1;                   // trials run at once, one thread and one simulated robot each
  std::string shard = "1/1";      // "i/n"
  std::string records;            // JSON-lines file of this run's trials ("" = <report dir>/<name>.jsonl)
  std::vector<std::string> from;  // make the report from these records files instead of running
};

/// Adds --jobs, --shard, --records and --from to `app`.
void addTrialOptions(CLI::App& app, TrialOptions& options);

/// Runs run(k) for every trial k < count that `shard` owns, `jobs` at a time. Each returns its
/// record (one line of JSON, no newline), appended to `records_path` as soon as it is done (the
/// file is truncated first). Returns the records in trial order. An exception in a trial stops the
/// run after the trials under way and is rethrown.
std::vector<std::string> runTrials(std::size_t count, const Shard& shard, int jobs,
                                   const std::function<std::string(std::size_t)>& run, const std::string& records_path);

/// The non-empty lines of the records files, in file order; throws std::runtime_error for a file
/// that cannot be read.
std::vector<std::string> readRecords(const std::vector<std::string>& files);

/// What an experiment's trials gave: one JSON line per trial, and the wall time they took (0 when the
/// records were read back with --from).
struct TrialRun {
  std::vector<std::string> lines;
  double wall_seconds = 0.0;
};

/// An experiment program's run: with options.from, the records of those files; otherwise runTrials over
/// `count` trials with the options' shard and jobs, recorded in options.records or, when that is empty,
/// `default_records`.
TrialRun runOrReadTrials(const TrialOptions& options, std::size_t count, const std::string& default_records,
                         const std::function<std::string(std::size_t)>& run);

}  // namespace domo::examples
