// WriterLeases: who of a reader's writers is alive, from their samples alone (no DDS).
#include "skein/transport/writer_leases.hpp"

#include <chrono>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace skein::transport {
namespace {

using namespace std::chrono_literals;
using Time = WriterLeases::Time;

const Time t0 = Time{} + 1000s;

TEST(WriterLeases, GivenAFirstSampleThenTheWriterIsAliveOnceAndExpiresALeaseAfterItsLastSample) {
  WriterLeases l(500ms);
  EXPECT_FALSE(l.next_expiry().has_value());  // nobody to watch
  EXPECT_TRUE(l.heard("w1", t0));             // alive at its first sample
  EXPECT_FALSE(l.heard("w1", t0 + 100ms));    // and only then
  EXPECT_EQ(l.alive(), 1);
  ASSERT_TRUE(l.next_expiry().has_value());
  EXPECT_EQ(*l.next_expiry(), t0 + 600ms);  // a lease after its last sample
  EXPECT_TRUE(l.expire(t0 + 599ms).empty());
  EXPECT_EQ(l.expire(t0 + 600ms), std::vector<std::string>{"w1"});
  EXPECT_TRUE(l.expire(t0 + 2s).empty());  // each loss once
  EXPECT_EQ(l.alive(), 0);
  EXPECT_EQ(l.lost(), 1);
  EXPECT_FALSE(l.next_expiry().has_value());
  EXPECT_TRUE(l.heard("w1", t0 + 3s));  // back with its next sample
  EXPECT_EQ(l.alive(), 1);
  EXPECT_EQ(l.lost(), 0);
}

TEST(WriterLeases, GivenSeveralWritersThenTheFirstToExpireSetsTheWakeUpAndLossesComeOldestFirst) {
  WriterLeases l(1s);
  l.heard("b", t0 + 200ms);
  l.heard("a", t0 + 300ms);
  l.heard("c", t0);
  EXPECT_EQ(*l.next_expiry(), t0 + 1s);  // c's
  l.heard("c", t0 + 900ms);
  EXPECT_EQ(*l.next_expiry(), t0 + 1200ms);  // b's now
  EXPECT_EQ(l.expire(t0 + 1300ms), (std::vector<std::string>{"b", "a"}));
  EXPECT_EQ(l.alive(), 1);
  EXPECT_EQ(*l.next_expiry(), t0 + 1900ms);
}

TEST(WriterLeases, GivenASampleDeliveredLateByAnotherThreadThenTheLeaseRunsFromTheNewestSample) {
  WriterLeases l(500ms);
  l.heard("w", t0 + 400ms);
  l.heard("w", t0 + 100ms);  // stamped earlier, handed over later
  EXPECT_EQ(*l.next_expiry(), t0 + 900ms);
}

TEST(WriterLeases, GivenALeaseThatIsNotPositiveThenItIsRefused) {
  EXPECT_THROW(WriterLeases(0ms), std::invalid_argument);
  EXPECT_THROW(WriterLeases(-1ms), std::invalid_argument);
}

}  // namespace
}  // namespace skein::transport
