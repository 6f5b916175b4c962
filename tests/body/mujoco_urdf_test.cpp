// data/domo.urdf loaded by MuJoCo 2.2.2 is the same robot as RobotModel: joint axes and ranges, link
// masses, body poses, and MuJoCo's own gravity and inertia (an independent implementation) agree.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <memory>
#include <string>

#include "domo/body/kinematics.hpp"
#include "domo/core/data_path.hpp"
#include "domo/core/random.hpp"

namespace domo::body {
namespace {

struct MjDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
  void operator()(mjData* d) const { mj_deleteData(d); }
};

class MujocoUrdf : public ::testing::Test {
 protected:
  void SetUp() override {
    char err[1000] = "";
    mj_.reset(mj_loadXML(dataPath("domo.urdf").c_str(), nullptr, err, sizeof err));
    ASSERT_NE(mj_, nullptr) << err;
    md_.reset(mj_makeData(mj_.get()));
  }
  int joint(const std::string& n) const { return mj_name2id(mj_.get(), mjOBJ_JOINT, n.c_str()); }
  int body(const std::string& n) const { return mj_name2id(mj_.get(), mjOBJ_BODY, n.c_str()); }
  // MuJoCo qpos for our 29 actuated positions: every URDF joint, mimics evaluated.
  void setPosture(const VecX& q) {
    mj_resetData(mj_.get(), md_.get());
    for (const JointInfo& j : m_.joints()) {
      if (!j.isMovable()) continue;
      md_->qpos[mj_->jnt_qposadr[joint(j.name)]] = j.multiplier * q[j.master] + j.offset;
    }
    mj_forward(mj_.get(), md_.get());
  }
  VecX randomPosture(Rng& rng) const {
    VecX q(29);
    for (Eigen::Index i = 0; i < 29; ++i) q[i] = rng.uniform(m_.lowerLimits()[i], m_.upperLimits()[i]);
    return q;
  }

  const RobotModel m_ = RobotModel::loadDefault();
  std::unique_ptr<mjModel, MjDeleter> mj_;
  std::unique_ptr<mjData, MjDeleter> md_;
};

TEST_F(MujocoUrdf, KeepsEveryLinkAndJointWithTheSameAxesRangesAndMasses) {
  EXPECT_EQ(mj_->nbody, static_cast<int>(m_.links().size()) + 1);  // + MuJoCo's world body
  int movable = 0;
  for (const JointInfo& j : m_.joints()) {
    if (!j.isMovable()) continue;
    ++movable;
    const int id = joint(j.name);
    ASSERT_GE(id, 0) << j.name;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(mj_->jnt_axis[3 * id + c], j.axis[c], 1e-9) << j.name;
    EXPECT_NEAR(mj_->jnt_range[2 * id], j.limits.lower, 1e-9) << j.name;
    EXPECT_NEAR(mj_->jnt_range[2 * id + 1], j.limits.upper, 1e-9) << j.name;
  }
  EXPECT_EQ(mj_->njnt, movable);
  for (const LinkInfo& l : m_.links()) {
    const int b = body(l.name);
    ASSERT_GE(b, 0) << l.name;
    EXPECT_NEAR(mj_->body_mass[b], l.mass, 1e-9) << l.name;
  }
}

TEST_F(MujocoUrdf, BodyPosesAgree) {
  Rng rng(51);
  RobotData d(m_);
  for (int trial = 0; trial < 5; ++trial) {
    const VecX q = randomPosture(rng);
    setPosture(q);
    forwardKinematics(m_, d, q);
    for (std::size_t l = 0; l < m_.links().size(); ++l) {
      const int b = body(m_.links()[l].name);
      const Eigen::Map<const Vec3> p(md_->xpos + 3 * b);
      const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(md_->xmat + 9 * b);
      EXPECT_LT((p - d.link_poses[l].translation()).norm(), 1e-9) << m_.links()[l].name;
      EXPECT_LT((R - d.link_poses[l].linear()).norm(), 1e-9) << m_.links()[l].name;
    }
  }
}

// MuJoCo's bias force at zero velocity is its gravity torque for every URDF joint; contracted
// through the mimic map it must equal our G(Θ). Likewise Tᵀ M_mujoco T = our M(Θ).
TEST_F(MujocoUrdf, GravityAndInertiaAgreeWithMujoco) {
  Rng rng(52);
  RobotData d(m_);
  const int nv = mj_->nv;
  std::vector<mjtNum> Mfull(static_cast<std::size_t>(nv * nv));
  for (int trial = 0; trial < 5; ++trial) {
    const VecX q = randomPosture(rng);
    setPosture(q);
    forwardKinematics(m_, d, q);
    const VecX G = computeGravityTorques(m_, d);
    const MatX M = computeMassMatrix(m_, d);
    mj_fullM(mj_.get(), Mfull.data(), md_->qM);
    VecX Gmj = VecX::Zero(29);
    MatX Mmj = MatX::Zero(29, 29);
    for (const JointInfo& a : m_.joints()) {
      if (!a.isMovable()) continue;
      const int da = mj_->jnt_dofadr[joint(a.name)];
      Gmj[a.master] += a.multiplier * md_->qfrc_bias[da];
      for (const JointInfo& b : m_.joints()) {
        if (!b.isMovable()) continue;
        const int db = mj_->jnt_dofadr[joint(b.name)];
        Mmj(a.master, b.master) += a.multiplier * b.multiplier * Mfull[static_cast<std::size_t>(da * nv + db)];
      }
    }
    EXPECT_LT((G - Gmj).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT((M - Mmj).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST_F(MujocoUrdf, NoContactsAtRest) {
  setPosture(VecX::Zero(29));
  EXPECT_EQ(md_->ncon, 0);
}

}  // namespace
}  // namespace domo::body
