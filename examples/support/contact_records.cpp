// domo_contact_experiment's trials as JSON-lines records, and reading them back.
#include <algorithm>
#include <fstream>
#include <map>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "support/contact_records.hpp"

namespace domo::examples {

namespace {

using json = nlohmann::json;

const char* kindName(TrialKind k) {
  return k == TrialKind::contact ? "contact" : k == TrialKind::free_reach ? "free_reach" : "ramp_move";
}

json outcome(const DetectorOutcome& o) {
  return {{"before", o.before}, {"detected", o.detected}, {"latency", o.latency}};
}

DetectorOutcome outcomeFrom(const json& j) {
  DetectorOutcome o;
  o.before = j.at("before").get<bool>();
  o.detected = j.at("detected").get<bool>();
  o.latency = j.at("latency").get<double>();
  return o;
}

json toJson(const TrialRecord& r) {
  json j;
  j["id"] = r.id;
  j["kind"] = kindName(r.kind);
  if (r.kind == TrialKind::contact) {
    const ContactTrialRecord& c = r.contact;
    const ContactTrialSpec& s = c.spec;
    j["action"] = toString(s.action);
    j["condition"] = toString(s.condition);
    j["kps"] = s.kps;
    j["body"] = s.action == ContactAction::grab ? "wrist" : s.on_palm ? "palm" : "forearm";
    j["force"] = s.action == ContactAction::push ? s.force : 0.0;
    j["pull"] = s.pull;
    j["direction"] = contactDirectionName(s.direction);
    j["reach"] = s.reach;
    j["duration"] = s.duration;
    j["motion"] = outcome(c.motion);
    j["force_detector"] = outcome(c.force);
    j["combined"] = outcome(c.combined);
    j["peak_speed"] = c.peak_speed;
    j["peak_excess"] = c.peak_excess;
    j["peak_error"] = c.peak_error;
    j["peak_force"] = c.peak_force;
    j["displacement"] = c.displacement;
    j["stable"] = c.stable;
  } else if (r.kind == TrialKind::free_reach) {
    const FreeReachRecord& f = r.free;
    j["kps"] = f.spec.kps;
    j["seed"] = f.spec.seed;
    j["moves"] = f.moves;
    j["seconds"] = f.seconds;
    j["motion_alarms"] = f.motion_alarms;
    j["force_alarms"] = f.force_alarms;
    j["combined_alarms"] = f.combined_alarms;
    j["motion_contact"] = f.motion_contact;
    j["force_contact"] = f.force_contact;
    j["combined_contact"] = f.combined_contact;
    j["contact_seconds"] = f.contact_seconds;
    j["motion_alarm_seconds"] = f.motion_alarm_seconds;
    j["force_alarm_seconds"] = f.force_alarm_seconds;
    j["peak_speed"] = f.peak_speed;
    j["peak_excess"] = f.peak_excess;
    j["peak_error"] = f.peak_error;
    j["stable"] = f.stable;
  } else {
    const RampMoveRecord& m = r.ramp;
    j["kps"] = m.spec.kps;
    j["variant"] = m.spec.variant;
    j["pair"] = m.spec.pair;
    j["vmax_ab"] = m.vmax_ab;
    j["vmax_ba"] = m.vmax_ba;
    j["reach_ab"] = m.reach_ab;
    j["reference_speed"] = m.reference_speed;
  }
  return j;
}

int directionIndex(const std::string& name) {
  for (int d = 0; d < kContactDirections; ++d) {
    if (name == contactDirectionName(d)) return d;
  }
  throw std::runtime_error("unknown direction '" + name + "'");
}

TrialRecord fromJson(const json& j) {
  TrialRecord r;
  r.id = j.at("id").get<int>();
  const std::string kind = j.at("kind").get<std::string>();
  if (kind == "contact") {
    r.kind = TrialKind::contact;
    ContactTrialRecord& c = r.contact;
    ContactTrialSpec& s = c.spec;
    s.action = j.at("action").get<std::string>() == "grab" ? ContactAction::grab : ContactAction::push;
    s.condition = j.at("condition").get<std::string>() == "still" ? ArmCondition::still : ArmCondition::reaching;
    s.kps = j.at("kps").get<double>();
    s.on_palm = j.at("body").get<std::string>() != "forearm";
    s.force = j.at("force").get<double>();
    s.pull = j.at("pull").get<double>();
    s.direction = directionIndex(j.at("direction").get<std::string>());
    s.reach = j.at("reach").get<int>();
    s.duration = j.at("duration").get<double>();
    c.motion = outcomeFrom(j.at("motion"));
    c.force = outcomeFrom(j.at("force_detector"));
    c.combined = outcomeFrom(j.at("combined"));
    c.peak_speed = j.at("peak_speed").get<double>();
    c.peak_excess = j.at("peak_excess").get<double>();
    c.peak_error = j.at("peak_error").get<double>();
    c.peak_force = j.at("peak_force").get<double>();
    c.displacement = j.at("displacement").get<double>();
    c.stable = j.at("stable").get<bool>();
  } else if (kind == "free_reach") {
    r.kind = TrialKind::free_reach;
    FreeReachRecord& f = r.free;
    f.spec.kps = j.at("kps").get<double>();
    f.spec.seed = j.at("seed").get<std::uint64_t>();
    f.moves = j.at("moves").get<int>();
    f.seconds = j.at("seconds").get<double>();
    f.motion_alarms = j.at("motion_alarms").get<int>();
    f.force_alarms = j.at("force_alarms").get<int>();
    f.combined_alarms = j.at("combined_alarms").get<int>();
    f.motion_contact = j.at("motion_contact").get<int>();
    f.force_contact = j.at("force_contact").get<int>();
    f.combined_contact = j.at("combined_contact").get<int>();
    f.contact_seconds = j.at("contact_seconds").get<double>();
    f.motion_alarm_seconds = j.at("motion_alarm_seconds").get<double>();
    f.force_alarm_seconds = j.at("force_alarm_seconds").get<double>();
    f.peak_speed = j.at("peak_speed").get<double>();
    f.peak_excess = j.at("peak_excess").get<double>();
    f.peak_error = j.at("peak_error").get<double>();
    f.stable = j.at("stable").get<bool>();
  } else if (kind == "ramp_move") {
    r.kind = TrialKind::ramp_move;
    RampMoveRecord& m = r.ramp;
    m.spec.kps = j.at("kps").get<double>();
    m.spec.variant = j.at("variant").get<std::string>();
    m.spec.pair = j.at("pair").get<int>();
    m.vmax_ab = j.at("vmax_ab").get<double>();
    m.vmax_ba = j.at("vmax_ba").get<double>();
    m.reach_ab = j.at("reach_ab").get<double>();
    m.reference_speed = j.at("reference_speed").get<double>();
  } else {
    throw std::runtime_error("unknown kind '" + kind + "'");
  }
  return r;
}

/// The record describes the trial `spec` (the list of trials has not changed since it was written).
bool matches(const TrialRecord& r, const TrialSpec& spec) {
  if (r.kind != spec.kind) return false;
  if (r.kind == TrialKind::contact) {
    const ContactTrialSpec &a = r.contact.spec, &b = spec.contact;
    return a.action == b.action && a.condition == b.condition && a.kps == b.kps && a.direction == b.direction &&
           a.reach == b.reach &&
           (a.action == ContactAction::grab ? a.pull == b.pull : a.force == b.force && a.on_palm == b.on_palm);
  }
  if (r.kind == TrialKind::free_reach) return r.free.spec.kps == spec.free.kps && r.free.spec.seed == spec.free.seed;
  return r.ramp.spec.kps == spec.ramp.kps && r.ramp.spec.variant == spec.ramp.variant &&
         r.ramp.spec.pair == spec.ramp.pair;
}

}  // namespace

std::string runTrial(const ContactArm& arm, const TrialSpec& spec) {
  TrialRecord r;
  r.id = spec.id;
  r.kind = spec.kind;
  if (spec.kind == TrialKind::contact) r.contact = runContactTrial(arm, spec.contact);
  if (spec.kind == TrialKind::free_reach) r.free = runFreeReach(arm, spec.free);
  if (spec.kind == TrialKind::ramp_move) r.ramp = runRampMove(arm, spec.ramp);
  return toJson(r).dump();
}

std::vector<TrialRecord> readRecords(const std::filesystem::path& dir, const std::vector<TrialSpec>& expected) {
  std::map<int, TrialRecord> by_id;
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().extension() == ".jsonl") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  for (const auto& file : files) {
    std::ifstream in(file);
    if (!in) throw std::runtime_error("cannot read " + file.string());
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
      ++n;
      if (line.empty()) continue;
      const std::string where = file.string() + ":" + std::to_string(n);
      TrialRecord r;
      try {
        r = fromJson(json::parse(line));
      } catch (const std::exception& e) {
        throw std::runtime_error(where + ": malformed record: " + e.what());
      }
      if (r.id < 0 || r.id >= int(expected.size()) || !matches(r, expected[std::size_t(r.id)])) {
        throw std::runtime_error(where + ": trial " + std::to_string(r.id) +
                                 " is not in this experiment's list (records of other settings? remove them)");
      }
      if (!by_id.emplace(r.id, r).second)
        throw std::runtime_error(where + ": trial " + std::to_string(r.id) + " twice");
    }
  }
  if (by_id.size() != expected.size()) {
    throw std::runtime_error(dir.string() + ": " + std::to_string(by_id.size()) + " of " +
                             std::to_string(expected.size()) + " trial records (run the missing shards)");
  }
  std::vector<TrialRecord> out;
  for (auto& kv : by_id) out.push_back(kv.second);
  return out;
}

}  // namespace domo::examples
