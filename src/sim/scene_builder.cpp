#include "scene_builder.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "domo/body/joints.hpp"
#include "object_geometry.hpp"

namespace domo::sim::detail {
namespace {

using body::JointType;

std::string num(double v) {
  std::ostringstream os;
  os << std::setprecision(9) << v;
  return os.str();
}
std::string vec(const Vec3& v) { return num(v.x()) + " " + num(v.y()) + " " + num(v.z()); }
std::string quat(const Quat& q) { return num(q.w()) + " " + num(q.x()) + " " + num(q.y()) + " " + num(q.z()); }
std::string rgba(const Vec3& c, double a = 1.0) { return vec(c) + " " + num(a); }

/// Camera orientation (MuJoCo: looks along −z, y up) looking from pos at target.
Quat lookAt(const Vec3& pos, const Vec3& target) {
  const Vec3 z = -(target - pos).normalized();
  Vec3 x = Vec3::UnitZ().cross(z);
  if (x.norm() < 1e-9) x = Vec3::UnitX();
  x.normalize();
  const Vec3 y = z.cross(x);
  Mat3 R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = z;
  return Quat(R);
}

/// Orientation whose local z points along `normal` and local y along `up` (a panel facing normal).
Quat panelFacing(const Vec3& normal, const Vec3& up = Vec3::UnitZ()) {
  const Vec3 z = normal.normalized();
  Vec3 y = (up - up.dot(z) * z).normalized();
  const Vec3 x = y.cross(z);
  Mat3 R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = z;
  return Quat(R);
}

bool isPadLink(const std::string& name) {
  return name.find("palm") != std::string::npos || name.find("finger") != std::string::npos;
}

int sideOfLink(const std::string& name) {
  if (name.rfind("right_", 0) == 0) return 0;
  if (name.rfind("left_", 0) == 0) return 1;
  return -1;
}

struct RobotWriter {
  const body::RobotModel& model;
  const SimParams& params;
  const CalibrationDraw& calibration;
  std::ostringstream& os;
  std::vector<std::vector<int>> children;  // link → child joints

  void writeLink(int link, int depth) {
    const body::LinkInfo& L = model.link(link);
    const std::string pad(static_cast<std::size_t>(2 * depth), ' ');
    // Inertial (skipped for massless frames such as {H} and {C}).
    if (L.mass > 0.0) {
      const Mat3& I = L.inertia;
      os << pad << "<inertial pos=\"" << vec(L.com) << "\" mass=\"" << num(L.mass) << "\" fullinertia=\""
         << num(I(0, 0)) << " " << num(I(1, 1)) << " " << num(I(2, 2)) << " " << num(I(0, 1)) << " " << num(I(0, 2))
         << " " << num(I(1, 2)) << "\"/>\n";
    }
    const int side = sideOfLink(L.name);
    const bool pad_link = isPadLink(L.name);
    const char* cls = side == 0   ? (pad_link ? "pad_right" : "robot_right")
                      : side == 1 ? (pad_link ? "pad_left" : "robot_left")
                                  : "robot_core";
    int gi = 0;
    for (const body::CollisionShape& c : L.collisions) {
      const Quat q(c.origin.rotation());
      os << pad << "<geom name=\"" << L.name << "_g" << gi++ << "\" class=\"" << cls << "\" pos=\""
         << vec(c.origin.translation()) << "\" quat=\"" << quat(q) << "\" ";
      switch (c.type) {
        case body::CollisionShape::Type::box: os << "type=\"box\" size=\"" << vec(0.5 * c.size) << "\""; break;
        case body::CollisionShape::Type::cylinder: {
          // A capsule of the same radius and overall length: analytic contacts with boxes and
          // capsules (a cylinder goes through libccd and gets one contact per pair).
          const double r = c.size.x(), half = 0.5 * c.size.y();
          os << "type=\"capsule\" size=\"" << num(r) << " " << num(std::max(half - r, 0.25 * half)) << "\"";
          break;
        }
        case body::CollisionShape::Type::sphere: os << "type=\"sphere\" size=\"" << num(c.size.x()) << "\""; break;
      }
      os << " material=\"" << (pad_link ? "rubber" : "domo_grey") << "\"/>\n";
    }
    // Eyes (visual only): the URDF's eye spheres; the camera sits 25 mm in front of the centre.
    if (L.name == "right_eye" || L.name == "left_eye") {
      os << pad << "<geom class=\"visual\" type=\"sphere\" size=\"0.018\" material=\"eye_white\"/>\n";
      os << pad << "<geom class=\"visual\" type=\"cylinder\" size=\"0.008 0.002\" pos=\"0.0175 0 0\" quat=\""
         << quat(Quat::FromTwoVectors(Vec3::UnitZ(), Vec3::UnitX())) << "\" rgba=\"0.05 0.05 0.05 1\"/>\n";
    }
    // Cameras: {C} has z along the optical axis and y down; a MuJoCo camera looks along −z with y up.
    // The camera sits where the calibration error puts it on its link (the URDF's {C} when it is
    // zero) and renders with the true focal length.
    const int eye = L.name == "right_camera" ? 0 : L.name == "left_camera" ? 1 : -1;
    if (eye >= 0) {
      const std::size_t e = static_cast<std::size_t>(eye);
      const vision::CameraIntrinsics k =
          params.eye_intrinsics.scaled(static_cast<double>(params.image_width) / params.eye_intrinsics.width);
      const double f = k.f * calibration.focal_scale[e];
      const double fovy = 2.0 * std::atan(0.5 * k.height / f) * 180.0 / M_PI;
      const Iso3& T = calibration.T_Cn_C[e];
      const Quat q_link_cam(T.rotation() * Eigen::AngleAxisd(M_PI, Vec3::UnitX()).toRotationMatrix());
      os << pad << "<camera name=\"" << kEyeCamera[eye] << "\" pos=\"" << vec(T.translation()) << "\" quat=\""
         << quat(q_link_cam) << "\" fovy=\"" << num(fovy) << "\"/>\n";
    }
    for (int j : children[static_cast<std::size_t>(link)]) writeJoint(j, depth);
  }

  void writeJoint(int k, int depth) {
    const body::JointInfo& J = model.joint(k);
    const std::string pad(static_cast<std::size_t>(2 * depth), ' ');
    const body::LinkInfo& child = model.link(J.child_link);
    os << pad << "<body name=\"" << child.name << "\" pos=\"" << vec(J.origin.translation()) << "\" quat=\""
       << quat(Quat(J.origin.rotation())) << "\">\n";
    if (J.isMovable()) {
      const std::string& n = J.name;
      const bool hand = n.find("finger") != std::string::npos || n.find("spread") != std::string::npos;
      const bool eye = n.find("eye") != std::string::npos || n == "eyelids";
      const bool head = !hand && !eye && (n.find("neck") != std::string::npos || n.find("head") != std::string::npos);
      const auto actuated =
          J.actuated >= 0 ? std::optional<body::Joint>(static_cast<body::Joint>(J.actuated)) : std::nullopt;
      const bool stiff_motor = actuated && !body::isSea(*actuated);
      double damping = params.joints.arm_damping;
      if (hand) damping = params.joints.hand_damping;
      if (head) damping = params.joints.head_damping;
      if (eye) damping = params.joints.eye_damping;
      double armature = 0.0;
      if (stiff_motor) armature = eye ? params.joints.eye_armature : params.joints.stiff_motor_armature;
      os << pad << "  <joint name=\"" << n << "\" type=\"" << (J.type == JointType::prismatic ? "slide" : "hinge")
         << "\" axis=\"" << vec(J.axis) << "\"";
      if (J.type != JointType::continuous) {
        os << " limited=\"true\" range=\"" << num(J.limits.lower) << " " << num(J.limits.upper) << "\"";
      }
      os << " damping=\"" << num(damping) << "\" armature=\"" << num(armature) << "\"/>\n";
    }
    writeLink(J.child_link, depth + 1);
    os << pad << "</body>\n";
  }
};

void writeDefaults(std::ostringstream& os, const SimParams& p) {
  const ContactParams& c = p.contact;
  const std::string pad_contact = "friction=\"" + num(c.finger_friction) + " 0.01 0.0002\" condim=\"4\" solref=\"" +
                                  num(c.finger_solref_timeconst) + " 1\" solimp=\"0.9 0.99 " +
                                  num(c.finger_solimp_width) + " 0.5 2\"";
  // Collision bits: 1 environment (table, shelf), 2 objects, 4 right arm, 8 left arm, 16 torso and
  // head, 32 floor. The arms collide with the furniture, the objects, each other and the torso and
  // head, not with themselves or the floor (out of reach). Only objects collide with the floor. The walls
  // are visual: far from everything, their large bounding spheres would otherwise send every robot
  // geom to the narrow phase each step (38 us of a 68 us step).
  os << "  <default>\n"
        "    <geom friction=\"0.7 0.005 0.0001\"/>\n"
        "    <default class=\"env\"><geom contype=\"1\" conaffinity=\"0\" condim=\"3\"/></default>\n"
        "    <default class=\"object\"><geom contype=\"2\" conaffinity=\"35\" condim=\"4\"/></default>\n"
        "    <default class=\"floor\"><geom contype=\"32\" conaffinity=\"0\" condim=\"3\"/></default>\n"
        "    <default class=\"robot_right\"><geom contype=\"4\" conaffinity=\"11\" condim=\"3\"/></default>\n"
        "    <default class=\"robot_left\"><geom contype=\"8\" conaffinity=\"7\" condim=\"3\"/></default>\n"
        "    <default class=\"robot_core\"><geom contype=\"16\" conaffinity=\"15\" condim=\"3\"/></default>\n"
        "    <default class=\"pad_right\"><geom contype=\"4\" conaffinity=\"11\" "
     << pad_contact
     << "/></default>\n"
        "    <default class=\"pad_left\"><geom contype=\"8\" conaffinity=\"7\" "
     << pad_contact
     << "/></default>\n"
        "    <default class=\"visual\"><geom contype=\"0\" conaffinity=\"0\" group=\"1\"/></default>\n"
        "  </default>\n";
}

void writeAssets(std::ostringstream& os, const Scenario& s, std::vector<TextureFill>& fills) {
  os << "  <asset>\n";
  auto flat = [&](const std::string& name, TextureFill::Kind kind, int w, int h, std::uint64_t seed) {
    os << "    <texture name=\"" << name << "\" type=\"2d\" builtin=\"flat\" width=\"" << w << "\" height=\"" << h
       << "\" rgb1=\"0.5 0.5 0.5\"/>\n";
    fills.push_back(TextureFill{name, kind, w, h, seed});
  };
  const std::uint64_t seed = s.seed;
  flat("tex_wall_front", TextureFill::Kind::clutter_wall, 1024, 512, s.background.seed * 31 + 1);
  flat("tex_wall_left", TextureFill::Kind::clutter_wall, 1024, 512, s.background.seed * 31 + 2);
  flat("tex_wall_right", TextureFill::Kind::clutter_wall, 1024, 512, s.background.seed * 31 + 3);
  flat("tex_wall_back", TextureFill::Kind::clutter_wall, 1024, 512, s.background.seed * 31 + 4);
  flat("tex_wood", TextureFill::Kind::wood, 256, 256, seed * 17 + 5);
  flat("tex_floor", TextureFill::Kind::floor, 256, 256, seed * 17 + 6);
  flat("tex_face", TextureFill::Kind::face, 200, 240, seed * 17 + 7);
  flat("tex_skin", TextureFill::Kind::skin, 64, 64, seed * 17 + 8);
  const bool clutter = s.background.clutter;
  os << "    <material name=\"wall_front\" texture=\"tex_wall_front\" texrepeat=\"2 1\" rgba=\""
     << (clutter ? "1 1 1 1" : "0.8 0.8 0.78 1") << "\"/>\n";
  os << "    <material name=\"wall_left\" texture=\"tex_wall_left\" texrepeat=\"2 1\" rgba=\""
     << (clutter ? "1 1 1 1" : "0.8 0.8 0.78 1") << "\"/>\n";
  os << "    <material name=\"wall_right\" texture=\"tex_wall_right\" texrepeat=\"2 1\" rgba=\""
     << (clutter ? "1 1 1 1" : "0.8 0.8 0.78 1") << "\"/>\n";
  os << "    <material name=\"wall_back\" texture=\"tex_wall_back\" texrepeat=\"2 1\" rgba=\""
     << (clutter ? "1 1 1 1" : "0.8 0.8 0.78 1") << "\"/>\n";
  os << "    <material name=\"wood\" texture=\"tex_wood\" texrepeat=\"2 2\" rgba=\"" << rgba(s.table.color * 1.6)
     << "\"/>\n";
  os << "    <material name=\"floor\" texture=\"tex_floor\" texrepeat=\"6 6\" texuniform=\"true\"/>\n";
  os << "    <material name=\"face\" texture=\"tex_face\" specular=\"0.1\" shininess=\"0.1\"/>\n";
  os << "    <material name=\"skin\" texture=\"tex_skin\" texrepeat=\"3 3\" specular=\"0.1\"/>\n";
  os << "    <material name=\"domo_grey\" rgba=\"0.6 0.62 0.65 1\" specular=\"0.4\"/>\n";
  os << "    <material name=\"rubber\" rgba=\"0.22 0.22 0.24 1\" specular=\"0.1\"/>\n";
  os << "    <material name=\"eye_white\" rgba=\"0.85 0.85 0.82 1\"/>\n";
  os << "    <material name=\"shirt\" rgba=\"" << rgba(s.person.shirt_rgb) << "\" specular=\"0.05\"/>\n";
  os << "    <material name=\"trousers\" rgba=\"0.15 0.15 0.2 1\" specular=\"0.05\"/>\n";
  os << "    <material name=\"hair\" rgba=\"" << rgba(s.person.hair_rgb) << "\" specular=\"0.05\"/>\n";
  os << "    <material name=\"fiducial\" rgba=\"" << rgba(s.shelf.fiducial_color) << "\" emission=\"0.3\"/>\n";
  for (const MarkerSpec& m : s.markers) {
    // Fully emissive: the marker's colour does not depend on the lighting (calibration targets).
    os << "    <material name=\"marker_" << m.name << "\" rgba=\"" << rgba(m.color)
       << "\" emission=\"1\" specular=\"0\"/>\n";
  }
  os << "  </asset>\n";
}

void writeLights(std::ostringstream& os, const Scenario& s) {
  const double k = s.lighting.intensity;
  if (s.lighting.preset == LightingPreset::day) {
    // Daylight: bright diffuse ceiling light from above-front plus a fill light behind the robot.
    os << "    <light name=\"sun\" directional=\"true\" pos=\"0.5 0 3\" dir=\"0.25 0.1 -1\" diffuse=\"" << num(0.6 * k)
       << " " << num(0.6 * k) << " " << num(0.58 * k) << "\" ambient=\"" << num(0.38 * k) << " " << num(0.38 * k) << " "
       << num(0.38 * k) << "\" specular=\"0.1 0.1 0.1\" castshadow=\"false\"/>\n";
    os << "    <light name=\"fill\" directional=\"true\" pos=\"-1 0 1.5\" dir=\"1 0 -0.3\" diffuse=\"" << num(0.3 * k)
       << " " << num(0.3 * k) << " " << num(0.3 * k) << "\" specular=\"0 0 0\" castshadow=\"false\"/>\n";
  } else {
    // Night: one warm lamp above the table, low ambient light.
    os << "    <light name=\"lamp\" pos=\"0.7 0.2 1.3\" dir=\"0 0 -1\" directional=\"false\" attenuation=\"1 0.1 0\" "
          "cutoff=\"80\" exponent=\"2\" diffuse=\""
       << num(0.8 * k) << " " << num(0.66 * k) << " " << num(0.48 * k) << "\" ambient=\"" << num(0.17 * k) << " "
       << num(0.155 * k) << " " << num(0.14 * k) << "\" specular=\"0.05 0.05 0.05\" castshadow=\"false\"/>\n";
  }
}

void writeWorld(std::ostringstream& os, const Scenario& s) {
  const double floor_z = -s.robot.base_height;
  os << "    <geom name=\"floor\" class=\"floor\" type=\"plane\" pos=\"0 0 " << num(floor_z)
     << "\" size=\"6 6 0.1\" material=\"floor\"/>\n";
  // Pedestal under the torso (visual: the torso is fixed to the world).
  os << "    <geom name=\"pedestal\" class=\"visual\" type=\"box\" pos=\"0 0 " << num(0.5 * floor_z - 0.001)
     << "\" size=\"0.12 0.14 " << num(-0.5 * floor_z - 0.001) << "\" rgba=\"0.25 0.25 0.28 1\"/>\n";
  // Walls: thin boxes whose local +z faces the robot, so the 2D texture maps onto the visible face.
  const double wx = s.background.wall_distance, wall_h = 3.0, zc = floor_z + 0.5 * wall_h;
  auto wall = [&](const char* name, const char* mat, const Vec3& pos, const Vec3& normal, double width) {
    os << "    <geom name=\"" << name << "\" class=\"visual\" type=\"box\" pos=\"" << vec(pos) << "\" quat=\""
       << quat(panelFacing(normal)) << "\" size=\"" << num(0.5 * width) << " " << num(0.5 * wall_h)
       << " 0.02\" material=\"" << mat << "\"/>\n";
  };
  wall("wall_front", "wall_front", Vec3(wx + 0.02, 0, zc), -Vec3::UnitX(), 5.0);
  wall("wall_left", "wall_left", Vec3(0.4, 2.02, zc), -Vec3::UnitY(), 4.0);
  wall("wall_right", "wall_right", Vec3(0.4, -2.02, zc), Vec3::UnitY(), 4.0);
  wall("wall_back", "wall_back", Vec3(-1.62, 0, zc), Vec3::UnitX(), 5.0);

  if (s.table.enabled) {
    const TableSpec& t = s.table;
    const double top = 0.03;
    os << "    <body name=\"table\" pos=\"" << vec(t.position) << "\">\n";
    os << "      <geom name=\"table_top\" class=\"env\" type=\"box\" pos=\"0 0 " << num(-0.5 * top) << "\" size=\""
       << num(0.5 * t.size.x()) << " " << num(0.5 * t.size.y()) << " " << num(0.5 * top)
       << "\" material=\"wood\" friction=\"" << num(t.friction) << " 0.005 0.0001\"/>\n";
    const double leg_h = t.position.z() - floor_z - top;
    if (leg_h > 0.02) {
      for (int i = 0; i < 4; ++i) {
        const double lx = (i & 1 ? 1 : -1) * (0.5 * t.size.x() - 0.04);
        const double ly = (i & 2 ? 1 : -1) * (0.5 * t.size.y() - 0.04);
        os << "      <geom class=\"env\" type=\"box\" pos=\"" << num(lx) << " " << num(ly) << " "
           << num(-top - 0.5 * leg_h) << "\" size=\"0.025 0.025 " << num(0.5 * leg_h) << "\" rgba=\""
           << rgba(s.table.color * 0.7) << "\"/>\n";
      }
    }
    os << "    </body>\n";
  }

  if (s.shelf.enabled) {
    // A mocap body at the centre of the top of the leading edge; the board extends along local +x
    // (its heading `yaw`), the fiducial stickers lie on top at the leading edge.
    const ShelfSpec& sh = s.shelf;
    const Quat q(Eigen::AngleAxisd(sh.yaw, Vec3::UnitZ()));
    os << "    <body name=\"" << kShelfBody << "\" mocap=\"true\" pos=\"" << vec(sh.position) << "\" quat=\"" << quat(q)
       << "\">\n";
    os << "      <geom name=\"shelf_board\" class=\"env\" type=\"box\" pos=\"" << num(0.5 * sh.depth) << " 0 "
       << num(-0.5 * sh.thickness) << "\" size=\"" << num(0.5 * sh.depth) << " " << num(0.5 * sh.width) << " "
       << num(0.5 * sh.thickness) << "\" rgba=\"" << rgba(sh.color) << "\"/>\n";
    for (int i = 0; i < 2; ++i) {
      const double y = (i == 0 ? -0.5 : 0.5) * sh.fiducial_spacing;
      os << "      <geom name=\"shelf_fiducial_" << i << "\" class=\"visual\" type=\"box\" pos=\""
         << num(0.5 * sh.fiducial_size + 0.002) << " " << num(y) << " 0.0006\" size=\"" << num(0.5 * sh.fiducial_size)
         << " " << num(0.5 * sh.fiducial_size) << " 0.0006\" material=\"fiducial\"/>\n";
    }
    // Two legs at the back corners down to the floor.
    const double leg_h = sh.position.z() - sh.thickness - floor_z;
    if (leg_h > 0.02) {
      for (int i = 0; i < 2; ++i) {
        const double y = (i == 0 ? -1 : 1) * (0.5 * sh.width - 0.03);
        os << "      <geom class=\"env\" type=\"box\" pos=\"" << num(sh.depth - 0.03) << " " << num(y) << " "
           << num(-sh.thickness - 0.5 * leg_h) << "\" size=\"0.02 0.02 " << num(0.5 * leg_h) << "\" rgba=\""
           << rgba(sh.color * 0.8) << "\"/>\n";
      }
    }
    os << "    </body>\n";
  }

  for (const MarkerSpec& m : s.markers) {
    os << "    <geom name=\"marker_" << m.name << "\" class=\"visual\" type=\"sphere\" pos=\"" << vec(m.position)
       << "\" size=\"" << num(m.radius) << "\" material=\"marker_" << m.name << "\"/>\n";
  }

  for (const ObjectSpec& o : s.objects) {
    const Quat q = Quat(Eigen::AngleAxisd(o.rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(o.rpy.y(), Vec3::UnitY()) *
                        Eigen::AngleAxisd(o.rpy.x(), Vec3::UnitX()));
    os << "    <body name=\"" << o.name << "\" pos=\"" << vec(o.position) << "\" quat=\"" << quat(q) << "\">\n";
    os << "      <freejoint name=\"" << o.name << "_free\"/>\n";
    int gi = 0;
    for (const GeomDef& g : objectGeoms(o)) {
      os << "      <geom name=\"" << o.name << "_g" << gi++ << "\" class=\"object\" type=\"" << mjcfTypeName(g.type)
         << "\" size=\"" << vec(g.size) << "\" pos=\"" << vec(g.pos) << "\" quat=\"" << quat(g.quat) << "\" mass=\""
         << num(g.mass) << "\" rgba=\"" << rgba(g.rgb) << "\" friction=\"" << num(o.friction) << " 0.005 0.0001\"/>\n";
    }
    os << "    </body>\n";
  }
}

void writePerson(std::ostringstream& os, const Scenario& s) {
  // Mocap bodies, visual only; poses are set every step by the person's behaviour. Root frame at
  // the feet, local x forward. Dimensions scale with the height.
  const PersonSpec& p = s.person;
  const double H = p.height, floor_z = -s.robot.base_height;
  const double head_z = H - 0.12, shoulder_z = 0.82 * H, hip_z = 0.52 * H;
  const double hw = p.head_width;
  os << "    <body name=\"" << kPersonRoot << "\" mocap=\"true\" pos=\"" << num(p.position.x()) << " "
     << num(p.position.y()) << " " << num(floor_z) << "\">\n";
  // Legs and torso.
  for (int i = 0; i < 2; ++i) {
    const double y = i == 0 ? -0.1 : 0.1;
    os << "      <geom class=\"visual\" type=\"capsule\" fromto=\"0 " << num(y) << " 0.06 0 " << num(y) << " "
       << num(hip_z) << "\" size=\"0.065\" material=\"trousers\"/>\n";
  }
  os << "      <geom name=\"person_torso\" class=\"visual\" type=\"box\" pos=\"0 0 " << num(0.5 * (hip_z + shoulder_z))
     << "\" size=\"0.11 0.2 " << num(0.5 * (shoulder_z - hip_z) + 0.04) << "\" material=\"shirt\"/>\n";
  os << "      <geom class=\"visual\" type=\"capsule\" fromto=\"0 0 " << num(shoulder_z) << " 0 0 "
     << num(head_z - 0.09) << "\" size=\"0.05\" material=\"skin\"/>\n";
  // Head: a hair-coloured ellipsoid with the face panel in front (local +z of the panel faces
  // forward, local y up, so the 2D face texture is upright for an observer in front).
  os << "      <body name=\"person_head\" pos=\"0 0 " << num(head_z) << "\">\n";
  os << "        <geom name=\"person_head_shell\" class=\"visual\" type=\"ellipsoid\" size=\"" << num(0.55 * hw) << " "
     << num(0.55 * hw) << " " << num(0.68 * hw) << "\" material=\"hair\"/>\n";
  const double panel_w = hw / 0.88 * 1.0, panel_h = panel_w * 1.2;
  os << "        <geom name=\"person_face\" class=\"visual\" type=\"box\" pos=\"" << num(0.56 * hw + 0.006) << " 0 "
     << num(-0.02 * hw) << "\" quat=\"" << quat(panelFacing(Vec3::UnitX())) << "\" size=\"" << num(0.5 * panel_w) << " "
     << num(0.5 * panel_h) << " 0.004\" material=\"face\"/>\n";
  os << "      </body>\n";
  os << "    </body>\n";
  for (int h = 0; h < 2; ++h) {
    os << "    <body name=\"" << kPersonUpperArm[h] << "\" mocap=\"true\" pos=\"" << num(p.position.x()) << " "
       << num(p.position.y() + (h == 0 ? -0.2 : 0.2)) << " " << num(floor_z + shoulder_z - 0.15) << "\">\n";
    os << "      <geom class=\"visual\" type=\"capsule\" size=\"0.045 " << num(0.15 * H / 1.72)
       << "\" material=\"shirt\"/>\n";
    os << "    </body>\n";
    os << "    <body name=\"" << kPersonForearm[h] << "\" mocap=\"true\" pos=\"" << num(p.position.x()) << " "
       << num(p.position.y() + (h == 0 ? -0.2 : 0.2)) << " " << num(floor_z + shoulder_z - 0.43) << "\">\n";
    os << "      <geom class=\"visual\" type=\"capsule\" size=\"0.035 " << num(0.125 * H / 1.72)
       << "\" material=\"skin\"/>\n";
    os << "    </body>\n";
    // Hand frame: origin at the palm centre, local z along the fingers, local x out of the palm.
    os << "    <body name=\"" << kPersonHand[h] << "\" mocap=\"true\" pos=\"" << num(p.position.x()) << " "
       << num(p.position.y() + (h == 0 ? -0.2 : 0.2)) << " " << num(floor_z + shoulder_z - 0.62) << "\">\n";
    os << "      <geom name=\"" << kPersonHand[h]
       << "_palm\" class=\"visual\" type=\"ellipsoid\" size=\"0.02 0.045 0.055\" "
          "material=\"skin\"/>\n";
    os << "      <geom class=\"visual\" type=\"capsule\" fromto=\"0.01 " << (h == 0 ? "0.04" : "-0.04")
       << " -0.02 0.035 " << (h == 0 ? "0.065" : "-0.065") << " 0.02\" size=\"0.011\" material=\"skin\"/>\n";
    os << "    </body>\n";
  }
}

}  // namespace

std::string personGripName(int hand, const std::string& object) {
  return std::string(hand == 0 ? "person_right_grip_" : "person_left_grip_") + object;
}
std::string palmFixName(int side, const std::string& object) {
  return std::string(side == 0 ? "right_palm_fix_" : "left_palm_fix_") + object;
}

SceneDescription buildScene(const body::RobotModel& robot, const Scenario& s, const SimParams& p,
                            const CalibrationDraw& calibration) {
  SceneDescription out;
  std::ostringstream os;
  const int offw = std::max({p.external_width, p.image_width, 64});
  const int offh = std::max({p.external_height, p.image_height, 64});
  os << "<mujoco model=\"domo_sim\">\n";
  os << "  <compiler angle=\"radian\" autolimits=\"true\"/>\n";
  os << "  <option timestep=\"" << num(1.0 / p.physics_rate_hz) << "\" integrator=\"Euler\" cone=\""
     << (p.contact.elliptic_cone ? "elliptic" : "pyramidal") << "\" impratio=\"" << num(p.contact.impratio)
     << "\" noslip_iterations=\"" << p.contact.noslip_iterations << "\" gravity=\"" << vec(robot.gravity()) << "\">\n";
  if (p.contact.multiccd) os << "    <flag multiccd=\"enable\"/>\n";
  os << "  </option>\n";
  os << "  <size njmax=\"" << p.contact.max_constraint_rows << "\" nconmax=\"" << p.contact.max_contacts
     << "\" nstack=\"" << p.contact.stack_size << "\"/>\n";
  os << "  <statistic extent=\"2\" center=\"0.5 0 0.2\"/>\n";
  os << "  <visual>\n    <global offwidth=\"" << offw << "\" offheight=\"" << offh << "\"/>\n";
  os << "    <quality shadowsize=\"" << (p.shadows ? 1024 : 0) << "\" offsamples=\"" << p.msaa_samples
     << "\" numslices=\"12\" numstacks=\"6\" numquads=\"1\"/>\n";
  os << "    <map znear=\"0.005\" zfar=\"30\"/>\n";
  os << "    <headlight active=\"0\" ambient=\"0 0 0\" diffuse=\"0 0 0\" specular=\"0 0 0\"/>\n";
  os << "  </visual>\n";
  writeDefaults(os, p);
  writeAssets(os, s, out.textures);
  os << "  <worldbody>\n";
  writeLights(os, s);
  const ViewSpec& view = s.external_view;
  os << "    <camera name=\"" << kExternalCamera << "\" pos=\"" << vec(view.position) << "\" quat=\""
     << quat(lookAt(view.position, view.target)) << "\" fovy=\"" << num(view.fovy_deg) << "\"/>\n";
  writeWorld(os, s);

  // The robot: the URDF tree from its root link, which is fixed to the world ({W} = torso base).
  RobotWriter w{robot, p, calibration, os, {}};
  w.children.resize(robot.links().size());
  for (std::size_t k = 0; k < robot.joints().size(); ++k) {
    const body::JointInfo& J = robot.joints()[k];
    w.children[static_cast<std::size_t>(J.parent_link)].push_back(static_cast<int>(k));
  }
  int root = -1;
  for (std::size_t i = 0; i < robot.links().size(); ++i) {
    if (robot.links()[i].parent_link < 0) {
      if (root >= 0) throw std::invalid_argument("buildScene: robot model has more than one root link");
      root = static_cast<int>(i);
    }
  }
  if (root < 0) throw std::invalid_argument("buildScene: robot model has no root link");
  os << "    <body name=\"" << robot.link(root).name << "\" pos=\"0 0 0\">\n";
  w.writeLink(root, 3);
  os << "    </body>\n";

  if (s.person.enabled) writePerson(os, s);
  os << "  </worldbody>\n";

  // Couplings: the URDF's passive (mimic) joints as joint equalities. The second knuckle is a rigid
  // cable (§4.4.1, stiff constraint); the fingertip is spring loaded (a compliant constraint).
  os << "  <equality>\n";
  for (const body::JointInfo& J : robot.joints()) {
    if (!J.isMimic()) continue;
    const std::string& master = robot.joint(robot.modelJoint(static_cast<body::Joint>(J.master))).name;
    const bool tip = J.name.find("knuckle3") != std::string::npos;
    const double tc = tip ? p.joints.fingertip_compliance : p.joints.knuckle_coupling;
    os << "    <joint name=\"couple_" << J.name << "\" joint1=\"" << J.name << "\" joint2=\"" << master
       << "\" polycoef=\"" << num(J.offset) << " " << num(J.multiplier) << " 0 0 0\" solref=\"" << num(tc)
       << " 1\"/>\n";
  }
  for (const ObjectSpec& o : s.objects) {
    if (s.person.enabled) {
      for (int h = 0; h < 2; ++h) {
        os << "    <weld name=\"" << personGripName(h, o.name) << "\" body1=\"" << kPersonHand[h] << "\" body2=\""
           << o.name << "\" solref=\"0.01 1\" active=\"false\"/>\n";
      }
    }
    for (int side = 0; side < 2; ++side) {
      const char* palm = side == 0 ? "right_palm" : "left_palm";
      if (!robot.hasLink(palm)) continue;
      os << "    <weld name=\"" << palmFixName(side, o.name) << "\" body1=\"" << palm << "\" body2=\"" << o.name
         << "\" solref=\"0.01 1\" active=\"false\"/>\n";
    }
  }
  os << "  </equality>\n";
  os << "</mujoco>\n";
  out.xml = os.str();
  return out;
}

}  // namespace domo::sim::detail
