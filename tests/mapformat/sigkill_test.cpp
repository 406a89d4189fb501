// A recorder killed with SIGKILL leaves a file that opens, passes the integrity check and holds every
// frame added more than one second before the kill (DESIGN.md section 4).

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "ffi/mapformat/integrity.hpp"
#include "ffi/mapformat/session_store.hpp"
#include "fixtures.hpp"
#include "temp_dir.hpp"

using namespace ffi::mapformat;
using ffi::test::TempDir;

namespace {

std::int64_t wallNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// Forks a recorder that runs `record` on a fresh session file and never returns on its own.
pid_t forkRecorder(const std::filesystem::path& file, void (*record)(SessionWriter&)) {
  const pid_t pid = fork();
  if (pid == 0) {
    try {
      SessionWriter writer(file, ffi::test::sampleSessionInfo());
      record(writer);
    } catch (...) {
      _exit(3);
    }
    _exit(0);
  }
  return pid;
}

void killAndReap(pid_t pid) {
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << "recorder exited on its own with " << WEXITSTATUS(status);
}

void verifySession(const std::filesystem::path& file, std::int64_t must_have_until_ns, std::int64_t* count) {
  const auto report = checkIntegrity(file);
  for (const auto& p : report.problems) ADD_FAILURE() << p.check << ": " << p.message;
  ASSERT_TRUE(report.ok());
  SessionReader reader(file);
  std::int64_t expected_id = 1, last_stamp = 0;
  for (const auto& frame : reader.frames()) {
    EXPECT_EQ(frame.id, expected_id++) << "a frame is missing before the last committed one";
    EXPECT_EQ(frame.data, ffi::test::sampleFrame(frame.stamp_ns, frame.data.size(), static_cast<unsigned>(frame.id)).data);
    last_stamp = frame.stamp_ns;
  }
  *count = expected_id - 1;
  EXPECT_GE(last_stamp, must_have_until_ns) << "frames added more than 1 s before the kill were lost";
}

}  // namespace

TEST(SessionSigkill, BusyRecorderLosesAtMostTheLastSecond) {
  TempDir dir;
  const auto file = dir / "killed.ffisession";
  const pid_t pid = forkRecorder(file, [](SessionWriter& writer) {
    for (unsigned i = 1;; ++i) {
      // 30 frames a second of 40 kB, like a compressed VGA camera.
      writer.addFrame(ffi::test::sampleFrame(wallNs(), 40'000, i));
      std::this_thread::sleep_for(std::chrono::milliseconds(33));
    }
  });
  ASSERT_GT(pid, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  const std::int64_t kill_ns = wallNs();
  killAndReap(pid);
  std::int64_t frames = 0;
  verifySession(file, kill_ns - 1'000'000'000, &frames);
  EXPECT_GT(frames, 20);
  std::printf("[ info ] %lld frames survived the kill\n", static_cast<long long>(frames));
}

TEST(SessionSigkill, IdleRecorderHasCommittedEverything) {
  TempDir dir;
  const auto file = dir / "idle.ffisession";
  const pid_t pid = forkRecorder(file, [](SessionWriter& writer) {
    for (unsigned i = 1; i <= 10; ++i) writer.addFrame(ffi::test::sampleFrame(wallNs(), 1000, i));
    for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));  // the camera stopped; nobody calls flush
  });
  ASSERT_GT(pid, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  killAndReap(pid);
  std::int64_t frames = 0;
  verifySession(file, 0, &frames);
  EXPECT_EQ(frames, 10);
}
