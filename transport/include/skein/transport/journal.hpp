// An append-only journal of received samples, so that a process killed in the middle of a run
// can be restarted and carry on from what it had (the supervisor's run record).
//
// Each record is framed as [u32 kind][u32 length][length bytes], host byte order. Samples are
// stored in their CDR encoding, written and read by the generated type support itself (the same
// serializer as on the wire); a gap record holds two u64 ticks. Records are buffered and reach
// the kernel at flush(): a process killed by SIGKILL loses at most what it wrote since its last
// flush, and the reader ignores a record cut short at the end of the file (it says so).
#pragma once

#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "skein/msg/AgentState.h"
#include "skein/msg/Event.h"

namespace skein::transport {

// Ticks first..last (inclusive) are missing from the record: nobody logged them.
struct JournalGap {
  std::uint64_t first_tick = 0;
  std::uint64_t last_tick = 0;
};

using JournalRecord = std::variant<msg::AgentState, msg::Event, JournalGap>;

// The journal file cannot be opened or written (a full disk...): the message names the path and
// the cause.
class JournalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class JournalWriter {
 public:
  // Opens path for appending (append) or replaces it; throws JournalError naming the path.
  JournalWriter(const std::string& path, bool append);
  ~JournalWriter();
  JournalWriter(const JournalWriter&) = delete;
  JournalWriter& operator=(const JournalWriter&) = delete;

  void add(const msg::AgentState& m);
  void add(const msg::Event& m);
  void add(const JournalGap& g);
  // Hands the buffered records to the kernel (they then survive the process being killed).
  // Throws JournalError when the write fails (disk full...).
  void flush();
  const std::string& path() const { return path_; }

 private:
  void put(std::uint32_t kind, const void* data, std::uint32_t length);
  std::string path_;
  std::FILE* f_ = nullptr;
};

struct JournalContents {
  std::vector<JournalRecord> records;  // in the order written
  std::size_t truncated_bytes = 0;     // a last record cut short (the writer was killed in it)
};

// Reads a whole journal. Throws std::runtime_error naming the path and the byte offset for a
// file that is not a journal (an unknown kind, an impossible length, undecodable CDR).
JournalContents read_journal(const std::string& path);

}  // namespace skein::transport
