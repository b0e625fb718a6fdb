// The listener → application hand-over, without DDS.
#include "skein/transport/mailbox.hpp"

#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include "skein/transport/topic_names.hpp"

namespace skein::transport {
namespace {

using namespace std::chrono_literals;

TEST(Mailbox, GivenSamplesWhenTakenThenOldestFirstAndTimeoutWhenEmpty) {
  Mailbox<int> box(8);
  box.push({1, "w", 0, {}});
  box.push({2, "w", 0, {}});
  EXPECT_EQ(box.take(0ms)->msg, 1);
  EXPECT_EQ(box.take(0ms)->msg, 2);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(box.take(20ms).has_value());
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 20ms);
}

TEST(Mailbox, GivenFullMailboxWhenPushedThenOldestDroppedAndCounted) {
  Mailbox<int> box(2);
  for (int i = 0; i < 5; ++i) {
    box.push({i, "", 0, {}});
  }
  std::vector<int> out;
  EXPECT_EQ(box.drain(out), 2U);
  EXPECT_EQ(out, (std::vector<int>{3, 4}));
  EXPECT_EQ(box.overflow(), 3U);
  EXPECT_EQ(box.received(), 5U);
}

TEST(Mailbox, GivenAnotherThreadWhenItPushesThenWaitForAndWakeSignalSeeIt) {
  auto wake = std::make_shared<WakeSignal>();
  Mailbox<int> box(16, wake);
  const std::uint64_t seen = wake->generation();
  std::thread producer([&] {
    for (int i = 0; i < 3; ++i) {
      box.push({i, "", 0, {}});
    }
    box.push_event({ReaderEventKind::kWriterMatched, std::nullopt, "g", true, 1, "", {}});
  });
  EXPECT_TRUE(box.wait_for(
      [](const MailboxView<int>& v) { return v.samples.size() == 3 && v.matched_writers == 1; },
      5s));
  producer.join();
  EXPECT_TRUE(wake->wait_for_change(seen, 1s));
  EXPECT_EQ(wake->generation(), seen + 4);
  std::vector<ReaderEvent> events;
  EXPECT_EQ(box.drain_events(events), 1U);
  EXPECT_EQ(events[0].kind, ReaderEventKind::kWriterMatched);
  EXPECT_FALSE(box.wait_for([](const MailboxView<int>& v) { return v.samples.size() > 3; }, 10ms));
}

TEST(Mailbox, GivenMatchEventsThenTheMatchedWritersAreKnownWhetherDrainedOrNot) {
  Mailbox<int> box(16);
  box.push_event({ReaderEventKind::kWriterMatched, std::nullopt, "b", true, 1, "", {}});
  box.push_event({ReaderEventKind::kWriterMatched, std::nullopt, "a", true, 2, "", {}});
  box.push_event({ReaderEventKind::kWriterLost, std::nullopt, "a", false, 1, "", {}});
  EXPECT_EQ(box.matched_writer_guids(), (std::vector<std::string>{"a", "b"}));
  std::vector<ReaderEvent> events;
  box.drain_events(events);
  box.push_event({ReaderEventKind::kWriterUnmatched, std::nullopt, "b", false, 1, "", {}});
  EXPECT_EQ(box.matched_writer_guids(), (std::vector<std::string>{"a"}));
  EXPECT_EQ(box.matched_writers(), 1);
}

TEST(Mailbox, GivenSamplesWhenLookedAtThenTheyStayForTheNextTake) {
  Mailbox<int> box(8);
  box.push({7, "w", 0, {}});
  box.push({8, "w", 0, {}});
  int sum = 0;
  box.look([&](const MailboxView<int>& v) {
    for (const Sample<int>& s : v.samples) {
      sum += s.msg;
    }
  });
  EXPECT_EQ(sum, 15);
  EXPECT_EQ(box.size(), 2U);
  EXPECT_EQ(box.take(0ms)->msg, 7);
}

TEST(WakeSignal, GivenAWaiterNeedingThreeSamplesThenTwoDoNotWakeItAndAnEventDoes) {
  auto wake = std::make_shared<WakeSignal>();
  Mailbox<int> box(16, wake);
  const std::uint64_t seen = wake->generation();
  box.push({1, "", 0, {}});
  box.push({2, "", 0, {}});
  EXPECT_FALSE(wake->wait_for_change(seen, 1ms, 3));  // two of three: times out
  EXPECT_TRUE(wake->wait_for_change(seen, 1s, 2));
  box.push({3, "", 0, {}});
  EXPECT_TRUE(wake->wait_for_change(seen, 1s, 3));
  // A status event (a lost writer) wakes a waiter however many samples it still needs.
  const std::uint64_t later = wake->generation();
  box.push_event({ReaderEventKind::kWriterLost, std::nullopt, "g", false, 0, "", {}});
  EXPECT_TRUE(wake->wait_for_change(later, 1s, 100));
  // And a sample after the event counts again towards the threshold.
  const std::uint64_t last = wake->generation();
  box.push({4, "", 0, {}});
  EXPECT_FALSE(wake->wait_for_change(last, 1ms, 2));
}

TEST(WakeSignal, GivenAnotherThreadWhenItPushesTheNeededSamplesThenTheWaiterWakes) {
  auto wake = std::make_shared<WakeSignal>();
  Mailbox<int> box(16, wake);
  const std::uint64_t seen = wake->generation();
  std::thread producer([&] {
    for (int i = 0; i < 5; ++i) {
      box.push({i, "", 0, {}});
    }
  });
  EXPECT_TRUE(wake->wait_for_change(seen, 10s, 5));
  producer.join();
  EXPECT_EQ(wake->generation(), seen + 5);
}

TEST(TopicNames, GivenEveryTopicThenNamesAndProfilesAreDistinctAndScoped) {
  for (std::size_t i = 0; i < kTopicCount; ++i) {
    const auto id = static_cast<TopicId>(i);
    EXPECT_EQ(topic_name(id).substr(0, 6), "skein/");
    EXPECT_NE(writer_profile(id), reader_profile(id));
    for (std::size_t j = 0; j < i; ++j) {
      EXPECT_NE(topic_name(id), topic_name(static_cast<TopicId>(j)));
    }
  }
  EXPECT_EQ(topic_name(TopicId::kAgentState), "skein/agent_state");
  EXPECT_EQ(topic_name(TopicId::kEvent), "skein/event");
  EXPECT_EQ(short_name(TopicId::kGroupDecision), "group_decision");
  EXPECT_EQ(std::string(to_string(ReaderEventKind::kWriterLost)), "writer_lost");
}

}  // namespace
}  // namespace skein::transport
