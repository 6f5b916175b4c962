// domo_contact_experiment: how well ContactDetect (thesis §7.2) detects contact on the simulated
// arm, with the shipped models of data/learning/ (written by domo_train_contact).
//
//  * pushes (2-20 N, six directions, on the palm or the forearm) and grabs (holding the wrist, or
//    pulling it 5 or 10 cm in six directions) while the arm is still or mid-reach, at Kps 0.2, 0.5
//    and 0.8: detected or not, and the latency, by the motion detector (§7.2.1), the force
//    detector (§7.2.2) and ContactDetect (both);
//  * free reaching at Kps 0.2, 0.3, 0.5, 0.8 and 1.0: false alarms per minute of each detector;
//  * single moves of the ramp experiment (Fig. 7-1) at fixed stiffnesses: the maximum hand speed
//    against g_v(Kps), on the shipped simulated arm and on two variants that show why it is flat.
//
// Every trial runs on its own SimRobot; --jobs runs them in parallel threads and --shard i/n runs
// the i-th of n shards (for several machines; support/trials.hpp). Each trial writes one JSON line to
// <records>/contact_trials.<i>of<n>.jsonl; the report docs/experiments/contact_detect.md and its
// plot are generated from all the records in <records> (--report-only: from the records alone).
//
//   domo_contact_experiment [--jobs 2] [--shard 1/1] [--records docs/experiments/contact_detect_records]
//                           [--report docs/experiments] [--report-only] [--quick]
#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "domo/body/robot_model.hpp"
#include "support/cli.hpp"
#include "support/contact_records.hpp"
#include "support/contact_trials.hpp"
#include "support/grasp_setup.hpp"
#include "support/output.hpp"
#include "support/trials.hpp"

using namespace domo;
using namespace domo::examples;
namespace fs = std::filesystem;

namespace {

struct Options {
  int jobs = 2;
  std::string shard = "1/1";
  std::string records = DOMO_SOURCE_DATA_DIR "/../docs/experiments/contact_detect_records";
  std::string report = DOMO_SOURCE_DATA_DIR "/../docs/experiments";
  bool report_only = false;
  bool quick = false;
};

/// The variants of the simulated arm for the ramp moves.
sim::SimParams variantParams(const std::string& variant) {
  sim::SimParams p = physicsOnlyParams();
  if (variant == "no HIC speed limit") p.hic_speed_limit = false;
  if (variant == "joint friction") p.joints.arm_damping = kFrictionVariantDamping;
  return p;
}

/// Every trial of the experiment, in a fixed order (a trial's id is its index).
std::vector<TrialSpec> trialList(bool quick) {
  std::vector<TrialSpec> out;
  const std::vector<double> kps_detect = quick ? std::vector<double>{0.2} : std::vector<double>{0.2, 0.5, 0.8};
  const std::vector<double> forces = quick ? std::vector<double>{10.0} : std::vector<double>{2.0, 5.0, 10.0, 20.0};
  const int dirs = quick ? 1 : kContactDirections;
  int reach = 0;
  auto contactTrial = [&](ContactAction action, ArmCondition c, double k, int d) {
    TrialSpec t;
    t.kind = TrialKind::contact;
    t.contact.action = action;
    t.contact.condition = c;
    t.contact.kps = k;
    t.contact.direction = d;
    t.contact.reach = reach++ % 8;  // the reach targets in turn
    t.contact.params = physicsOnlyParams();
    return t;
  };
  for (ArmCondition c : {ArmCondition::still, ArmCondition::reaching}) {
    for (double k : kps_detect) {
      for (bool palm : {true, false}) {
        for (double f : forces) {
          for (int d = 0; d < dirs; ++d) {
            TrialSpec t = contactTrial(ContactAction::push, c, k, d);
            t.contact.on_palm = palm;
            t.contact.force = f;
            out.push_back(t);
          }
        }
      }
      for (double pull : {0.0, 0.05, 0.10}) {
        if (pull == 0.0 && c == ArmCondition::still) continue;  // holding a still wrist where it is exerts nothing
        for (int d = 0; d < (pull == 0.0 ? 1 : dirs); ++d) {
          TrialSpec t = contactTrial(ContactAction::grab, c, k, d);
          t.contact.pull = pull;
          t.contact.duration = 1.0;
          out.push_back(t);
        }
      }
    }
  }
  const std::vector<double> kps_free = quick ? std::vector<double>{0.2} : std::vector<double>{0.2, 0.3, 0.5, 0.8, 1.0};
  for (double k : kps_free) {
    for (int s = 0; s < (quick ? 1 : 3); ++s) {
      TrialSpec t;
      t.kind = TrialKind::free_reach;
      t.free.kps = k;
      t.free.seconds = quick ? 4.0 : 20.0;
      t.free.seed = 2007 + std::uint64_t(s) * 101 + std::uint64_t(k * 1000);
      t.free.params = physicsOnlyParams();
      out.push_back(t);
    }
  }
  const std::vector<std::string> variants =
      quick ? std::vector<std::string>{"shipped"}
            : std::vector<std::string>{"shipped", "no HIC speed limit", "joint friction"};
  for (const std::string& v : variants) {
    const std::vector<double> ks = v == "shipped" && !quick
                                       ? std::vector<double>{0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 0.9, 1.0}
                                       : std::vector<double>{0.1, 0.3, 0.5, 1.0};
    for (int pair = 0; pair < (quick ? 1 : kRampPairs); ++pair) {
      for (double k : quick ? std::vector<double>{0.2, 0.9} : ks) {
        TrialSpec t;
        t.kind = TrialKind::ramp_move;
        t.ramp.kps = k;
        t.ramp.pair = pair;
        t.ramp.variant = v;
        t.ramp.params = variantParams(v);
        out.push_back(t);
      }
    }
  }
  for (std::size_t i = 0; i < out.size(); ++i) out[i].id = int(i);
  return out;
}

int run(const Options& opt) {
  const Shard shard = parseShard(opt.shard);
  const std::vector<TrialSpec> trials = trialList(opt.quick);
  const OutputDir records(opt.records);
  if (!opt.report_only) {
    if (shard.count == 1) {  // a whole run replaces the records of earlier runs (of any sharding)
      for (const auto& e : fs::directory_iterator(records.path())) {
        if (e.is_regular_file() && e.path().extension() == ".jsonl") fs::remove(e.path());
      }
    }
    const body::RobotModel model = body::RobotModel::loadDefault();
    const ContactArm arm(model);  // read-only, shared by the trials' threads
    const std::string file =
        "contact_trials." + std::to_string(shard.index) + "of" + std::to_string(shard.count) + ".jsonl";
    std::atomic<int> done{0};
    const std::vector<std::string> lines = runTrials(
        trials.size(), shard, opt.jobs,
        [&](std::size_t k) {
          std::string line = runTrial(arm, trials[k]);
          const int n = ++done;
          if (n % 25 == 0) std::fprintf(stderr, "%d trials\n", n);
          return line;
        },
        records.file(file).string());
    std::fprintf(stderr, "%zu trial records in %s\n", lines.size(), records.file(file).c_str());
    if (shard.count > 1) return 0;  // the report needs every shard: run --report-only once they are all in
  }
  const std::vector<TrialRecord> all = readRecords(records.path(), trials);
  const OutputDir report(opt.report);
  writeReport(all, report, opt.quick ? "--quick" : "");
  std::fprintf(stderr, "report: %s\n", report.file("contact_detect.md").c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  CLI::App app{"Detection rate, latency and false alarms of ContactDetect on the simulated arm (thesis §7.2).",
               "domo_contact_experiment"};
  app.add_option("--jobs", opt.jobs, "parallel threads, each with its own simulated robot")
      ->check(wholeWithin(1, 64))
      ->capture_default_str();
  app.add_option("--shard", opt.shard, "run only shard i of n of the trials (trial k is in shard k mod n + 1)")
      ->capture_default_str();
  app.add_option("--records", opt.records, "folder of the per-trial records (JSON lines)")->capture_default_str();
  app.add_option("--report", opt.report, "folder for contact_detect.md and its plot")->capture_default_str();
  app.add_flag("--report-only", opt.report_only, "write the report from the records in --records, run nothing");
  app.add_flag("--quick", opt.quick, "a handful of trials (a smoke test; the report says so)");
  if (const auto code = parseCommandLine(app, argc, argv)) return *code;
  return reportErrors("domo_contact_experiment", [&] { return run(opt); });
}
