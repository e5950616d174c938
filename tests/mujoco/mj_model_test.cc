// SPDX-License-Identifier: MIT
#include "suites/mujoco/mj_model.h"

#include <gtest/gtest.h>

#include <fstream>

#include "suites/core/error.h"

namespace osil::mujoco {
namespace {

TEST(MjModel, ReacherHasTheDocumentedSizes) {
  const ModelPtr m = bundled_model("reacher");
  EXPECT_EQ(m->nq, 4);
  EXPECT_EQ(m->nv, 4);
  EXPECT_EQ(m->nu, 2);
  EXPECT_DOUBLE_EQ(m->opt.timestep, 0.01);
  EXPECT_EQ(m->opt.integrator, mjINT_RK4);
  // The target's slide positions are its world x, y: moving qpos moves the body by the same amount.
  auto d = make_data(*m);
  d->qpos[2] = 0.15;
  d->qpos[3] = -0.05;
  mj_forward(m.get(), d.get());
  const int target = mj_name2id(m.get(), mjOBJ_BODY, "target");
  EXPECT_NEAR(d->xpos[3 * target], 0.15, 1e-12);
  EXPECT_NEAR(d->xpos[3 * target + 1], -0.05, 1e-12);
  // Fingertip at rest: two 0.1 m links plus 0.01 m along x.
  const int tip = mj_name2id(m.get(), mjOBJ_BODY, "fingertip");
  EXPECT_NEAR(d->xpos[3 * tip], 0.21, 1e-12);
  EXPECT_EQ(bundled_model("reacher").get(), m.get());  // one model per task, shared
}

TEST(MjModel, PusherHasTheDocumentedSizes) {
  const ModelPtr m = bundled_model("pusher");
  EXPECT_EQ(m->nq, 11);
  EXPECT_EQ(m->nv, 11);
  EXPECT_EQ(m->nu, 7);
  EXPECT_DOUBLE_EQ(m->opt.gravity[2], 0.0);
  EXPECT_EQ(m->opt.integrator, mjINT_EULER);
  // Gymnasium's slide order: the object's y slide comes before its x slide.
  EXPECT_EQ(m->jnt_qposadr[mj_name2id(m.get(), mjOBJ_JOINT, "obj_slidey")], 7);
  EXPECT_EQ(m->jnt_qposadr[mj_name2id(m.get(), mjOBJ_JOINT, "obj_slidex")], 8);
  for (int i = 0; i < m->nu; ++i) {
    EXPECT_DOUBLE_EQ(m->actuator_ctrlrange[2 * i], -2.0);
    EXPECT_DOUBLE_EQ(m->actuator_ctrlrange[2 * i + 1], 2.0);
  }
}

TEST(MjModel, BadModelFilesGiveClearErrors) {
  try {
    load_model_file("/nonexistent/model.xml");
    FAIL() << "a missing model loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/model.xml"), std::string::npos);
  }
  const std::string bad = ::testing::TempDir() + "/osil_bad_model.xml";
  std::ofstream(bad) << "<mujoco><worldbody><body><geom type='nosuchshape'/></body></worldbody></mujoco>";
  try {
    load_model_file(bad);
    FAIL() << "a malformed model loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot be loaded"), std::string::npos) << e.what();
  }
  EXPECT_THROW(bundled_model("nosuchtask"), InputError);
  try {
    object_id(*bundled_model("reacher"), mjOBJ_BODY, "elbow");
    FAIL() << "a missing body was found";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'osil-reacher' has no body named 'elbow'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace osil::mujoco
