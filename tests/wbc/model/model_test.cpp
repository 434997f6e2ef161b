// Model basics: fixed-capacity names, look-ups, user frames, neutral configuration.
#include "wbc/model.hpp"

#include <gtest/gtest.h>

#include <string>

namespace {

TEST(Name, AssignsWhatFitsAndRejectsTheRest) {
  wbc::Name n;
  const std::string longest(wbc::kMaxNameLength - 1, 'a');
  ASSERT_TRUE(n.assign(longest.c_str()));
  EXPECT_EQ(std::string(n.c_str()), longest);
  EXPECT_TRUE(n.equals(longest.c_str()));
  EXPECT_FALSE(n.equals((longest + "a").c_str()));
  EXPECT_FALSE(n.equals(longest.substr(1).c_str()));

  const std::string too_long(wbc::kMaxNameLength, 'b');
  EXPECT_FALSE(n.assign(too_long.c_str()));
  EXPECT_STREQ(n.c_str(), "");  // left empty, not truncated
  EXPECT_TRUE(n.equals(""));

  ASSERT_TRUE(n.assign("R_HIP_Y"));
  EXPECT_TRUE(n.equals("R_HIP_Y"));
  EXPECT_FALSE(n.equals("R_HIP"));
  EXPECT_FALSE(n.equals("R_HIP_Y_LINK"));
  EXPECT_FALSE(n.equals(""));
  // A shorter assignment does not leave the old tail behind.
  ASSERT_TRUE(n.assign("AB"));
  EXPECT_TRUE(n.equals("AB"));
  EXPECT_EQ(n.text[3], '\0');
}

wbc::Model two_body_model() {
  wbc::Model m;
  wbc::Body base;
  EXPECT_TRUE(base.name.assign("base"));
  EXPECT_TRUE(m.bodies.push_back(base));
  wbc::Body arm;
  EXPECT_TRUE(arm.name.assign("arm_link"));
  arm.parent = 0;
  arm.joint = 0;
  EXPECT_TRUE(m.bodies.push_back(arm));
  m.n_joints = 1;
  EXPECT_TRUE(m.joint_names[0].assign("shoulder"));
  m.joint_body[0] = 1;
  for (int b = 0; b < 2; ++b) {
    wbc::Frame f;
    f.name = m.bodies[b].name;
    f.body = b;
    EXPECT_TRUE(m.frames.push_back(f));
  }
  return m;
}

TEST(Model, LookUpsByName) {
  const wbc::Model m = two_body_model();
  EXPECT_EQ(m.nv(), 7);
  EXPECT_EQ(m.find_joint("shoulder"), 0);
  EXPECT_EQ(m.find_joint("arm_link"), -1);  // a body, not a joint
  EXPECT_EQ(m.find_body("arm_link"), 1);
  EXPECT_EQ(m.find_body("base"), 0);
  EXPECT_EQ(m.find_body("shoulder"), -1);
  EXPECT_EQ(m.find_frame("arm_link"), 1);
  EXPECT_EQ(m.find_frame("nope"), -1);
  EXPECT_EQ(m.find_frame(""), -1);
}

TEST(Model, AddFrameChecksNameBodyAndCapacity) {
  wbc::Model m = two_body_model();
  Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
  x.translation() = Eigen::Vector3d(0.1, 0.2, 0.3);
  const int f = wbc::add_frame(m, "tool", 1, x);
  ASSERT_EQ(f, 2);
  EXPECT_EQ(m.find_frame("tool"), 2);
  EXPECT_EQ(m.frames[f].body, 1);
  EXPECT_TRUE(m.frames[f].body_to_frame.isApprox(x, 0.0));
  EXPECT_EQ(wbc::add_frame(m, "tool", 0, x), -1);      // name taken
  EXPECT_EQ(wbc::add_frame(m, "arm_link", 0, x), -1);  // a link frame's name
  EXPECT_EQ(wbc::add_frame(m, "other", 2, x), -1);     // no body 2
  EXPECT_EQ(wbc::add_frame(m, "other", -1, x), -1);
  EXPECT_EQ(wbc::add_frame(m, std::string(wbc::kMaxNameLength, 'x').c_str(), 0, x), -1);
  EXPECT_EQ(m.frames.size(), 3);
  // Fill up to the capacity, then one more fails.
  for (int i = m.frames.size(); i < wbc::kMaxFrames; ++i) {
    ASSERT_EQ(wbc::add_frame(m, ("f" + std::to_string(i)).c_str(), 0, x), i);
  }
  EXPECT_EQ(wbc::add_frame(m, "one_too_many", 0, x), -1);
  EXPECT_EQ(m.frames.size(), wbc::kMaxFrames);
}

TEST(Model, NeutralConfiguration) {
  const wbc::Model m = two_body_model();
  const wbc::Configuration c = wbc::neutral_configuration(m);
  EXPECT_EQ(c.joint_positions.size(), 1);
  EXPECT_EQ(c.joint_positions[0], 0.0);
  EXPECT_EQ(c.base_position_m, Eigen::Vector3d::Zero());
  EXPECT_EQ(c.base_orientation.coeffs(), Eigen::Quaterniond::Identity().coeffs());
}

}  // namespace
