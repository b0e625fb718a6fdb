// Every input under tests/fuzz_regressions/<target>/ (what fuzzing once found) and the seed
// corpus fuzz/corpus/<target>/, fed through the same function as the libFuzzer target, each in a
// child process: the test fails when one crashes (a signal: abort, a sanitizer, a segfault) or
// returns anything but 0.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "skein/fuzz/targets.hpp"

namespace skein::fuzz {
namespace {

namespace fs = std::filesystem;

// What one input did to its target.
struct Outcome {
  bool returned = false;  // exited through the return of the function, not a signal
  int code = 0;           // its return value (low 8 bits), when returned
  int signal = 0;         // the signal that ended the child otherwise
};

Outcome run_isolated(TargetFunction one, const std::string& bytes) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int r = one(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    std::_Exit(r & 0xff);
  }
  Outcome o;
  if (pid < 0) return o;
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
  }
  if (WIFEXITED(status)) {
    o.returned = true;
    o.code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    o.signal = WTERMSIG(status);
  }
  return o;
}

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<fs::path> inputs_in(const fs::path& dir) {
  std::vector<fs::path> out;
  if (!fs::is_directory(dir)) return out;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().filename().string().front() != '.') {
      out.push_back(e.path());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Replays every input of dir through one; a failure names the input. Returns how many ran.
std::size_t replay(TargetFunction one, const fs::path& dir) {
  std::size_t n = 0;
  for (const fs::path& input : inputs_in(dir)) {
    const Outcome o = run_isolated(one, read_bytes(input));
    EXPECT_TRUE(o.returned) << input << " crashed the target (signal " << o.signal << ")";
    EXPECT_EQ(o.code, 0) << input << ": the target returned " << o.code;
    ++n;
  }
  return n;
}

TEST(FuzzRegressions, EveryFoundInputIsHandled) {
  std::size_t n = 0;
  for (const Target& t : targets()) {
    n += replay(t.one, fs::path(SKEIN_FUZZ_REGRESSIONS_DIR) / t.name);
  }
  EXPECT_GT(n, 0U) << "no inputs under " << SKEIN_FUZZ_REGRESSIONS_DIR;
}

TEST(FuzzRegressions, EverySeedIsHandled) {
  for (const Target& t : targets()) {
    EXPECT_GT(replay(t.one, fs::path(SKEIN_FUZZ_CORPUS_DIR) / t.name), 0U)
        << "no seeds for " << t.name << " under " << SKEIN_FUZZ_CORPUS_DIR;
  }
}

// The replay can fail: a target that crashes on an input, and one that returns non-zero.
int aborts_on_x(const std::uint8_t* data, std::size_t size) {
  if (size > 0 && data[0] == 'x') std::abort();
  return 0;
}
int returns_one(const std::uint8_t* /*data*/, std::size_t /*size*/) { return 1; }

TEST(FuzzRegressions, ACrashOrAWrongReturnIsSeen) {
  const Outcome crash = run_isolated(&aborts_on_x, "x");
  EXPECT_FALSE(crash.returned);
  EXPECT_NE(crash.signal, 0);
  const Outcome fine = run_isolated(&aborts_on_x, "y");
  EXPECT_TRUE(fine.returned);
  EXPECT_EQ(fine.code, 0);
  const Outcome wrong = run_isolated(&returns_one, "y");
  EXPECT_TRUE(wrong.returned);
  EXPECT_EQ(wrong.code, 1);
}

}  // namespace
}  // namespace skein::fuzz
