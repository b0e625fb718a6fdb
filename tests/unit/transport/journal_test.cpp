#include "skein/transport/journal.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

namespace skein::transport {
namespace {

std::string journal_path(const std::string& name) {
  const auto p = std::filesystem::temp_directory_path() /
                 ("skein_journal_" + std::to_string(getpid()) + "_" + name);
  std::filesystem::remove(p);
  return p.string();
}

msg::AgentState state(std::uint32_t id, std::uint64_t tick) {
  msg::AgentState m;
  m.agent_id(id);
  m.tick(tick);
  m.t_s(0.01 * static_cast<double>(tick));
  m.scenario_hash(0xabcU);
  m.state_age_us({1, 2, 3});
  return m;
}

TEST(Journal, KeepsSamplesAndGapsInOrderAcrossAppends) {
  const std::string path = journal_path("order");
  {
    JournalWriter w(path, false);
    w.add(state(1, 0));
    msg::Event e;
    e.type("agent_lost");
    e.agent_id(4);
    e.tick(7);
    w.add(e);
    w.flush();
  }
  {
    JournalWriter w(path, true);  // a restarted process carries on in the same file
    w.add(JournalGap{8, 120});
    w.add(state(2, 121));
    w.flush();
  }
  const JournalContents c = read_journal(path);
  ASSERT_EQ(c.records.size(), 4U);
  EXPECT_EQ(c.truncated_bytes, 0U);
  EXPECT_EQ(std::get<msg::AgentState>(c.records[0]), state(1, 0));
  EXPECT_EQ(std::get<msg::Event>(c.records[1]).type().to_string(), "agent_lost");
  EXPECT_EQ(std::get<JournalGap>(c.records[2]).first_tick, 8U);
  EXPECT_EQ(std::get<JournalGap>(c.records[2]).last_tick, 120U);
  EXPECT_EQ(std::get<msg::AgentState>(c.records[3]), state(2, 121));
  std::filesystem::remove(path);
}

// What SIGKILL in the middle of a write leaves: the last record cut short. The rest is read.
TEST(Journal, ALastRecordCutShortIsIgnoredAndCounted) {
  const std::string path = journal_path("cut");
  {
    JournalWriter w(path, false);
    w.add(state(1, 0));
    w.add(state(1, 1));
    w.flush();
  }
  const auto size = std::filesystem::file_size(path);
  std::filesystem::resize_file(path, size - 5);
  const JournalContents c = read_journal(path);
  ASSERT_EQ(c.records.size(), 1U);
  EXPECT_GT(c.truncated_bytes, 0U);
  EXPECT_EQ(std::get<msg::AgentState>(c.records[0]).tick(), 0U);
  std::filesystem::remove(path);
}

TEST(Journal, AFileThatIsNotAJournalIsRefusedWithItsOffset) {
  const std::string path = journal_path("bad");
  {
    JournalWriter w(path, false);
    w.add(state(1, 0));
    w.flush();
  }
  const auto good = std::filesystem::file_size(path);
  {
    std::ofstream f(path, std::ios::binary | std::ios::app);
    const std::uint32_t head[2] = {99, 4};
    f.write(reinterpret_cast<const char*>(head), sizeof head);
    f.write("abcd", 4);
  }
  try {
    read_journal(path);
    FAIL() << "accepted an unknown record kind";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("at byte " + std::to_string(good)), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(read_journal(journal_path("none")), std::runtime_error);
  EXPECT_THROW(JournalWriter(std::filesystem::temp_directory_path() / "no/such/dir/j", false),
               std::runtime_error);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace skein::transport
