#pragma once
// domo_contact_experiment's trials as records: the list of trials, one JSON line per trial run, the
// records read back (every trial of the list exactly once, from any number of shard files), and the
// report docs/experiments/contact_detect.md generated from them (contact_report.cpp).
#include <filesystem>
#include <string>
#include <vector>

#include "support/contact_trials.hpp"
#include "support/output.hpp"

namespace domo::examples {

/// [N m s/rad] joint-side damping of the "joint friction" variant of the simulated arm (the shipped
/// arm has 0.05): a drivetrain loss the Kps-scaled torque of Eq. 4.4 has to overcome.
inline constexpr double kFrictionVariantDamping = 6.0;

enum class TrialKind : std::uint8_t { contact, free_reach, ramp_move };

struct TrialSpec {
  int id = 0;  // the index in the experiment's list of trials
  TrialKind kind = TrialKind::contact;
  ContactTrialSpec contact;  // kind == contact
  FreeReachSpec free;        // kind == free_reach
  RampMoveSpec ramp;         // kind == ramp_move
};

struct TrialRecord {
  int id = 0;
  TrialKind kind = TrialKind::contact;
  ContactTrialRecord contact;
  FreeReachRecord free;
  RampMoveRecord ramp;
};

/// Runs the trial and returns its record as one line of JSON.
std::string runTrial(const ContactArm& arm, const TrialSpec& spec);

/// Reads every *.jsonl file in `dir`. Throws std::runtime_error naming the file and line for a
/// malformed record, a trial that is not in `expected` (or disagrees with it), one recorded twice,
/// or one missing (then the other shards have not been run).
std::vector<TrialRecord> readRecords(const std::filesystem::path& dir, const std::vector<TrialSpec>& expected);

/// Writes contact_detect.md and contact_gv_check.png into `report` from the records (`note`: how the
/// program was run, e.g. "--quick").
void writeReport(const std::vector<TrialRecord>& records, const OutputDir& report, const std::string& note);

}  // namespace domo::examples
