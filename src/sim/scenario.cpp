#include "domo/sim/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <system_error>

#include <nlohmann/json.hpp>

#include "domo/body/joints.hpp"
#include "../common/json_input.hpp"
#include "scenario_reader.hpp"

namespace domo::sim {

using nlohmann::json;

ScenarioError::ScenarioError(std::string file, std::string key, std::string reason)
    : std::runtime_error(file + ": " + (key.empty() ? std::string("(top level)") : key) + ": " + reason),
      file_(std::move(file)),
      key_(std::move(key)),
      reason_(std::move(reason)) {}

namespace {

const std::pair<ObjectKind, const char*> kKinds[] = {
    {ObjectKind::bottle, "bottle"},
    {ObjectKind::paper_cup, "paper_cup"},
    {ObjectKind::bowl, "bowl"},
    {ObjectKind::mug, "mug"},
    {ObjectKind::jar, "jar"},
    {ObjectKind::mixing_spoon, "mixing_spoon"},
    {ObjectKind::small_spoon, "small_spoon"},
    {ObjectKind::paint_brush, "paint_brush"},
    {ObjectKind::paint_roller, "paint_roller"},
    {ObjectKind::hose, "hose"},
    {ObjectKind::box, "box"},
    {ObjectKind::cracker_box, "cracker_box"},
};

const std::pair<PersonAction::Type, const char*> kPersonActions[] = {
    {PersonAction::Type::wait, "wait"},
    {PersonAction::Type::move_to, "move_to"},
    {PersonAction::Type::wander, "wander"},
    {PersonAction::Type::wave, "wave"},
    {PersonAction::Type::say, "say"},
    {PersonAction::Type::hand_over, "hand_over"},
    {PersonAction::Type::take_back, "take_back"},
    {PersonAction::Type::push_arm, "push_arm"},
    {PersonAction::Type::grab_arm, "grab_arm"},
    {PersonAction::Type::pull_object, "pull_object"},
    {PersonAction::Type::displace_object, "displace_object"},
    {PersonAction::Type::take_away, "take_away"},
    {PersonAction::Type::pick_up, "pick_up"},
    {PersonAction::Type::present, "present"},
    {PersonAction::Type::retract, "retract"},
    {PersonAction::Type::wait_held, "wait_held"},
    {PersonAction::Type::wait_released, "wait_released"},
};

const std::pair<RobotAction::Type, const char*> kRobotActions[] = {
    {RobotAction::Type::posture, "posture"}, {RobotAction::Type::hand, "hand"},
    {RobotAction::Type::wait, "wait"},       {RobotAction::Type::wait_grasp, "wait_grasp"},
    {RobotAction::Type::look_at, "look_at"},
};

using detail::child;
using detail::forEachInArray;
using detail::Reader;

bool validName(const std::string& n) {
  if (n.empty() || n.size() > 60) return false;
  return std::all_of(n.begin(), n.end(),
                     [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

ObjectSpec parseObject(const Reader& r) {
  r.onlyKeys({"name", "kind", "position", "rpy", "diameter", "length", "size", "bend", "mass", "friction", "color",
              "held_by"});
  if (!r.has("kind")) r.fail("kind", "is required");
  const std::string kind_name = r.string("kind", "");
  const auto kind = objectKindFromString(kind_name);
  if (!kind) r.fail("kind", "unknown object kind \"" + kind_name + "\"");
  ObjectSpec o = objectDefaults(*kind);
  if (!r.has("name")) r.fail("name", "is required");
  o.name = r.string("name", "");
  if (!validName(o.name)) r.fail("name", "must be 1-60 characters of letters, digits and '_'");
  o.position = r.vec3("position", o.position, -5.0, 5.0);
  o.rpy = r.vec3("rpy", o.rpy, -7.0, 7.0);
  const bool tool = *kind == ObjectKind::mixing_spoon || *kind == ObjectKind::small_spoon ||
                    *kind == ObjectKind::paint_brush || *kind == ObjectKind::paint_roller || *kind == ObjectKind::hose;
  if (tool) {
    o.diameter = r.number("diameter", o.diameter, 0.004, 0.06);
    o.length = r.number("length", o.length, 0.05, 0.6);
  } else if (*kind == ObjectKind::bottle) {
    o.diameter = r.number("diameter", o.diameter, 0.02, 0.15);
    o.length = r.number("length", o.length, 0.05, 0.4);
  } else if (isContainer(*kind)) {
    o.diameter = r.number("diameter", o.diameter, 0.03, 0.4);
    o.length = r.number("length", o.length, 0.02, 0.4);
  } else if (r.has("diameter") || r.has("length")) {
    r.fail(r.has("diameter") ? "diameter" : "length", "not used by a box; give \"size\"");
  }
  if (*kind == ObjectKind::hose) {
    o.bend = r.number("bend", o.bend, 0.0, 120.0);
  } else if (r.has("bend")) {
    r.fail("bend", "only a hose bends");
  }
  if (*kind == ObjectKind::box || *kind == ObjectKind::cracker_box) {
    o.size = r.vec3("size", o.size, 0.01, 1.5);
  } else if (r.has("size")) {
    r.fail("size", "only boxes have a size; give \"diameter\" and \"length\"");
  }
  o.mass = r.number("mass", o.mass, 0.001, 10.0);
  o.friction = r.number("friction", o.friction, 0.05, 2.0);
  o.color = r.color("color", o.color);
  o.held_by = r.oneOf("held_by", "", {"", "person_right", "person_left"});
  return o;
}

PersonAction parsePersonAction(const Reader& r) {
  r.onlyKeys({"action",
              "at",
              "duration",
              "text",
              "object",
              "hand",
              "side",
              "position",
              "yaw",
              "area_min",
              "area_max",
              "frequency",
              "force",
              "stiffness",
              "orientation_error_deg",
              "presentation_error_deg",
              "press_force",
              "press_time",
              "support_force",
              "pull_force",
              "distance",
              "timeout"});
  if (!r.has("action")) r.fail("action", "is required");
  const std::string name = r.string("action", "");
  PersonAction a;
  bool found = false;
  for (const auto& [t, n] : kPersonActions) {
    if (name == n) {
      a.type = t;
      found = true;
    }
  }
  if (!found) r.fail("action", "unknown person action \"" + name + "\"");
  a.at = r.optNumber("at", 0.0, 1e6);
  a.duration = r.number("duration", a.duration, 0.0, 1e4);
  a.text = r.string("text", "");
  a.object = r.string("object", "");
  a.hand = r.oneOf("hand", "right", {"right", "left"});
  a.side = r.oneOf("side", "right", {"right", "left"});
  a.position = r.vec3("position", a.position, -5.0, 5.0);
  a.yaw = r.number("yaw", 0.0, -M_PI, M_PI);
  a.area_min = r.vec3("area_min", a.area_min, -5.0, 5.0);
  a.area_max = r.vec3("area_max", a.area_max, -5.0, 5.0);
  a.frequency = r.number("frequency", a.frequency, 0.1, 10.0);
  a.force = r.number("force", a.force, 0.0, 100.0);
  a.stiffness = r.number("stiffness", a.stiffness, 1.0, 5000.0);
  a.orientation_error_deg = r.number("orientation_error_deg", a.orientation_error_deg, 0.0, 90.0);
  a.presentation_error_deg = r.optNumber("presentation_error_deg", 0.0, 90.0);
  a.press_force = r.range("press_force", a.press_force, 0.0, 60.0);
  a.press_time = r.range("press_time", a.press_time, 0.01, 5.0);
  a.support_force = r.number("support_force", a.support_force, 0.0, 60.0);
  a.pull_force = r.range("pull_force", a.pull_force, 0.0, 60.0);
  a.timeout = r.number("timeout", a.timeout, 0.01, 1e4);
  a.distance = r.number("distance", a.distance, 0.0, 1.0);
  using T = PersonAction::Type;
  if (a.type == T::say && a.text.empty()) r.fail("text", "is required for \"say\"");
  const bool needs_object = a.type == T::hand_over || a.type == T::take_back || a.type == T::pull_object ||
                            a.type == T::displace_object || a.type == T::take_away || a.type == T::pick_up ||
                            a.type == T::wait_held || a.type == T::wait_released;
  if (needs_object && a.object.empty()) r.fail("object", "is required for \"" + name + "\"");
  if ((a.type == T::move_to || a.type == T::present) && !r.has("position")) {
    r.fail("position", "is required for \"" + name + "\"");
  }
  if (a.type == T::wander && (!r.has("area_min") || !r.has("area_max"))) {
    r.fail(r.has("area_min") ? "area_max" : "area_min", "is required for \"wander\"");
  }
  return a;
}

RobotAction parseRobotAction(const Reader& r) {
  r.onlyKeys({"action", "at", "duration", "joints", "stiffness", "side", "grip", "torque", "timeout", "position"});
  if (!r.has("action")) r.fail("action", "is required");
  const std::string name = r.string("action", "");
  RobotAction a;
  bool found = false;
  for (const auto& [t, n] : kRobotActions) {
    if (name == n) {
      a.type = t;
      found = true;
    }
  }
  if (!found) r.fail("action", "unknown robot action \"" + name + "\"");
  a.at = r.optNumber("at", 0.0, 1e6);
  a.duration = r.number("duration", a.duration, 0.0, 1e4);
  a.joints = r.jointMap("joints");
  a.stiffness = r.number("stiffness", a.stiffness, 0.0, 1.0);
  a.side = r.oneOf("side", "right", {"right", "left"});
  a.grip = r.oneOf("grip", "open", {"open", "close"});
  a.torque = r.number("torque", a.torque, 0.0, 1.0);
  a.timeout = r.number("timeout", a.timeout, 0.01, 1e4);
  a.position = r.vec3("position", a.position, -5.0, 5.0);
  if (a.type == RobotAction::Type::posture && a.joints.empty()) r.fail("joints", "is required for \"posture\"");
  if (a.type == RobotAction::Type::look_at && !r.has("position")) r.fail("position", "is required for \"look_at\"");
  return a;
}

Scenario parse(const json& root, const std::string& file) {
  Reader r(root, "", file);
  r.onlyKeys({"name", "seed", "duration", "robot", "table", "shelf", "objects", "markers", "person", "lighting",
              "background", "external_view", "description"});
  Scenario s;
  s.source = file;
  s.name = r.string("name", "scenario");
  (void)r.string("description", "");
  s.seed = r.seed("seed", 1);
  s.duration = r.number("duration", s.duration, 0.001, 1e5);

  if (r.has("robot")) {
    const Reader rr = child(r, "robot");
    rr.onlyKeys({"base_height", "initial_posture", "script"});
    s.robot.base_height = rr.number("base_height", s.robot.base_height, 0.3, 1.5);
    s.robot.initial_posture = rr.jointMap("initial_posture");
    forEachInArray(rr, "script", [&](const Reader& a) { s.robot.script.push_back(parseRobotAction(a)); });
  }
  if (r.has("table")) {
    const Reader t = child(r, "table");
    t.onlyKeys({"enabled", "position", "size", "friction", "color"});
    s.table.enabled = t.boolean("enabled", true);
    s.table.position = t.vec3("position", s.table.position, -5.0, 5.0);
    s.table.size = t.vec2("size", s.table.size, 0.1, 5.0);
    s.table.friction = t.number("friction", s.table.friction, 0.05, 2.0);
    s.table.color = t.color("color", s.table.color);
  }
  if (r.has("shelf")) {
    const Reader sh = child(r, "shelf");
    sh.onlyKeys({"enabled", "position", "yaw", "width", "depth", "thickness", "fiducial_spacing", "fiducial_size",
                 "fiducial_color", "color", "moves"});
    ShelfSpec& S = s.shelf;
    S.enabled = sh.boolean("enabled", true);
    S.position = sh.vec3("position", S.position, -5.0, 5.0);
    S.yaw = sh.number("yaw", S.yaw, -M_PI, M_PI);
    S.width = sh.number("width", S.width, 0.1, 3.0);
    S.depth = sh.number("depth", S.depth, 0.05, 2.0);
    S.thickness = sh.number("thickness", S.thickness, 0.005, 0.2);
    S.fiducial_spacing = sh.number("fiducial_spacing", S.fiducial_spacing, 0.02, 3.0);
    S.fiducial_size = sh.number("fiducial_size", S.fiducial_size, 0.005, 0.2);
    S.fiducial_color = sh.color("fiducial_color", S.fiducial_color);
    S.color = sh.color("color", S.color);
    forEachInArray(sh, "moves", [&](const Reader& m) {
      m.onlyKeys({"time", "position", "duration"});
      ShelfMove mv;
      if (!m.has("time")) m.fail("time", "is required");
      if (!m.has("position")) m.fail("position", "is required");
      mv.time = m.number("time", 0.0, 0.0, 1e6);
      mv.position = m.vec3("position", Vec3::Zero(), -5.0, 5.0);
      mv.duration = m.number("duration", 1.0, 0.001, 1e4);
      S.moves.push_back(mv);
    });
    for (std::size_t i = 1; i < S.moves.size(); ++i) {
      if (S.moves[i].time < S.moves[i - 1].time) {
        throw ScenarioError(file, "shelf.moves[" + std::to_string(i) + "].time", "moves must be sorted by time");
      }
    }
  }
  forEachInArray(r, "objects", [&](const Reader& o) { s.objects.push_back(parseObject(o)); });
  forEachInArray(r, "markers", [&](const Reader& m) {
    m.onlyKeys({"name", "position", "radius", "color"});
    MarkerSpec mk;
    mk.name = m.string("name", "m" + std::to_string(s.markers.size()));
    if (!validName(mk.name)) m.fail("name", "must be 1-60 characters of letters, digits and '_'");
    if (!m.has("position")) m.fail("position", "is required");
    mk.position = m.vec3("position", mk.position, -5.0, 5.0);
    mk.radius = m.number("radius", mk.radius, 0.001, 0.5);
    mk.color = m.color("color", mk.color);
    s.markers.push_back(mk);
  });
  if (r.has("person")) {
    const Reader p = child(r, "person");
    p.onlyKeys({"enabled", "position", "yaw", "height", "head_width", "skin_rgb", "shirt_rgb", "hair_rgb",
                "speech_noise_db", "script"});
    PersonSpec& P = s.person;
    P.enabled = p.boolean("enabled", true);
    P.position = p.vec3("position", P.position, -5.0, 5.0);
    P.yaw = p.number("yaw", P.yaw, -M_PI, M_PI);
    P.height = p.number("height", P.height, 1.2, 2.1);
    P.head_width = p.number("head_width", P.head_width, 0.12, 0.25);
    P.skin_rgb = p.color("skin_rgb", P.skin_rgb);
    P.shirt_rgb = p.color("shirt_rgb", P.shirt_rgb);
    P.hair_rgb = p.color("hair_rgb", P.hair_rgb);
    P.speech_noise_db = p.number("speech_noise_db", P.speech_noise_db, 0.0, 80.0);
    forEachInArray(p, "script", [&](const Reader& a) { P.script.push_back(parsePersonAction(a)); });
  } else {
    s.person.enabled = false;
  }
  if (r.has("lighting")) {
    const json& l = r.raw("lighting");
    if (l.is_string()) {
      const std::string v = l.get<std::string>();
      if (v != "day" && v != "night") r.fail("lighting", "must be \"day\", \"night\" or an object");
      s.lighting.preset = v == "day" ? LightingPreset::day : LightingPreset::night;
    } else {
      const Reader lr = child(r, "lighting");
      lr.onlyKeys({"preset", "intensity"});
      s.lighting.preset =
          lr.oneOf("preset", "day", {"day", "night"}) == "day" ? LightingPreset::day : LightingPreset::night;
      s.lighting.intensity = lr.number("intensity", 1.0, 0.05, 3.0);
    }
  }
  if (r.has("background")) {
    const Reader b = child(r, "background");
    b.onlyKeys({"clutter", "seed", "wall_distance"});
    s.background.clutter = b.boolean("clutter", true);
    s.background.seed = b.seed("seed", s.background.seed);
    s.background.wall_distance = b.number("wall_distance", s.background.wall_distance, 1.0, 5.0);
  }
  if (r.has("external_view")) {
    const Reader v = child(r, "external_view");
    v.onlyKeys({"position", "target", "fovy_deg"});
    s.external_view.position = v.vec3("position", s.external_view.position, -10.0, 10.0);
    s.external_view.target = v.vec3("target", s.external_view.target, -10.0, 10.0);
    s.external_view.fovy_deg = v.number("fovy_deg", s.external_view.fovy_deg, 5.0, 150.0);
    if ((s.external_view.position - s.external_view.target).norm() < 1e-3) {
      v.fail("target", "must differ from the position");
    }
  }
  validate(s);
  return s;
}

}  // namespace

std::string toString(ObjectKind kind) {
  for (const auto& [k, n] : kKinds) {
    if (k == kind) return n;
  }
  return "unknown";
}

std::optional<ObjectKind> objectKindFromString(const std::string& name) {
  for (const auto& [k, n] : kKinds) {
    if (name == n) return k;
  }
  return std::nullopt;
}

bool isContainer(ObjectKind k) noexcept {
  return k == ObjectKind::paper_cup || k == ObjectKind::bowl || k == ObjectKind::mug || k == ObjectKind::jar;
}

std::string toString(PersonAction::Type t) {
  for (const auto& [k, n] : kPersonActions) {
    if (k == t) return n;
  }
  return "unknown";
}

std::string toString(RobotAction::Type t) {
  for (const auto& [k, n] : kRobotActions) {
    if (k == t) return n;
  }
  return "unknown";
}

ObjectSpec objectDefaults(ObjectKind kind) {
  // Dimensions and masses of typical household objects (ours; the thesis gives the bottle range).
  ObjectSpec o;
  o.kind = kind;
  switch (kind) {
    case ObjectKind::bottle:
      o.diameter = 0.06;
      o.length = 0.18;
      o.mass = 0.3;
      o.friction = 0.6;
      o.color = Vec3(0.15, 0.45, 0.85);
      break;
    case ObjectKind::paper_cup:
      o.diameter = 0.08;
      o.length = 0.095;
      o.mass = 0.012;
      o.friction = 0.5;
      o.color = Vec3(0.95, 0.95, 0.9);
      break;
    case ObjectKind::bowl:
      o.diameter = 0.16;
      o.length = 0.065;
      o.mass = 0.25;
      o.friction = 0.5;
      o.color = Vec3(0.9, 0.3, 0.25);
      break;
    case ObjectKind::mug:
      o.diameter = 0.082;
      o.length = 0.095;
      o.mass = 0.32;
      o.friction = 0.6;
      o.color = Vec3(0.95, 0.85, 0.2);
      break;
    case ObjectKind::jar:
      o.diameter = 0.09;
      o.length = 0.12;
      o.mass = 0.35;
      o.friction = 0.5;
      o.color = Vec3(0.7, 0.8, 0.85);
      break;
    case ObjectKind::mixing_spoon:
      o.diameter = 0.012;
      o.length = 0.30;
      o.mass = 0.05;
      o.friction = 0.7;
      o.color = Vec3(0.75, 0.55, 0.3);
      break;
    case ObjectKind::small_spoon:
      o.diameter = 0.008;
      o.length = 0.15;
      o.mass = 0.025;
      o.friction = 0.4;
      o.color = Vec3(0.8, 0.8, 0.82);
      break;
    case ObjectKind::paint_brush:
      o.diameter = 0.016;
      o.length = 0.22;
      o.mass = 0.045;
      o.friction = 0.7;
      o.color = Vec3(0.8, 0.15, 0.1);
      break;
    case ObjectKind::paint_roller:
      o.diameter = 0.028;
      o.length = 0.28;
      o.mass = 0.15;
      o.friction = 0.7;
      o.color = Vec3(0.1, 0.2, 0.6);
      break;
    case ObjectKind::hose:
      o.diameter = 0.025;
      o.length = 0.30;
      o.mass = 0.15;
      o.friction = 0.8;
      o.color = Vec3(0.1, 0.55, 0.55);
      break;
    case ObjectKind::box:
      o.size = Vec3(0.30, 0.22, 0.16);
      o.mass = 0.5;
      o.friction = 0.6;
      o.color = Vec3(0.7, 0.55, 0.35);
      break;
    case ObjectKind::cracker_box:
      o.size = Vec3(0.16, 0.06, 0.21);
      o.mass = 0.25;
      o.friction = 0.5;
      o.color = Vec3(0.85, 0.2, 0.15);
      break;
  }
  return o;
}

const ObjectSpec* Scenario::findObject(const std::string& n) const noexcept {
  for (const ObjectSpec& o : objects) {
    if (o.name == n) return &o;
  }
  return nullptr;
}

void validate(const Scenario& s) {
  const std::string& f = s.source;
  std::set<std::string> names;
  static const std::set<std::string> reserved = {"table", "shelf", "person", "person_head", "world", "torso"};
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    const ObjectSpec& o = s.objects[i];
    const std::string key = "objects[" + std::to_string(i) + "].name";
    if (!names.insert(o.name).second) throw ScenarioError(f, key, "duplicate object name \"" + o.name + "\"");
    if (reserved.count(o.name) || o.name.rfind("person_", 0) == 0 || o.name.rfind("right_", 0) == 0 ||
        o.name.rfind("left_", 0) == 0 || o.name.rfind("neck", 0) == 0 || o.name.rfind("head", 0) == 0 ||
        o.name.rfind("eye", 0) == 0) {
      throw ScenarioError(f, key, "\"" + o.name + "\" is reserved for the robot or the world");
    }
    if (!o.held_by.empty() && !s.person.enabled) {
      throw ScenarioError(f, "objects[" + std::to_string(i) + "].held_by", "there is no person to hold it");
    }
  }
  for (std::size_t i = 0; i < s.person.script.size(); ++i) {
    const PersonAction& a = s.person.script[i];
    if (!a.object.empty() && !s.findObject(a.object)) {
      throw ScenarioError(f, "person.script[" + std::to_string(i) + "].object", "no object named \"" + a.object + "\"");
    }
  }
  if (!s.person.enabled && !s.person.script.empty()) {
    throw ScenarioError(f, "person.enabled", "the person is disabled but has a script");
  }
  for (std::size_t i = 0; i < s.robot.script.size(); ++i) {
    for (const auto& [name, v] : s.robot.script[i].joints) {
      (void)v;
      if (!body::jointFromName(name)) {
        throw ScenarioError(f, "robot.script[" + std::to_string(i) + "].joints." + name, "unknown joint");
      }
    }
  }
  if (s.table.enabled && s.table.position.z() <= -s.robot.base_height) {
    throw ScenarioError(f, "table.position", "the table top is below the floor (robot.base_height)");
  }
  if (s.shelf.enabled && s.shelf.position.z() - s.shelf.thickness <= -s.robot.base_height) {
    throw ScenarioError(f, "shelf.position", "the shelf is below the floor (robot.base_height)");
  }
  if (s.shelf.fiducial_spacing + s.shelf.fiducial_size > s.shelf.width) {
    throw ScenarioError(f, "shelf.fiducial_spacing", "the two fiducials do not fit on the shelf's width");
  }
}

Scenario parseScenario(const std::string& text, const std::string& source_name) {
  if (text.size() > kMaxScenarioBytes) {
    throw ScenarioError(
        source_name, "",
        std::to_string(text.size()) + " bytes is more than the limit of " + std::to_string(kMaxScenarioBytes));
  }
  json root;
  try {
    root = domo::detail::parseJson(text);
  } catch (const domo::detail::JsonInputError& e) {
    throw ScenarioError(source_name, e.key, "invalid JSON: " + e.problem);
  }
  try {
    return parse(root, source_name);
  } catch (const json::exception& e) {  // a check the reader missed: still the documented error
    throw ScenarioError(source_name, "", std::string("unexpected JSON content: ") + e.what());
  }
}

Scenario loadScenario(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ScenarioError(path, "", "cannot open the file");
  std::error_code ec;
  if (const auto bytes = std::filesystem::file_size(path, ec); !ec && bytes > kMaxScenarioBytes) {
    throw ScenarioError(
        path, "", std::to_string(bytes) + " bytes is more than the limit of " + std::to_string(kMaxScenarioBytes));
  }
  std::stringstream ss;
  ss << in.rdbuf();
  return parseScenario(ss.str(), path);
}

Scenario emptyScenario() {
  Scenario s;
  s.name = "empty";
  s.table.enabled = false;
  s.shelf.enabled = false;
  s.person.enabled = false;
  s.background.clutter = false;
  return s;
}

}  // namespace domo::sim
