#include "support/trials.hpp"

#include <atomic>
#include <chrono>
#include <exception>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace domo::examples {

Shard parseShard(const std::string& text) {
  const std::size_t slash = text.find('/');
  auto bad = [&](const char* why) { throw std::invalid_argument("--shard " + text + ": " + why); };
  if (slash == std::string::npos) bad("must be i/n");
  Shard s;
  try {
    std::size_t used = 0;
    s.index = std::stoi(text.substr(0, slash), &used);
    if (used != slash) bad("must be i/n with whole numbers");
    const std::string n = text.substr(slash + 1);
    s.count = std::stoi(n, &used);
    if (used != n.size()) bad("must be i/n with whole numbers");
  } catch (const std::logic_error&) {
    bad("must be i/n with whole numbers");
  }
  if (s.count < 1 || s.index < 1 || s.index > s.count) bad("needs 1 <= i <= n");
  return s;
}

void addTrialOptions(CLI::App& app, TrialOptions& o) {
  app.add_option("--jobs", o.jobs, "trials run at once (threads, one simulated robot each)")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  app.add_option("--shard", o.shard, "run only shard i of n of the trials (trial k is in shard k mod n + 1)")
      ->capture_default_str()
      ->check([](const std::string& v) {
        try {
          parseShard(v);
        } catch (const std::invalid_argument& e) {
          return std::string(e.what());
        }
        return std::string();
      });
  app.add_option("--records", o.records, "JSON-lines file for this run's trial records");
  app.add_option("--from", o.from, "make the report from these records files (e.g. every shard's) without running")
      ->check(CLI::ExistingFile);
}

std::vector<std::string> runTrials(std::size_t count, const Shard& shard, int jobs,
                                   const std::function<std::string(std::size_t)>& run,
                                   const std::string& records_path) {
  std::vector<std::size_t> mine;
  for (std::size_t k = 0; k < count; ++k) {
    if (shard.owns(k)) mine.push_back(k);
  }
  std::vector<std::string> out(mine.size());
  std::ofstream records;
  if (!records_path.empty()) {
    records.open(records_path, std::ios::trunc);
    if (!records) throw std::runtime_error("cannot write the records file " + records_path);
  }
  std::mutex mutex;
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::exception_ptr error;
  auto worker = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= mine.size() || stop) return;
      try {
        std::string r = run(mine[i]);
        const std::lock_guard<std::mutex> lock(mutex);
        if (records.is_open()) {
          records << r << "\n";
          records.flush();
        }
        out[i] = std::move(r);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        stop = true;
        return;
      }
    }
  };
  const int n = std::max(1, std::min<int>(jobs, static_cast<int>(mine.size())));
  std::vector<std::thread> threads;
  for (int t = 1; t < n; ++t) threads.emplace_back(worker);
  worker();
  for (std::thread& t : threads) t.join();
  if (error) std::rethrow_exception(error);
  if (records.is_open() && !records) throw std::runtime_error("writing the records file " + records_path + " failed");
  return out;
}

std::vector<std::string> readRecords(const std::vector<std::string>& files) {
  std::vector<std::string> out;
  for (const std::string& f : files) {
    std::ifstream in(f);
    if (!in) throw std::runtime_error("cannot read the records file " + f);
    std::string line;
    while (std::getline(in, line)) {
      if (!line.empty()) out.push_back(line);
    }
  }
  return out;
}

TrialRun runOrReadTrials(const TrialOptions& options, std::size_t count, const std::string& default_records,
                         const std::function<std::string(std::size_t)>& run) {
  TrialRun r;
  if (!options.from.empty()) {
    r.lines = readRecords(options.from);
    return r;
  }
  const auto wall0 = std::chrono::steady_clock::now();
  r.lines = runTrials(count, parseShard(options.shard), options.jobs, run,
                      options.records.empty() ? default_records : options.records);
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return r;
}

}  // namespace domo::examples
