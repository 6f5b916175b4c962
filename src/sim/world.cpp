#include "world.hpp"

#include <atomic>
#include <cstring>
#include <mutex>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "domo/sim/face_drawing.hpp"

namespace domo::sim::detail {
namespace {

std::atomic<std::size_t> g_warnings{0};
char g_last_warning[512] = {0};
std::once_flag g_handlers_once;

void onWarning(const char* msg) {
  // Called inside mj_step: no allocation, no logging; keep a copy of the message.
  std::strncpy(g_last_warning, msg, sizeof(g_last_warning) - 1);
  g_warnings.fetch_add(1, std::memory_order_relaxed);
}

void onError(const char* msg) { throw std::runtime_error(std::string("MuJoCo error: ") + msg); }

cv::Mat textureImage(const TextureFill& t, const Scenario& s) {
  switch (t.kind) {
    case TextureFill::Kind::face: {
      FaceDrawingParams fp;
      fp.width = t.width;
      fp.height = t.height;
      fp.skin_rgb = s.person.skin_rgb;
      fp.hair_rgb = s.person.hair_rgb;
      return drawFace(fp, t.seed);
    }
    case TextureFill::Kind::skin: return drawSkin(s.person.skin_rgb, t.width, t.height, 0.06, t.seed);
    case TextureFill::Kind::clutter_wall:
      if (!s.background.clutter) return cv::Mat(t.height, t.width, CV_8UC3, cv::Scalar(200, 204, 206));
      return drawClutter(t.width, t.height, t.seed);
    case TextureFill::Kind::wood: return drawWood(t.width, t.height, t.seed);
    case TextureFill::Kind::floor: return drawFloor(t.width, t.height, t.seed);
  }
  return cv::Mat(t.height, t.width, CV_8UC3, cv::Scalar(128, 128, 128));
}

}  // namespace

void installMujocoHandlers() {
  std::call_once(g_handlers_once, [] {
    mju_user_warning = onWarning;
    mju_user_error = onError;
  });
}
std::size_t mujocoWarningCount() noexcept { return g_warnings.load(std::memory_order_relaxed); }
std::string lastMujocoWarning() { return std::string(g_last_warning); }

World::World(const body::RobotModel& robot, const Scenario& scenario, const SimParams& params)
    : calibration_(drawCalibration(params.calibration, robot)) {
  installMujocoHandlers();
  SceneDescription scene = buildScene(robot, scenario, params, calibration_);
  xml_ = scene.xml;

  // Load from a heap-allocated VFS (mjVFS is about 2 MB).
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* fname = "domo_scene.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), fname, static_cast<int>(xml_.size())) != 0) {
    throw std::runtime_error("domo::sim: could not create the scene in the MuJoCo VFS");
  }
  const int fid = mj_findFileVFS(vfs.get(), fname);
  std::memcpy(vfs->filedata[fid], xml_.data(), xml_.size());
  char err[1024] = {0};
  mjModel* m = mj_loadXML(fname, vfs.get(), err, sizeof(err));
  mj_deleteVFS(vfs.get());
  if (!m) throw std::runtime_error(std::string("domo::sim: MuJoCo rejected the generated scene: ") + err);
  model_.reset(m);
  data_.reset(mj_makeData(m));
  if (!data_) throw std::runtime_error("domo::sim: mj_makeData failed");

  // Fill the placeholder textures (RGB rows, first row = top of the image).
  for (const TextureFill& t : scene.textures) {
    const int id = mj_name2id(m, mjOBJ_TEXTURE, t.name.c_str());
    if (id < 0) continue;
    cv::Mat bgr = textureImage(t, scenario);
    cv::Mat rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    if (rgb.cols != m->tex_width[id] || rgb.rows != m->tex_height[id]) {
      cv::resize(rgb, rgb, cv::Size(m->tex_width[id], m->tex_height[id]));
    }
    if (!rgb.isContinuous()) rgb = rgb.clone();
    std::memcpy(m->tex_rgb + m->tex_adr[id], rgb.data, static_cast<std::size_t>(rgb.total() * 3));
  }

  for (std::size_t i = 0; i < body::kJointCount; ++i) {
    const std::string name(body::kJointNames[i]);
    const int jid = mj_name2id(m, mjOBJ_JOINT, name.c_str());
    if (jid < 0) throw std::runtime_error("domo::sim: joint '" + name + "' missing from the generated model");
    joint_qpos_[i] = m->jnt_qposadr[jid];
    joint_dof_[i] = m->jnt_dofadr[jid];
  }
  for (int side = 0; side < 2; ++side) {
    const std::string prefix = side == 0 ? "right_" : "left_";
    palm_body_[static_cast<std::size_t>(side)] = bodyOrMinus1(prefix + "palm");
    forearm_body_[static_cast<std::size_t>(side)] = bodyOrMinus1(prefix + "forearm");
    hand_body_[static_cast<std::size_t>(side)] = bodyOrMinus1(prefix + "hand");
  }
  // Power-grasp geometry of each hand from the URDF: the thumb (finger 0) stands on the palm face;
  // a grasped cylinder lies between the thumb's knuckle and the two fingers' knuckles (the spread
  // joint's origin), 12 mm toward the fingers from the midpoint (where the fingers wrap it).
  for (int side = 0; side < 2; ++side) {
    const std::string prefix = side == 0 ? "right_" : "left_";
    if (!robot.hasLink(prefix + "palm")) continue;
    try {
      const Vec3 thumb = robot.joint(robot.jointIndex(prefix + "finger0")).origin.translation();
      const Vec3 spread = robot.joint(robot.jointIndex(prefix + "spread")).origin.translation();
      grasp_[static_cast<std::size_t>(side)].palm_face = std::abs(thumb.y());
      grasp_[static_cast<std::size_t>(side)].height = 0.5 * (thumb.z() + spread.z()) - 0.012;
    } catch (const std::out_of_range&) {
      // A hand without these joints keeps the defaults.
    }
  }
  hand_geom_.assign(static_cast<std::size_t>(m->ngeom), {false, false});
  for (int g = 0; g < m->ngeom; ++g) {
    const int b = m->geom_bodyid[g];
    for (int side = 0; side < 2; ++side) {
      const int palm = palm_body_[static_cast<std::size_t>(side)];
      if (palm < 0) continue;
      // The palm body and its descendants (the fingers).
      for (int a = b; a > 0; a = m->body_parentid[a]) {
        if (a == palm) {
          hand_geom_[static_cast<std::size_t>(g)][static_cast<std::size_t>(side)] = true;
          break;
        }
      }
    }
  }

  for (const ObjectSpec& o : scenario.objects) {
    ObjectIds ids;
    ids.name = o.name;
    ids.spec = o;
    ids.body = body(o.name);
    const int jnt = m->body_jntadr[ids.body];
    ids.qpos = m->jnt_qposadr[jnt];
    ids.dof = m->jnt_dofadr[jnt];
    ids.first_geom = m->body_geomadr[ids.body];
    ids.geom_count = m->body_geomnum[ids.body];
    for (int h = 0; h < 2; ++h) {
      ids.person_grip[static_cast<std::size_t>(h)] = mj_name2id(m, mjOBJ_EQUALITY, personGripName(h, o.name).c_str());
      ids.palm_fix[static_cast<std::size_t>(h)] = mj_name2id(m, mjOBJ_EQUALITY, palmFixName(h, o.name).c_str());
    }
    objects_.push_back(ids);
  }
  resetWelds();
  mj_forward(m, data_.get());
}

int World::bodyOrMinus1(const std::string& name) const noexcept { return mj_name2id(m(), mjOBJ_BODY, name.c_str()); }

int World::body(const std::string& name) const {
  const int id = bodyOrMinus1(name);
  if (id < 0) throw std::out_of_range("domo::sim: no body named '" + name + "'");
  return id;
}
int World::geom(const std::string& name) const {
  const int id = mj_name2id(m(), mjOBJ_GEOM, name.c_str());
  if (id < 0) throw std::out_of_range("domo::sim: no geom named '" + name + "'");
  return id;
}
int World::camera(const std::string& name) const {
  const int id = mj_name2id(m(), mjOBJ_CAMERA, name.c_str());
  if (id < 0) throw std::out_of_range("domo::sim: no camera named '" + name + "'");
  return id;
}

const ObjectIds* World::object(const std::string& name) const noexcept {
  for (const ObjectIds& o : objects_) {
    if (o.name == name) return &o;
  }
  return nullptr;
}

void World::addForce(int body, const Vec3& f, const Vec3& p) noexcept {
  if (body < 0) return;
  mjtNum* x = d()->xfrc_applied + 6 * body;
  const Vec3 com(d()->xipos[3 * body], d()->xipos[3 * body + 1], d()->xipos[3 * body + 2]);
  const Vec3 tq = (p - com).cross(f);
  for (int i = 0; i < 3; ++i) {
    x[i] += f[i];
    x[3 + i] += tq[i];
  }
}

const ObjectIds& World::objectNamed(const std::string& name) const {
  const ObjectIds* o = object(name);
  if (!o) throw std::out_of_range("domo::sim: no object named '" + name + "'");
  return *o;
}

bool World::isHandGeom(int side, int g) const noexcept {
  if (g < 0 || g >= m()->ngeom || side < 0 || side > 1) return false;
  return hand_geom_[static_cast<std::size_t>(g)][static_cast<std::size_t>(side)];
}

Vec3 World::handContactForceOn(int side, int b) const noexcept {
  Vec3 total = Vec3::Zero();
  if (b < 0) return total;
  const mjModel* mm = m();
  const mjData* dd = d();
  for (int c = 0; c < dd->ncon; ++c) {
    const mjContact& con = dd->contact[c];
    const bool on2 = mm->geom_bodyid[con.geom2] == b && isHandGeom(side, con.geom1);
    const bool on1 = mm->geom_bodyid[con.geom1] == b && isHandGeom(side, con.geom2);
    if (!on1 && !on2) continue;
    mjtNum f[6];
    mj_contactForce(mm, dd, c, f);
    // The contact frame's rows are the normal (geom1 → geom2) and two tangents; f acts on geom2.
    const mjtNum* fr = con.frame;
    const Vec3 f_W =
        f[0] * Vec3(fr[0], fr[1], fr[2]) + f[1] * Vec3(fr[3], fr[4], fr[5]) + f[2] * Vec3(fr[6], fr[7], fr[8]);
    total += on2 ? f_W : Vec3(-f_W);
  }
  return total;
}

Iso3 World::cameraPose(int cam) const noexcept {
  const mjtNum* x = d()->cam_xpos + 3 * cam;
  const mjtNum* R = d()->cam_xmat + 9 * cam;
  Mat3 R_W_mj;
  R_W_mj << R[0], R[1], R[2], R[3], R[4], R[5], R[6], R[7], R[8];
  Iso3 T = Iso3::Identity();
  // {C} looks along +z with y down; the MuJoCo camera looks along −z with y up: a half turn about x.
  T.linear() = R_W_mj * Eigen::AngleAxisd(M_PI, Vec3::UnitX()).toRotationMatrix();
  T.translation() = Vec3(x[0], x[1], x[2]);
  return T;
}

Iso3 World::bodyPose(int b) const noexcept {
  Iso3 T = Iso3::Identity();
  if (b < 0) return T;
  const mjtNum* p = d()->xpos + 3 * b;
  const mjtNum* R = d()->xmat + 9 * b;
  Mat3 rot;
  rot << R[0], R[1], R[2], R[3], R[4], R[5], R[6], R[7], R[8];
  T.linear() = rot;
  T.translation() = Vec3(p[0], p[1], p[2]);
  return T;
}

void World::activateWeld(int eq) noexcept {
  if (eq < 0) return;
  const int b1 = m()->eq_obj1id[eq], b2 = m()->eq_obj2id[eq];
  const Iso3 T1 = bodyPose(b1), T2 = bodyPose(b2);
  const Iso3 rel = T1.inverse() * T2;
  mjtNum* data = m()->eq_data + mjNEQDATA * eq;
  // Layout in 2.2.2: [0..2] anchor, [3..5] relpose position, [6..9] relpose quaternion.
  data[0] = data[1] = data[2] = 0.0;
  writePose(rel, data + 3);
  m()->eq_active[eq] = 1;
}

void World::deactivateWeld(int eq) noexcept {
  if (eq >= 0) m()->eq_active[eq] = 0;
}

void World::resetWelds() noexcept {
  for (int i = 0; i < m()->neq; ++i) {
    if (m()->eq_type[i] == mjEQ_WELD) m()->eq_active[i] = 0;
  }
}

}  // namespace domo::sim::detail
