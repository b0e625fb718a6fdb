#include "skein/transport/journal.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>

#include "skein/transport/topic_traits.hpp"

namespace skein::transport {
namespace {

enum Kind : std::uint32_t { kAgentState = 1, kEvent = 2, kGap = 3 };
constexpr std::uint32_t kMaxRecord = 1U << 20;  // far above any sample of ours

template <class Msg>
eprosima::fastrtps::rtps::SerializedPayload_t encode(const Msg& m) {
  typename TopicTraits<Msg>::PubSubType type;
  Msg copy = m;  // the type support takes a non-const pointer
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&copy)());
  if (!type.serialize(&copy, &payload)) {
    throw std::runtime_error("journal: cannot encode a sample");
  }
  return payload;
}

// The sample a record holds; throws naming where it is when it does not decode.
template <class Msg>
Msg decode(const std::string& bytes, const std::string& where) {
  typename TopicTraits<Msg>::PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  if (!bytes.empty()) std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<std::uint32_t>(bytes.size());
  Msg out;
  // The generated deserialize() turns a record cut short into false, but lets Fast CDR's other
  // exceptions through (a boolean byte other than 0 or 1 throws BadParamException): both are
  // "does not decode", reported as the runtime_error read_journal promises.
  bool decoded = false;
  try {
    decoded = type.deserialize(&payload, &out);
  } catch (const eprosima::fastcdr::exception::Exception& e) {
    throw std::runtime_error(where + ": a sample that does not decode (" + e.what() + ")");
  }
  if (!decoded) {
    throw std::runtime_error(where + ": a sample that does not decode");
  }
  return out;
}

}  // namespace

JournalWriter::JournalWriter(const std::string& path, bool append) : path_(path) {
  f_ = std::fopen(path.c_str(), append ? "ab" : "wb");
  if (f_ == nullptr) {
    throw JournalError("cannot open journal " + path + ": " + std::strerror(errno));
  }
}

JournalWriter::~JournalWriter() {
  if (f_ != nullptr) {
    std::fclose(f_);
  }
}

void JournalWriter::put(std::uint32_t kind, const void* data, std::uint32_t length) {
  const std::uint32_t head[2] = {kind, length};
  if (std::fwrite(head, sizeof head, 1, f_) != 1 ||
      (length > 0 && std::fwrite(data, length, 1, f_) != 1)) {
    throw JournalError("cannot write journal " + path_ + ": " + std::strerror(errno));
  }
}

void JournalWriter::add(const msg::AgentState& m) {
  const auto p = encode(m);
  put(kAgentState, p.data, p.length);
}

void JournalWriter::add(const msg::Event& m) {
  const auto p = encode(m);
  put(kEvent, p.data, p.length);
}

void JournalWriter::add(const JournalGap& g) {
  const std::uint64_t ticks[2] = {g.first_tick, g.last_tick};
  put(kGap, ticks, sizeof ticks);
}

void JournalWriter::flush() {
  if (std::fflush(f_) != 0) {
    throw JournalError("cannot write journal " + path_ + ": " + std::strerror(errno));
  }
}

JournalContents read_journal(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    throw std::runtime_error("cannot read journal " + path);
  }
  const std::string all((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  JournalContents out;
  std::size_t at = 0;
  while (at < all.size()) {
    std::uint32_t head[2];
    if (all.size() - at < sizeof head) {
      out.truncated_bytes = all.size() - at;
      break;
    }
    std::memcpy(head, all.data() + at, sizeof head);
    const std::string where = path + " at byte " + std::to_string(at);
    if (head[1] > kMaxRecord) {
      throw std::runtime_error(where + ": not a journal record (length " + std::to_string(head[1]) +
                               ")");
    }
    if (all.size() - at - sizeof head < head[1]) {
      out.truncated_bytes = all.size() - at;
      break;
    }
    const std::string body = all.substr(at + sizeof head, head[1]);
    if (head[0] == kAgentState) {
      out.records.emplace_back(decode<msg::AgentState>(body, where));
    } else if (head[0] == kEvent) {
      out.records.emplace_back(decode<msg::Event>(body, where));
    } else if (head[0] == kGap && body.size() == 2 * sizeof(std::uint64_t)) {
      JournalGap g;
      std::memcpy(&g.first_tick, body.data(), sizeof g.first_tick);
      std::memcpy(&g.last_tick, body.data() + sizeof g.first_tick, sizeof g.last_tick);
      out.records.emplace_back(g);
    } else {
      throw std::runtime_error(where + ": not a journal record (kind " + std::to_string(head[0]) +
                               ")");
    }
    at += sizeof head + head[1];
  }
  return out;
}

}  // namespace skein::transport
