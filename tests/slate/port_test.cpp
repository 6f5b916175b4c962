// Ports, thesis §5.2.1: typed messages between Slate processes by a static naming scheme, here
// over the in-process LocalTransport.
#include "domo/slate/port.hpp"

#include <gtest/gtest.h>

#include <thread>

#include "allocation_counter.hpp"
#include "domo/slate/local_transport.hpp"
#include "domo/slate/module.hpp"
#include "test_modules.hpp"

namespace domo::slate {
namespace {

struct Face {
  double theta = 0, phi = 0, r = 0;
  std::uint32_t id = 0;
};

TEST(Port, MessagesFlowBetweenTwoProcessesInOrder) {
  LocalTransport bus;
  SteppedClock clock;
  Process vision(clock, ProcessParams{"vision"}, &bus);
  Process task(clock, ProcessParams{"task"}, &bus);
  OutPort<Face>& out = vision.outPort<Face>("/vision/faces");
  InPort<Face>& in = task.inPort<Face>("/vision/faces", 8);
  auto& detector = vision.add<test::Open>("PersonDetect");
  std::uint32_t n = 0;
  detector.addThread("detect", 30, [&] {
    out.send(Face{0.1 * n, 0.2, 1.0, n}, vision.nowNs());
    ++n;
  });
  std::vector<std::uint32_t> got;
  std::vector<std::int64_t> stamps;
  auto& user = task.add<test::Open>("PersonSeek");
  user.addThread("read", 20, [&] {
    Face f;
    while (in.receive(f)) {
      got.push_back(f.id);
      stamps.push_back(in.lastStampNs());
    }
  });
  vision.start();
  task.start();
  for (int k = 0; k < 30; ++k) {  // the two processes interleaved on one clock
    vision.runCycle();
    task.runCycle();
    clock.advanceNs(msToNs(10));
  }
  EXPECT_EQ(got, (std::vector<std::uint32_t>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9}));
  EXPECT_EQ(stamps[3], msToNs(90));
  EXPECT_EQ(out.messages(), 10u);
  EXPECT_EQ(in.messages(), 10u);
  EXPECT_EQ(in.dropped(), 0u);
}

TEST(Port, LatestKeepsTheNewestAndAFullQueueDropsAndCounts) {
  LocalTransport bus;
  OutPort<int> out(bus, "/x");
  InPort<int> slow(bus, "/x", 4);
  InPort<int> fast(bus, "/x", 64);
  for (int i = 0; i < 10; ++i) out.send(i, i);
  EXPECT_EQ(out.drops(), 6u);  // the 4-deep queue took 0..3 only
  EXPECT_EQ(slow.dropped(), 6u);
  EXPECT_EQ(fast.dropped(), 0u);
  int v = -1;
  ASSERT_TRUE(slow.latest(v));
  EXPECT_EQ(v, 3);
  ASSERT_TRUE(fast.latest(v));
  EXPECT_EQ(v, 9);
  EXPECT_EQ(fast.lastStampNs(), 9);
  EXPECT_FALSE(fast.receive(v));
}

TEST(Port, SetupErrorsAreClear) {
  LocalTransport bus;
  OutPort<int> out(bus, "/x");
  EXPECT_THROW(OutPort<int>(bus, "/x"), DeclarationError);  // one publisher per topic
  try {
    InPort<double> wrong(bus, "/x");
    ADD_FAILURE();
  } catch (const DeclarationError& e) {
    EXPECT_NE(std::string(e.what()).find("'/x' carries"), std::string::npos) << e.what();
  }
  out.send(1, 0);
  EXPECT_THROW(InPort<int>(bus, "/x"), DeclarationError);  // subscribe before the first message
  EXPECT_THROW(InPort<int>(bus, "/y", 0), DeclarationError);
  SteppedClock clock;
  Process p(clock, {}, &bus);
  p.inPort<int>("/z");
  EXPECT_THROW(p.inPort<int>("/z"), DeclarationError);
  p.outPort<int>("/z");  // one process may publish and subscribe the same topic
}

TEST(Port, SendAndReceiveDoNotAllocate) {
  LocalTransport bus;
  OutPort<Face> out(bus, "/f");
  InPort<Face> in(bus, "/f", 16);
  domo::test::AllocationCounter count;
  Face f;
  for (int i = 0; i < 1000; ++i) {
    out.send(Face{1, 2, 3, static_cast<std::uint32_t>(i)}, i);
    in.receive(f);
  }
  EXPECT_EQ(count.allocations(), 0u);
  EXPECT_EQ(f.id, 999u);
}

TEST(Port, ConcurrentProducerAndConsumerSeeEveryMessageInOrder) {
  LocalTransport bus;
  OutPort<std::uint64_t> out(bus, "/seq");
  InPort<std::uint64_t> in(bus, "/seq", 1024);
  constexpr std::uint64_t kN = 200000;
  std::thread producer([&] {
    std::uint64_t i = 0;
    while (i < kN) {
      if (out.send(i, 0)) {
        ++i;
      } else {
        std::this_thread::yield();
      }
    }
  });
  std::uint64_t expected = 0;
  bool ordered = true;
  while (expected < kN) {
    std::uint64_t v = 0;
    if (in.receive(v)) {
      ordered &= (v == expected);
      ++expected;
    } else {
      std::this_thread::yield();
    }
  }
  producer.join();
  EXPECT_TRUE(ordered);
  EXPECT_EQ(expected, kN);
}

}  // namespace
}  // namespace domo::slate
