// The DDS-level link (transport/datagram_shim.hpp) without a network: datagrams handed to the
// shim's receive() are dropped, handed on at once or held for their delay, as its draws say,
// and what is held for a channel that closes is never handed on.
#include "skein/transport/datagram_shim.hpp"

#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <vector>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <gtest/gtest.h>

namespace skein::transport {
namespace {

namespace rtps = eprosima::fastdds::rtps;
using eprosima::fastrtps::rtps::Locator_t;
using eprosima::fastrtps::rtps::octet;

// Records the first byte of every datagram handed to it.
struct Recorder : rtps::TransportReceiverInterface {
  void OnDataReceived(const octet* data, const uint32_t size, const Locator_t& /*local*/,
                      const Locator_t& /*remote*/) override {
    const std::lock_guard<std::mutex> lock(mtx);
    got.push_back(size > 0 ? data[0] : 0xFF);
    cv.notify_all();
  }
  bool wait_for(std::size_t n) {
    std::unique_lock<std::mutex> lock(mtx);
    return cv.wait_for(lock, std::chrono::seconds(10), [&] { return got.size() >= n; });
  }
  std::vector<octet> snapshot() {
    const std::lock_guard<std::mutex> lock(mtx);
    return got;
  }
  std::mutex mtx;
  std::condition_variable cv;
  std::vector<octet> got;
};

Locator_t locator(std::uint32_t port, octet last) {
  Locator_t l;
  l.kind = LOCATOR_KIND_UDPv4;
  l.port = port;
  l.address[15] = last;
  return l;
}

TEST(DatagramShim, DropsHandsOnAtOnceOrHoldsAsItsDrawsSay) {
  std::vector<std::pair<std::uint32_t, std::uint64_t>> asked;
  DatagramShimDescriptor d(
      std::make_shared<rtps::UDPv4TransportDescriptor>(),
      [&asked](std::uint32_t sender, std::uint64_t n) -> std::optional<double> {
        asked.emplace_back(sender, n);
        if (n % 3 == 0) {
          return std::nullopt;
        }
        return n % 3 == 1 ? 0.0 : 0.03;
      });
  Recorder next;
  const Locator_t local = locator(7411, 1);
  const Locator_t remote_a = locator(7413, 2);
  const Locator_t remote_b = locator(7415, 2);
  {
    std::unique_ptr<rtps::TransportInterface> t(d.create_transport());
    auto* shim = dynamic_cast<rtps::ChainingTransport*>(t.get());
    ASSERT_NE(shim, nullptr);
    for (octet i = 0; i < 6; ++i) {
      shim->receive(&next, &i, 1, local, remote_a);
    }
    // Datagrams 1 and 4 at once (0 and 3 are lost); 2 and 5 after their 30 ms.
    EXPECT_EQ(next.snapshot(), (std::vector<octet>{1, 4}));
    ASSERT_TRUE(next.wait_for(4));
    EXPECT_EQ(next.snapshot(), (std::vector<octet>{1, 4, 2, 5}));
    // Another sender has a count of its own: its first datagram is n = 0.
    const octet b = 9;
    shim->receive(&next, &b, 1, local, remote_b);
    ASSERT_EQ(asked.size(), 7U);
    EXPECT_EQ(asked[6].second, 0U);
    EXPECT_NE(asked[6].first, asked[0].first);
    EXPECT_EQ(asked[0].first, locator_key(remote_a));
  }
  const DatagramCounts c = d.counts();
  EXPECT_EQ(c.received, 7U);
  EXPECT_EQ(c.dropped, 3U);
  EXPECT_EQ(c.delayed, 2U);
}

TEST(DatagramShim, WhatIsHeldForAChannelThatClosesIsNeverHandedOn) {
  const Locator_t closing = locator(7411, 1);
  const Locator_t open = locator(7421, 1);
  const Locator_t remote = locator(7413, 2);
  const Locator_t late_remote = locator(7415, 2);
  // 20 ms for what comes from `remote`, 200 ms from `late_remote`.
  DatagramShimDescriptor d(std::make_shared<rtps::UDPv4TransportDescriptor>(),
                           [key = locator_key(late_remote)](std::uint32_t sender, std::uint64_t)
                               -> std::optional<double> { return sender == key ? 0.2 : 0.02; });
  Recorder next;
  {
    std::unique_ptr<rtps::TransportInterface> t(d.create_transport());
    auto* shim = dynamic_cast<rtps::ChainingTransport*>(t.get());
    ASSERT_NE(shim, nullptr);
    const octet held = 7;
    shim->receive(&next, &held, 1, closing, remote);  // held for 20 ms
    shim->CloseInputChannel(closing);
    const octet after = 8;
    shim->receive(&next, &after, 1, closing, remote);  // the channel is closed: dropped
    const octet other = 5;
    shim->receive(&next, &other, 1, open, late_remote);  // 200 ms, on a channel still open
    ASSERT_TRUE(next.wait_for(1));
  }
  // The worker handed on the 200 ms one, well after the 20 ms ones were due: those of the
  // closed channel never came.
  EXPECT_EQ(next.snapshot(), (std::vector<octet>{5}));
  EXPECT_EQ(d.counts().received, 3U);
}

}  // namespace
}  // namespace skein::transport
