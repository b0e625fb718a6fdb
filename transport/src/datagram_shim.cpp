#include "skein/transport/datagram_shim.hpp"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <queue>
#include <thread>
#include <utility>
#include <vector>

namespace skein::transport {

namespace rtps = eprosima::fastdds::rtps;
using eprosima::fastrtps::rtps::Locator_t;
using eprosima::fastrtps::rtps::octet;
using Clock = std::chrono::steady_clock;

struct DatagramShimDescriptor::Shared {
  std::atomic<std::uint64_t> received{0};
  std::atomic<std::uint64_t> dropped{0};
  std::atomic<std::uint64_t> delayed{0};
};

std::uint32_t locator_key(const Locator_t& remote) {
  std::uint32_t h = 2166136261U;
  auto mix = [&h](std::uint8_t b) {
    h ^= b;
    h *= 16777619U;
  };
  for (const octet b : remote.address) {
    mix(b);
  }
  for (int i = 0; i < 4; ++i) {
    mix(static_cast<std::uint8_t>(remote.port >> (8 * i)));
  }
  return h;
}

namespace {

// Every datagram received goes through draw(): dropped, handed on at once, or held in a queue
// that one thread hands on at its due time. A held datagram of a channel that closes is
// discarded: its receiver goes with the channel.
class DatagramShim : public rtps::ChainingTransport {
 public:
  explicit DatagramShim(const DatagramShimDescriptor& d)
      : rtps::ChainingTransport(d), descriptor_(d), draw_(d.draw), shared_(d.shared) {
    worker_ = std::thread([this] { deliver_loop(); });
  }
  ~DatagramShim() override {
    {
      const std::lock_guard<std::mutex> lock(mtx_);
      stop_ = true;
    }
    cv_.notify_all();
    worker_.join();
  }
  DatagramShim(const DatagramShim&) = delete;
  DatagramShim& operator=(const DatagramShim&) = delete;

  rtps::TransportDescriptorInterface* get_configuration() override { return &descriptor_; }

  bool send(eprosima::fastrtps::rtps::SenderResource* low_sender_resource, const octet* send_buffer,
            uint32_t send_buffer_size,
            eprosima::fastrtps::rtps::LocatorsIterator* destination_locators_begin,
            eprosima::fastrtps::rtps::LocatorsIterator* destination_locators_end,
            const Clock::time_point& timeout) override {
    return low_sender_resource->send(send_buffer, send_buffer_size, destination_locators_begin,
                                     destination_locators_end, timeout);
  }

  void receive(rtps::TransportReceiverInterface* next_receiver, const octet* receive_buffer,
               uint32_t receive_buffer_size, const Locator_t& local_locator,
               const Locator_t& remote_locator) override {
    const std::uint32_t key = locator_key(remote_locator);
    std::optional<double> delay;
    ++shared_->received;
    {
      const std::lock_guard<std::mutex> lock(mtx_);
      if (is_closed(local_locator)) {
        return;
      }
      delay = draw_(key, counts_[key]++);  // the draws' model is not thread-safe
    }
    if (!delay) {
      ++shared_->dropped;
      return;
    }
    if (*delay <= 0.0) {
      // On the channel's own receive thread, as without the shim (Fast DDS's receiver locks).
      next_receiver->OnDataReceived(receive_buffer, receive_buffer_size, local_locator,
                                    remote_locator);
      return;
    }
    ++shared_->delayed;
    {
      const std::lock_guard<std::mutex> lock(mtx_);
      held_.push(Held{Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                         std::chrono::duration<double>(*delay)),
                      seq_++, next_receiver,
                      std::vector<octet>(receive_buffer, receive_buffer + receive_buffer_size),
                      local_locator, remote_locator});
    }
    cv_.notify_all();
  }

  bool CloseInputChannel(const Locator_t& loc) override {
    // Fast DDS closes a channel before its receiver goes (ReceiverResource::disable): what is
    // held for it is skipped when due (deliver_loop checks closed_), and the datagram being
    // handed on, if any, is waited for (not under mtx_: the channel's receive thread may be in
    // receive() meanwhile).
    {
      const std::lock_guard<std::mutex> lock(mtx_);
      closed_.push_back(loc);
    }
    { const std::lock_guard<std::mutex> deliver(deliver_mtx_); }
    return ChainingTransport::CloseInputChannel(loc);
  }

 private:
  struct Held {
    Clock::time_point due;
    std::uint64_t seq = 0;
    rtps::TransportReceiverInterface* next = nullptr;
    std::vector<octet> bytes;
    Locator_t local;
    Locator_t remote;
  };
  struct Later {
    bool operator()(const Held& a, const Held& b) const {
      return a.due != b.due ? a.due > b.due : a.seq > b.seq;
    }
  };

  bool is_closed(const Locator_t& local) const {  // under mtx_
    for (const Locator_t& c : closed_) {
      if (low_level_transport_->DoInputLocatorsMatch(local, c)) {
        return true;
      }
    }
    return false;
  }

  void deliver_loop() {
    std::unique_lock<std::mutex> lock(mtx_);
    while (!stop_) {
      if (held_.empty()) {
        cv_.wait(lock);
        continue;
      }
      // A copy: wait_until reads the time again after waking, and receive() may have pushed
      // meanwhile, moving the queue's storage (ASan: heap-use-after-free in this wait, a fresh
      // clone's DatagramShim.WhatIsHeldForAChannelThatClosesIsNeverHandedOn, 2026-12-25).
      const Clock::time_point due = held_.top().due;
      if (Clock::now() < due) {
        cv_.wait_until(lock, due);
        continue;
      }
      Held h = held_.top();
      held_.pop();
      if (is_closed(h.local)) {
        continue;
      }
      // Taken under mtx_, handed on under deliver_mtx_: CloseInputChannel waits for it.
      const std::lock_guard<std::mutex> deliver(deliver_mtx_);
      lock.unlock();
      h.next->OnDataReceived(h.bytes.data(), static_cast<uint32_t>(h.bytes.size()), h.local,
                             h.remote);
      lock.lock();
    }
  }

  DatagramShimDescriptor descriptor_;
  DatagramDraw draw_;
  std::shared_ptr<DatagramShimDescriptor::Shared> shared_;
  std::mutex mtx_;          // counts_, held_, closed_, stop_, and the draws
  std::mutex deliver_mtx_;  // held while a datagram is handed on
  std::condition_variable cv_;
  std::map<std::uint32_t, std::uint64_t> counts_;
  std::vector<Locator_t> closed_;  // input channels closed: nothing more is handed to them
  std::priority_queue<Held, std::vector<Held>, Later> held_;
  std::uint64_t seq_ = 0;
  bool stop_ = false;
  std::thread worker_;
};

}  // namespace

DatagramShimDescriptor::DatagramShimDescriptor(
    std::shared_ptr<rtps::TransportDescriptorInterface> low_level, DatagramDraw d)
    : rtps::ChainingTransportDescriptor(std::move(low_level)),
      draw(std::move(d)),
      shared(std::make_shared<Shared>()) {}

rtps::TransportInterface* DatagramShimDescriptor::create_transport() const {
  return new DatagramShim(*this);
}

DatagramCounts DatagramShimDescriptor::counts() const {
  return {shared->received.load(), shared->dropped.load(), shared->delayed.load()};
}

}  // namespace skein::transport
