#include "domo/attention/gaze_arbiter.hpp"

#include <gtest/gtest.h>

namespace domo::attention {
namespace {

const SesPoint kFace{0.3, 0.1, 1.0}, kHand{-0.2, -0.4, 0.5}, kRandom{0.6, 0.2, 0.5};

TEST(GazeArbiter, HighestPriorityWriterGetsTheGaze) {
  GazeArbiter arb;
  const auto face = arb.addWriter("WatchFace", 2.0);
  const auto hand = arb.addWriter("WatchHand", 1.0);
  const auto look = arb.addWriter("RandomLook", 0.5);
  EXPECT_EQ(arb.arbitrate(0.0).status, Status::no_estimate);  // nobody wrote
  EXPECT_FALSE(arb.holder().has_value());
  arb.write(look, kRandom);
  arb.write(hand, kHand);
  auto x = arb.arbitrate(0.01);
  ASSERT_EQ(x.status, Status::ok);
  EXPECT_EQ(x.value.theta, kHand.theta);
  EXPECT_EQ(arb.holder(), hand);
  arb.write(look, kRandom);
  arb.write(hand, kHand);
  arb.write(face, kFace);
  EXPECT_EQ(arb.arbitrate(0.02).value.theta, kFace.theta);
  EXPECT_EQ(arb.holder(), face);
  EXPECT_EQ(arb.target().stamp, 0.02);
  // Writers must write every cycle to be considered.
  arb.write(look, kRandom);
  EXPECT_EQ(arb.arbitrate(0.03).value.theta, kRandom.theta);
}

TEST(GazeArbiter, IncrementsLastOneCycle) {
  // §5.2.1: a module raises its priority above its fixed value for one cycle; it reverts after.
  GazeArbiter arb;
  const auto face = arb.addWriter("WatchFace", 2.0);
  const auto hand = arb.addWriter("WatchHand", 1.0);
  arb.write(face, kFace);
  arb.write(hand, kHand, 1.5);  // 2.5 > 2.0
  EXPECT_EQ(arb.arbitrate(0.0).value.theta, kHand.theta);
  arb.write(face, kFace);
  arb.write(hand, kHand);  // back to 1.0
  EXPECT_EQ(arb.arbitrate(0.01).value.theta, kFace.theta);
  EXPECT_FALSE(arb.write(hand, kHand, -1.0));
  EXPECT_FALSE(arb.write(hand, SesPoint{NAN, 0, 1}));
  EXPECT_FALSE(arb.write(5, kHand));
}

TEST(GazeArbiter, TiesGoToTheHolderThenToTheFirstRegistered) {
  GazeArbiter arb;
  const auto a = arb.addWriter("A", 1.0);
  const auto b = arb.addWriter("B", 1.0);
  arb.write(b, kHand);
  arb.write(a, kFace);
  EXPECT_EQ(arb.arbitrate(0.0).value.theta, kFace.theta);  // first registered
  arb.write(b, kHand);
  EXPECT_EQ(arb.arbitrate(0.01).value.theta, kHand.theta);  // only B wrote: B holds
  arb.write(a, kFace);
  arb.write(b, kHand);
  EXPECT_EQ(arb.arbitrate(0.02).value.theta, kHand.theta);  // tie: the holder keeps it
}

TEST(GazeArbiter, HysteresisPreventsRapidSwitching) {
  GazeArbiterParams p;
  p.hysteresis = 0.5;
  GazeArbiter arb(p);
  const auto face = arb.addWriter("WatchFace", 1.0);
  const auto hand = arb.addWriter("WatchHand", 2.0);
  arb.write(face, kFace);
  EXPECT_EQ(arb.arbitrate(0.0).value.theta, kFace.theta);
  for (double t = 0.1; t < 0.45; t += 0.1) {
    arb.write(face, kFace);
    arb.write(hand, kHand);
    EXPECT_EQ(arb.arbitrate(t).value.theta, kFace.theta) << t;  // within 0.5 s of the switch
  }
  arb.write(face, kFace);
  arb.write(hand, kHand);
  EXPECT_EQ(arb.arbitrate(0.6).value.theta, kHand.theta);
  arb.write(face, kFace, 5.0);
  arb.write(hand, kHand);
  EXPECT_EQ(arb.arbitrate(0.7).value.theta, kHand.theta);  // hysteresis holds the new holder
  // A holder that stops writing loses the gaze at once.
  arb.write(face, kFace);
  EXPECT_EQ(arb.arbitrate(0.8).value.theta, kFace.theta);
}

TEST(GazeArbiter, RegistrationErrorsNameTheWriter) {
  GazeArbiterParams p;
  p.max_writers = 2;
  GazeArbiter arb(p);
  arb.addWriter("A", 1.0);
  EXPECT_THROW(arb.addWriter("A", 2.0), std::invalid_argument);
  EXPECT_THROW(arb.addWriter("", 2.0), std::invalid_argument);
  EXPECT_THROW(arb.addWriter("N", NAN), std::invalid_argument);
  arb.addWriter("B", 1.0);
  try {
    arb.addWriter("C", 1.0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'C'"), std::string::npos);
  }
  EXPECT_EQ(arb.writerName(1), "B");
  EXPECT_THROW(arb.writerName(2), std::out_of_range);
  p.hysteresis = -1;
  EXPECT_THROW(GazeArbiter{p}, std::invalid_argument);
}

}  // namespace
}  // namespace domo::attention
