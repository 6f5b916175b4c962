// Loading and validating data/domo.urdf with urdfdom (thesis ch. 4, Fig. 4-1; docs/body-model.md).
#include "domo/body/robot_model.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>

#include "domo/core/data_path.hpp"
#include "urdf_prescan.hpp"

namespace domo::body {

namespace {

std::string composeMessage(const std::string& file, const std::string& element, const std::string& problem) {
  std::string m = file;
  if (!element.empty()) m += ": " + element;
  return m + ": " + problem;
}

// urdfdom reports problems through console_bridge and, for some of them (a malformed <inertial>),
// still returns a model; every error-level message is collected and turned into a ModelError.
class CollectingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) errors.push_back(text);
  }
  std::vector<std::string> errors;
};

std::mutex& consoleMutex() {
  static std::mutex m;  // console_bridge's handler is process-wide; loads are serialised around it
  return m;
}

Iso3 toIso(const urdf::Pose& p) {
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  Iso3 T = Iso3::Identity();
  T.linear() = Quat(w, x, y, z).normalized().toRotationMatrix();
  T.translation() = Vec3(p.position.x, p.position.y, p.position.z);
  return T;
}

bool finite(const urdf::Pose& p) {
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  return std::isfinite(p.position.x) && std::isfinite(p.position.y) && std::isfinite(p.position.z) &&
         std::isfinite(x) && std::isfinite(y) && std::isfinite(z) && std::isfinite(w);
}

// finite and within ±UrdfLimits::max_coordinate in every component
bool bounded(const urdf::Vector3& v) {
  const double L = UrdfLimits::max_coordinate;
  return std::abs(v.x) <= L && std::abs(v.y) <= L && std::abs(v.z) <= L;  // false for NaN
}

std::string q(const std::string& s) { return "'" + s + "'"; }

std::string fmt(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace

ModelError::ModelError(std::string file, std::string element, const std::string& problem)
    : std::runtime_error(composeMessage(file, element, problem)),
      file_(std::move(file)),
      element_(std::move(element)) {}

struct RobotModelBuilder {
  const std::string& src;
  [[noreturn]] void fail(const std::string& element, const std::string& problem) const {
    throw ModelError(src, element, problem);
  }

  // A finite pose whose position is within ±UrdfLimits::max_coordinate.
  void checkPose(const urdf::Pose& p, const std::string& element, const std::string& what) const {
    if (!finite(p)) fail(element, what + " is not finite");
    if (!bounded(p.position)) {
      fail(element, what + " xyz is beyond ±" + fmt(UrdfLimits::max_coordinate) + " m (" + fmt(p.position.x) + " " +
                        fmt(p.position.y) + " " + fmt(p.position.z) + ")");
    }
  }

  RobotModel build(const std::string& xml, const RobotModelOptions& options) const {
    // Before urdfdom sees it: its XML parser recurses per nested element (a deep document would
    // overflow the stack) and holds the whole document.
    if (const std::string problem = detail::urdfPrescanProblem(xml, UrdfLimits::max_bytes, UrdfLimits::max_depth);
        !problem.empty()) {
      fail("XML document", "refused before parsing: " + problem);
    }
    urdf::ModelInterfaceSharedPtr um;
    std::vector<std::string> errors;
    {
      std::lock_guard<std::mutex> lock(consoleMutex());
      CollectingHandler handler;
      console_bridge::OutputHandler* previous = console_bridge::getOutputHandler();
      console_bridge::useOutputHandler(&handler);
      try {
        um = urdf::parseURDF(xml);
      } catch (const std::exception& e) {
        handler.errors.push_back(e.what());
      }
      console_bridge::useOutputHandler(previous);
      errors = std::move(handler.errors);
    }
    if (!um || !errors.empty()) {
      std::string all;
      for (const auto& e : errors) all += (all.empty() ? "" : "; ") + e;
      if (all.empty()) all = "urdfdom could not parse the robot description";
      const bool xml_error =
          all.find("Error reading") != std::string::npos || all.find("Error document empty") != std::string::npos ||
          all.find("Could not find the 'robot'") != std::string::npos || all.find("Error parsing") != std::string::npos;
      fail(xml_error ? "XML document" : "<robot>", (xml_error ? "unparsable XML: " : "invalid URDF: ") + all);
    }

    RobotModel m;
    m.name_ = um->getName();
    m.source_ = src;
    m.gravity_ = options.gravity;
    m.coupling_ = CableCoupling(options.cable_coupling);
    if (!options.gravity.allFinite() || options.gravity.cwiseAbs().maxCoeff() > 1e3) {
      fail("RobotModelOptions", "gravity must be finite and within ±1000 m/s^2 per component");
    }

    // Links root first (breadth first), each link after its parent; joint k has child link k + 1.
    const urdf::LinkConstSharedPtr root = um->getRoot();
    if (!root) fail("<robot>", "no root link");
    std::vector<urdf::LinkConstSharedPtr> order{root};
    for (std::size_t i = 0; i < order.size(); ++i) {
      for (const auto& c : order[i]->child_links) order.push_back(c);
    }
    std::map<std::string, int> link_index;
    for (std::size_t i = 0; i < order.size(); ++i) link_index[order[i]->name] = static_cast<int>(i);
    std::map<std::string, urdf::LinkSharedPtr> all_links;
    {
      std::vector<urdf::LinkSharedPtr> v;
      um->getLinks(v);
      for (auto& l : v) {
        if (!link_index.count(l->name))
          fail("link " + q(l->name), "is not connected to the root link " + q(root->name));
      }
    }

    m.links_.resize(order.size());
    m.joints_.resize(order.size() - 1);
    std::map<std::string, int> joint_index;
    for (std::size_t i = 0; i < order.size(); ++i) {
      const urdf::LinkConstSharedPtr& ul = order[i];
      LinkInfo& li = m.links_[i];
      li.name = ul->name;
      const std::string le = "link " + q(ul->name);
      if (ul->inertial) {
        const urdf::Inertial& in = *ul->inertial;
        if (!std::isfinite(in.mass)) fail(le, "<inertial><mass> is not finite");
        if (in.mass < 0.0) fail(le, "<inertial><mass> is negative (" + fmt(in.mass) + " kg)");
        if (!(in.mass > 0.0)) fail(le, "<inertial><mass> must be > 0 (a massless link has no <inertial>)");
        if (in.mass > UrdfLimits::max_mass) {
          fail(le,
               "<inertial><mass> " + fmt(in.mass) + " kg is above the limit of " + fmt(UrdfLimits::max_mass) + " kg");
        }
        checkPose(in.origin, le, "<inertial><origin>");
        li.mass = in.mass;
        const Iso3 Tc = toIso(in.origin);
        li.com = Tc.translation();
        Mat3 I;
        I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
        if (!I.allFinite()) fail(le, "<inertial><inertia> is not finite");
        if (I.cwiseAbs().maxCoeff() > UrdfLimits::max_inertia) {
          fail(le, "<inertial><inertia> has an element beyond ±" + fmt(UrdfLimits::max_inertia) + " kg m^2");
        }
        const Eigen::SelfAdjointEigenSolver<Mat3> es(I);
        const Vec3 e = es.eigenvalues();  // ascending
        if (e[0] < -1e-12) fail(le, "<inertial><inertia> is not positive semi-definite");
        // A rigid body's principal moments obey I1 + I2 >= I3 (each is a sum of two second moments).
        if (e[0] + e[1] < e[2] * (1.0 - 1e-3) - 1e-15) {  // 0.1 %: a flat disk's rounded moments pass
          fail(le, "<inertial><inertia> is not physical: principal moments " + fmt(e[0]) + ", " + fmt(e[1]) + ", " +
                       fmt(e[2]) + " violate the triangle inequality");
        }
        li.inertia = Tc.linear() * I * Tc.linear().transpose();
      }
      for (const auto& uc : ul->collision_array) {
        if (!uc || !uc->geometry) continue;
        CollisionShape cs;
        checkPose(uc->origin, le, "<collision><origin>");
        cs.origin = toIso(uc->origin);
        switch (uc->geometry->type) {
          case urdf::Geometry::BOX: {
            const auto& b = static_cast<const urdf::Box&>(*uc->geometry);
            cs.type = CollisionShape::Type::box;
            cs.size = Vec3(b.dim.x, b.dim.y, b.dim.z);
            break;
          }
          case urdf::Geometry::CYLINDER: {
            const auto& c = static_cast<const urdf::Cylinder&>(*uc->geometry);
            cs.type = CollisionShape::Type::cylinder;
            cs.size = Vec3(c.radius, c.length, 0.0);
            break;
          }
          case urdf::Geometry::SPHERE: {
            const auto& s = static_cast<const urdf::Sphere&>(*uc->geometry);
            cs.type = CollisionShape::Type::sphere;
            cs.size = Vec3(s.radius, 0.0, 0.0);
            break;
          }
          default: fail(le, "<collision> geometry must be a box, cylinder or sphere (meshes are not supported)");
        }
        if (!cs.size.allFinite() || (cs.size.array() < 0.0).any() || cs.size.maxCoeff() <= 0.0) {
          fail(le, "<collision> geometry has a non-positive or non-finite size");
        }
        if (cs.size.maxCoeff() > UrdfLimits::max_coordinate) {
          fail(le, "<collision> geometry is larger than " + fmt(UrdfLimits::max_coordinate) + " m");
        }
        li.collisions.push_back(cs);
      }
      if (i == 0) continue;

      const urdf::JointConstSharedPtr& uj = ul->parent_joint;
      if (!uj) fail(le, "has no parent joint");
      const int k = static_cast<int>(i) - 1;
      JointInfo& ji = m.joints_[static_cast<std::size_t>(k)];
      const std::string je = "joint " + q(uj->name);
      ji.name = uj->name;
      joint_index[ji.name] = k;
      ji.child_link = static_cast<int>(i);
      ji.parent_link = link_index.at(uj->parent_link_name);
      li.parent_joint = k;
      li.parent_link = ji.parent_link;
      checkPose(uj->parent_to_joint_origin_transform, je, "<origin>");
      ji.origin = toIso(uj->parent_to_joint_origin_transform);
      switch (uj->type) {
        case urdf::Joint::REVOLUTE: ji.type = JointType::revolute; break;
        case urdf::Joint::CONTINUOUS: ji.type = JointType::continuous; break;
        case urdf::Joint::PRISMATIC: ji.type = JointType::prismatic; break;
        case urdf::Joint::FIXED: ji.type = JointType::fixed; break;
        default: fail(je, "type must be revolute, continuous, prismatic or fixed");
      }
      if (ji.isMovable()) {
        const Vec3 a(uj->axis.x, uj->axis.y, uj->axis.z);
        if (!a.allFinite()) fail(je, "<axis> is not finite");
        // Scaled by its largest component first: the norm of (0, -1e200, 0) overflows to inf and
        // normalising by it would give a zero axis.
        const double largest = a.cwiseAbs().maxCoeff();
        if (!(largest >= 1e-9)) fail(je, "<axis> is zero");
        ji.axis = (a / largest).normalized();
        if (!ji.axis.allFinite() || std::abs(ji.axis.norm() - 1.0) > 1e-12) fail(je, "<axis> cannot be normalised");
        if (ji.type == JointType::continuous) {
          ji.limits.lower = -std::numeric_limits<double>::infinity();
          ji.limits.upper = std::numeric_limits<double>::infinity();
        }
        if (uj->limits) {
          const urdf::JointLimits& L = *uj->limits;
          if (ji.type != JointType::continuous) {
            if (!std::isfinite(L.lower) || !std::isfinite(L.upper)) fail(je, "<limit> lower/upper is not finite");
            if (std::abs(L.lower) > UrdfLimits::max_joint_limit || std::abs(L.upper) > UrdfLimits::max_joint_limit) {
              fail(je, "<limit> lower/upper is beyond ±" + fmt(UrdfLimits::max_joint_limit));
            }
            if (L.lower > L.upper)
              fail(je, "<limit> lower (" + fmt(L.lower) + ") is above upper (" + fmt(L.upper) + ")");
            ji.limits.lower = L.lower;
            ji.limits.upper = L.upper;
          }
          if (!(L.velocity >= 0.0) || !(L.effort >= 0.0)) fail(je, "<limit> velocity and effort must be non-negative");
          if (!(L.velocity <= UrdfLimits::max_rate_or_effort) || !(L.effort <= UrdfLimits::max_rate_or_effort)) {
            fail(je, "<limit> velocity and effort must be finite and at most " + fmt(UrdfLimits::max_rate_or_effort));
          }
          ji.limits.velocity = L.velocity;
          ji.limits.effort = L.effort;
        } else if (ji.type != JointType::continuous) {
          fail(je, "has no <limit>");
        }
        if (!(li.mass > 0.0)) {
          fail(le, "moves (joint " + q(uj->name) + ") but has no positive <inertial><mass>");
        }
      }
    }

    // Actuated joints: exactly Domo's 29, in joints.hpp order.
    m.actuated_to_model_.assign(kJointCount, -1);
    for (std::size_t a = 0; a < kJointCount; ++a) {
      const std::string n(kJointNames[a]);
      auto it = joint_index.find(n);
      if (it == joint_index.end())
        fail("joint " + q(n), "is missing (it is one of Domo's 29 actuated joints, joints.hpp)");
      JointInfo& ji = m.joints_[static_cast<std::size_t>(it->second)];
      const urdf::JointConstSharedPtr uj = um->getJoint(n);
      if (!ji.isMovable()) fail("joint " + q(n), "is an actuated joint but its type is fixed");
      if (uj->mimic) fail("joint " + q(n), "is an actuated joint and cannot be a <mimic>");
      ji.actuated = static_cast<int>(a);
      ji.master = static_cast<int>(a);
      ji.multiplier = 1.0;
      ji.offset = 0.0;
      m.actuated_to_model_[a] = it->second;
    }
    // Mimic joints: resolve (possibly chained) mimics to an actuated master.
    for (JointInfo& ji : m.joints_) {
      if (!ji.isMovable() || ji.actuated >= 0) continue;
      const std::string je = "joint " + q(ji.name);
      double mult = 1.0, off = 0.0;
      std::string cur = ji.name;
      for (std::size_t hops = 0;; ++hops) {
        const urdf::JointConstSharedPtr uj = um->getJoint(cur);
        if (!uj->mimic) {
          fail(je, "is movable but is neither one of Domo's 29 actuated joints nor a <mimic> of one");
        }
        const std::string target = uj->mimic->joint_name;
        if (!std::isfinite(uj->mimic->multiplier) || !std::isfinite(uj->mimic->offset)) {
          fail(je, "<mimic> multiplier/offset is not finite");
        }
        if (std::abs(uj->mimic->multiplier) > UrdfLimits::max_mimic_factor ||
            std::abs(uj->mimic->offset) > UrdfLimits::max_mimic_factor) {
          fail(je, "<mimic> multiplier/offset is beyond ±" + fmt(UrdfLimits::max_mimic_factor));
        }
        off = mult * uj->mimic->offset + off;
        mult *= uj->mimic->multiplier;
        auto it = joint_index.find(target);
        if (it == joint_index.end()) fail(je, "<mimic joint=" + q(target) + "> names an unknown joint");
        const JointInfo& tj = m.joints_[static_cast<std::size_t>(it->second)];
        if (!tj.isMovable()) fail(je, "<mimic joint=" + q(target) + "> names a fixed joint");
        if (tj.actuated >= 0) {
          ji.master = tj.actuated;
          break;
        }
        if (hops > m.joints_.size()) fail(je, "<mimic> joints form a cycle");
        cur = target;
      }
      ji.multiplier = mult;
      ji.offset = off;
    }

    // Support joints of every link.
    m.support_.resize(m.links_.size());
    for (std::size_t i = 1; i < m.links_.size(); ++i) {
      const LinkInfo& li = m.links_[i];
      m.support_[i] = m.support_[static_cast<std::size_t>(li.parent_link)];
      if (m.joints_[static_cast<std::size_t>(li.parent_joint)].isMovable()) m.support_[i].push_back(li.parent_joint);
    }

    // Named chains.
    const auto addChain = [&](std::string_view name, const std::string& base, const std::string& tip) {
      const std::string ce = "chain " + q(std::string(name));
      auto b = link_index.find(base);
      if (b == link_index.end()) fail(ce, "needs link " + q(base) + ", which does not exist");
      auto t = link_index.find(tip);
      if (t == link_index.end()) fail(ce, "needs link " + q(tip) + ", which does not exist");
      if (!m.isAncestor(b->second, t->second)) fail(ce, "link " + q(tip) + " is not below link " + q(base));
      Chain c;
      c.name = std::string(name);
      c.base_link = b->second;
      c.tip_link = t->second;
      for (int k : m.support_[static_cast<std::size_t>(t->second)]) {
        if (!m.isAncestor(b->second, m.joints_[static_cast<std::size_t>(k)].parent_link)) continue;
        const JointInfo& jk = m.joints_[static_cast<std::size_t>(k)];
        if (jk.actuated < 0) fail(ce, "passes through the passive joint " + q(jk.name));
        c.model_joints.push_back(k);
        c.actuated.push_back(jk.actuated);
      }
      m.chains_.push_back(std::move(c));
    };
    const std::string base = root->name;
    addChain(kRightArmChain, base, "right_hand");
    addChain(kLeftArmChain, base, "left_hand");
    addChain(kHeadRightCameraChain, base, "right_camera");
    addChain(kHeadLeftCameraChain, base, "left_camera");
    for (Side s : {Side::right, Side::left}) {
      const Chain& c = m.armChain(s);
      for (std::size_t j = 0; j < kArmDof; ++j) {
        if (c.actuated.size() != kArmDof || c.actuated[j] != static_cast<int>(armBegin(s) + j)) {
          fail("chain " + q(c.name),
               "must consist of the six " + std::string(sideName(s)) + " arm joints of joints.hpp, shoulder to wrist");
        }
      }
    }

    m.lower_.resize(kJointCount);
    m.upper_.resize(kJointCount);
    m.velocity_.resize(kJointCount);
    m.effort_.resize(kJointCount);
    for (std::size_t a = 0; a < kJointCount; ++a) {
      const JointLimits& L = m.joints_[static_cast<std::size_t>(m.actuated_to_model_[a])].limits;
      const auto ia = static_cast<Eigen::Index>(a);
      m.lower_[ia] = L.lower;
      m.upper_[ia] = L.upper;
      m.velocity_[ia] = L.velocity;
      m.effort_[ia] = L.effort;
    }
    return m;
  }
};

RobotModel RobotModel::fromString(const std::string& urdf_xml, const std::string& source_name,
                                  const RobotModelOptions& options) {
  return RobotModelBuilder{source_name}.build(urdf_xml, options);
}

RobotModel RobotModel::fromFile(const std::string& path, const RobotModelOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ModelError(path, "", "cannot open the file");
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(path, ec);
  if (!ec && bytes > UrdfLimits::max_bytes) {
    throw ModelError(path, "XML document",
                     "refused before parsing: the file is " + std::to_string(bytes) +
                         " bytes, more than the limit of " + std::to_string(UrdfLimits::max_bytes) + " bytes");
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  return fromString(ss.str(), path, options);
}

RobotModel RobotModel::loadDefault(const RobotModelOptions& options) {
  return fromFile(domo::dataPath("domo.urdf"), options);
}

int RobotModel::linkIndex(std::string_view name) const {
  for (std::size_t i = 0; i < links_.size(); ++i) {
    if (links_[i].name == name) return static_cast<int>(i);
  }
  throw std::out_of_range("RobotModel " + q(name_) + ": no link named " + q(std::string(name)));
}

int RobotModel::jointIndex(std::string_view name) const {
  for (std::size_t k = 0; k < joints_.size(); ++k) {
    if (joints_[k].name == name) return static_cast<int>(k);
  }
  throw std::out_of_range("RobotModel " + q(name_) + ": no joint named " + q(std::string(name)));
}

bool RobotModel::hasLink(std::string_view name) const noexcept {
  return std::any_of(links_.begin(), links_.end(), [&](const LinkInfo& l) { return l.name == name; });
}

bool RobotModel::isAncestor(int a, int d) const noexcept {
  while (d >= 0) {
    if (d == a) return true;
    d = links_[static_cast<std::size_t>(d)].parent_link;
  }
  return false;
}

const Chain& RobotModel::chain(std::string_view name) const {
  for (const Chain& c : chains_) {
    if (c.name == name) return c;
  }
  std::string known;
  for (const Chain& c : chains_) known += (known.empty() ? "" : ", ") + c.name;
  throw std::out_of_range("RobotModel " + q(name_) + ": no chain named " + q(std::string(name)) + " (chains: " + known +
                          ")");
}

double RobotModel::totalMass() const noexcept {
  double m = 0.0;
  for (const LinkInfo& l : links_) m += l.mass;
  return m;
}

}  // namespace domo::body
