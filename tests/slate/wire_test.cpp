// Wire semantics, thesis §5.2.1: "Data written to a wire is not available for read until the next
// scheduler cycle".
#include "domo/slate/module.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "domo/core/types.hpp"

#include "test_modules.hpp"

namespace domo::slate {
namespace {

using test::Open;

// The writer thread writes the cycle index; the reader records what it sees. Both orders of
// declaration (reader before / after the writer in the same cycle) must see the previous cycle.
void checkReadAfterNextCycle(bool reader_first) {
  SteppedClock clock;
  Process p(clock);
  Wire<long>& w = p.wire<long>("count", -1L);
  std::vector<long> seen;
  Open* reader = nullptr;
  Open* writer = nullptr;
  auto declareReader = [&] {
    reader = &p.add<Open>("Reader");
    Reader<long> r = reader->reads(w);
    reader->addThread("read", 10, [&seen, r] { seen.push_back(*r); });
  };
  auto declareWriter = [&] {
    writer = &p.add<Open>("Writer");
    Writer<long> out = writer->writes(w);
    writer->addThread("write", 10, [&p, out]() mutable { out.write(static_cast<long>(p.cycle().index)); });
  };
  if (reader_first) {
    declareReader();
    declareWriter();
  } else {
    declareWriter();
    declareReader();
  }
  p.runCycles(5);
  ASSERT_EQ(seen.size(), 5u);
  EXPECT_EQ(seen[0], -1);  // the initial value in cycle 0
  for (long k = 1; k < 5; ++k) EXPECT_EQ(seen[static_cast<std::size_t>(k)], k - 1) << "cycle " << k;
  EXPECT_EQ(w.value(), 4);
  EXPECT_EQ(w.writtenCycle(), 4);
  EXPECT_EQ(w.publishedWriter(), writer->id());
}

TEST(Wire, WrittenValueIsReadableFromTheNextCycleReaderFirst) { checkReadAfterNextCycle(true); }
TEST(Wire, WrittenValueIsReadableFromTheNextCycleReaderLast) { checkReadAfterNextCycle(false); }

TEST(Wire, KeepsItsValueBetweenWritesAndStampsTheWriteCycle) {
  SteppedClock clock;
  Process p(clock);
  Wire<double>& w = p.wire<double>("x", 0.5);
  auto& m = p.add<Open>("W");
  Writer<double> out = m.writes(w);
  int n = 0;
  m.addThread("slow", 50, [&n, out]() mutable { out.write(++n * 1.0); });
  p.runCycles(1);
  EXPECT_EQ(w.value(), 1.0);
  EXPECT_EQ(w.writtenCycle(), 0);
  p.runCycles(5);  // cycles 1..5: the thread runs again only in cycle 5
  EXPECT_EQ(w.value(), 2.0);
  EXPECT_EQ(w.writtenCycle(), 5);
  p.runCycles(4);
  EXPECT_EQ(w.value(), 2.0);
  EXPECT_EQ(w.writtenCycle(), 5);
}

TEST(Wire, LastWriteInACycleWins) {
  SteppedClock clock;
  Process p(clock);
  Wire<int>& w = p.wire<int>("x");
  auto& m = p.add<Open>("W");
  Writer<int> out = m.writes(w);
  m.addThread("a", 10, [out]() mutable { out.write(1); });
  m.addThread("b", 10, [out]() mutable { out.write(2); });
  p.runCycles(1);
  EXPECT_EQ(w.value(), 2);
}

TEST(Wire, ArbitratedWirePublishesOnlyTheOwnersValue) {
  SteppedClock clock;
  Process p(clock);
  Arbitrator& a = p.arbitrator("Arb");
  Wire<int>& w = p.wire<int>("x", a, 0);
  auto& hi = p.add<Open>("High");
  auto& lo = p.add<Open>("Low");
  hi.competes(a, 2.0);
  lo.competes(a, 1.0);
  Writer<int> hw = hi.writes(w);
  Writer<int> lw = lo.writes(w);
  bool high_writes = true;
  lo.addThread("t", 10, [lw]() mutable { lw.write(10); });
  hi.addThread("t", 10, [&high_writes, hw]() mutable {
    if (high_writes) hw.write(20);
  });
  p.runCycles(1);
  EXPECT_EQ(a.owner(), hi.id());
  EXPECT_EQ(w.value(), 20);
  EXPECT_TRUE(hw.owns());
  EXPECT_FALSE(lw.owns());
  p.runCycles(3);
  EXPECT_EQ(w.value(), 20);
  EXPECT_EQ(w.publishedWriter(), hi.id());
  // High stops writing but still requests: the wire keeps High's last value, Low's writes are not
  // published.
  high_writes = false;
  p.runCycles(3);
  EXPECT_EQ(w.value(), 20);
  EXPECT_EQ(w.writtenCycle(), 3);
  // High releases: Low is granted the wire and its value of this cycle is published in the same
  // commit.
  hi.release(a);
  p.runCycles(1);
  EXPECT_EQ(a.owner(), lo.id());
  EXPECT_EQ(w.value(), 10);
  EXPECT_EQ(w.publishedWriter(), lo.id());
}

TEST(Wire, ANewOwnersStaleValueIsNotPublished) {
  // Low wrote 10 in cycle 0 (while High owned the wire) and then stopped writing. When High
  // releases, Low is granted the wire, but its old value is not published: the wire keeps High's
  // value until Low writes again (cycle 5: 11).
  SteppedClock clock;
  Process p(clock);
  Arbitrator& a = p.arbitrator("Arb");
  Wire<int>& w = p.wire<int>("x", a, 0);
  auto& hi = p.add<Open>("High");
  auto& lo = p.add<Open>("Low");
  hi.competes(a, 2.0);
  lo.competes(a, 1.0);
  Writer<int> hw = hi.writes(w);
  Writer<int> lw = lo.writes(w);
  hi.addThread("t", 10, [&p, hw]() mutable {
    if (p.cycle().index < 2) hw.write(20);
  });
  lo.addThread("t", 10, [&p, lw]() mutable {
    if (p.cycle().index == 0) lw.write(10);
    if (p.cycle().index == 5) lw.write(11);
  });
  p.runCycles(3);
  EXPECT_EQ(w.value(), 20);
  hi.release(a);
  p.runCycles(1);  // cycle 3
  EXPECT_EQ(a.owner(), lo.id());
  EXPECT_EQ(w.value(), 20);
  EXPECT_EQ(w.publishedWriter(), hi.id());
  p.runCycles(2);  // cycles 4, 5
  EXPECT_EQ(w.value(), 11);
  EXPECT_EQ(w.publishedWriter(), lo.id());
}

TEST(Wire, WorksWithFixedSizeEigenAndStructTypes) {
  struct Pose {
    double x = 0, y = 0;
    int tag = 0;
  };
  SteppedClock clock;
  Process p(clock);
  Wire<Vec3>& v = p.wire<Vec3>("v", Vec3::Zero());
  Wire<Pose>& s = p.wire<Pose>("s");
  auto& m = p.add<Open>("W");
  Writer<Vec3> vw = m.writes(v);
  Writer<Pose> sw = m.writes(s);
  m.addThread("t", 10, [vw, sw]() mutable {
    vw.write(Vec3(1, 2, 3));
    sw.write(Pose{4, 5, 6});
  });
  p.runCycles(1);
  EXPECT_EQ(v.value(), Vec3(1, 2, 3));
  EXPECT_EQ(s.value().tag, 6);
  EXPECT_EQ(s.value().y, 5);
}

}  // namespace
}  // namespace domo::slate
