#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include "db/dbTestSupport.h"
#include "db/runRecorder.h"

// The allocation-free proof of appendFrame lives in tests/realtime/runRecorderAllocationTest.cpp
// (the counting operator new is linked there, in its own translation unit).

namespace rigbench::db {
namespace {

using Clock = std::chrono::steady_clock;
constexpr std::size_t kChannelCount = 32;

std::vector<ChannelSpec> channels32() {
  std::vector<ChannelSpec> c{{"t", "s", 0}};
  for (std::size_t i = 1; i < kChannelCount; ++i) c.push_back({"ch" + std::to_string(i), "V", 0});
  return c;
}

/// The value every test expects at sample i of channel c (exactly representable, all distinct).
double expected(std::uint64_t i, std::size_t c) {
  return c == 0 ? 0.001 * static_cast<double>(i)
                : static_cast<double>(i) * 64.0 + static_cast<double>(c) + 0.25;
}

void makeFrame(std::uint64_t i, double* frame) {
  for (std::size_t c = 0; c < kChannelCount; ++c) frame[c] = expected(i, c);
}

RunSpec spec1kHz() {
  RunSpec s;
  s.sampleRateHz = 1000;
  s.controller = "pd";
  s.backend = "sim";
  s.configJson = R"({"duration_s": 2})";
  return s;
}

/// Checks every stored sample of every channel against expected(); returns the sample count.
std::uint64_t checkSamplesExact(RunDatabase& db, RunId run) {
  const auto channels = db.channels(run);
  const std::uint64_t n = db.run(run).sampleCount;
  for (std::size_t c = 0; c < channels.size(); ++c) {
    const auto values = db.readChannel(run, channels[c].name);
    EXPECT_EQ(values.size(), n) << channels[c].name;
    for (std::uint64_t i = 0; i < values.size(); ++i) {
      if (values[i] != expected(i, c)) {
        ADD_FAILURE() << channels[c].name << "[" << i << "] = " << values[i];
        return n;
      }
    }
  }
  return n;
}

TEST(RunRecorder, RecordsEveryFrameExactlyWithItsEventsAndFinishesWithTheOutcome) {
  test::TempDir dir;
  const std::string path = dir.file("runs.db");
  RunRecorder recorder(path);
  const RunId run = recorder.begin(spec1kHz(), channels32());
  EXPECT_TRUE(recorder.isRecording());
  double frame[kChannelCount];
  const std::uint64_t frames = 2500;  // not a multiple of the chunk size
  for (std::uint64_t i = 0; i < frames; ++i) {
    makeFrame(i, frame);
    while (recorder.appendFrame(frame, kChannelCount) != Status::Ok) std::this_thread::yield();
    if (i == 1200) recorder.addEvent(Event{0, 1.2, EventKind::Contact, "contact", ""});
  }
  RunOutcome outcome;
  outcome.status = RunStatus::Tripped;
  outcome.tripReason = "position limit";
  outcome.statistics.jitterP99S = 20e-6;
  outcome.statistics.overruns = 3;
  EXPECT_EQ(recorder.finish(outcome), run);
  EXPECT_FALSE(recorder.isRecording());
  EXPECT_EQ(recorder.framesCommitted(), frames);

  RunDatabase db(path);
  EXPECT_EQ(checkSamplesExact(db, run), frames);
  const RunInfo info = db.run(run);
  EXPECT_EQ(info.status, RunStatus::Tripped);
  EXPECT_EQ(info.tripReason, "position limit");
  EXPECT_EQ(info.statistics.overruns, 3u);
  EXPECT_EQ(info.statistics.jitterP99S, 20e-6);
  EXPECT_EQ(info.statistics.drops, recorder.framesDropped());
  ASSERT_EQ(db.events(run).size(), 1u);
  EXPECT_EQ(db.events(run)[0].kind, EventKind::Contact);
}

TEST(RunRecorder, AppendFrameRefusesAWrongWidthANonFiniteTimeAndFramesOutsideARun) {
  test::TempDir dir;
  RunRecorder recorder(dir.file("runs.db"));
  double frame[kChannelCount] = {};
  EXPECT_EQ(recorder.appendFrame(frame, kChannelCount), Status::Error);  // not begun
  recorder.begin(spec1kHz(), channels32());
  EXPECT_EQ(recorder.appendFrame(frame, kChannelCount - 1), Status::InvalidInput);
  frame[0] = NAN;
  EXPECT_EQ(recorder.appendFrame(frame, kChannelCount), Status::InvalidInput);
  EXPECT_THROW(recorder.begin(spec1kHz(), channels32()), std::logic_error);
  const RunId run = recorder.finish(RunOutcome{});
  EXPECT_EQ(RunDatabase(dir.file("runs.db")).run(run).sampleCount, 0u);
  EXPECT_THROW(recorder.finish(RunOutcome{}), std::logic_error);
}

TEST(RunRecorder, OptionsThatBreakTheOneSecondCommitRuleAreRefused) {
  RecorderOptions options;
  options.commitIntervalS = 1.5;
  std::string error;
  EXPECT_FALSE(options.isValid(&error));
  EXPECT_NE(error.find("commitIntervalS = 1.5"), std::string::npos) << error;
  EXPECT_THROW(RunRecorder("x.db", options), std::invalid_argument);
  EXPECT_TRUE(RecorderOptions{}.isValid(nullptr));
}

TEST(RunRecorder, AFullRingDropsFramesWithoutBlockingTheProducerAndCountsThem) {
  test::TempDir dir;
  RecorderOptions options;
  options.ringFrames = 4;
  options.pollIntervalS = 0.05;  // a slow writer: the ring fills
  RunRecorder recorder(dir.file("runs.db"), options);
  recorder.begin(spec1kHz(), channels32());
  double frame[kChannelCount];
  std::uint64_t refused = 0;
  const auto start = Clock::now();
  for (std::uint64_t i = 0; i < 1000; ++i) {
    makeFrame(i, frame);
    if (recorder.appendFrame(frame, kChannelCount) == Status::Error) ++refused;
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  EXPECT_LT(seconds, 0.05);  // 1000 pushes never waited for the writer's 50 ms sleep
  EXPECT_GT(refused, 0u);
  EXPECT_EQ(recorder.framesDropped(), refused);
  const RunId run = recorder.finish(RunOutcome{});
  RunDatabase db(dir.file("runs.db"));
  EXPECT_EQ(db.run(run).sampleCount, 1000 - refused);
  EXPECT_EQ(db.run(run).statistics.drops, refused);
}

TEST(RunRecorder, ASecondConnectionReadsCommittedSamplesWhileTheRunIsRecorded) {
  test::TempDir dir;
  const std::string path = dir.file("runs.db");
  RecorderOptions options;
  options.commitIntervalS = 0.2;
  RunRecorder recorder(path, options);
  const RunId run = recorder.begin(spec1kHz(), channels32());
  std::atomic<bool> done{false};
  std::thread producer([&] {
    double frame[kChannelCount];
    auto next = Clock::now();
    for (std::uint64_t i = 0; i < 1500; ++i) {  // 1.5 s at 1 kHz
      makeFrame(i, frame);
      recorder.appendFrame(frame, kChannelCount);
      next += std::chrono::microseconds(1000);
      std::this_thread::sleep_until(next);
    }
    done = true;
  });
  std::uint64_t seenMidway = 0;
  {
    std::this_thread::sleep_for(std::chrono::milliseconds(700));
    RunDatabase reader(path);  // a second connection, opened while recording
    EXPECT_TRUE(reader.recoveredRuns().empty());
    const RunInfo info = reader.run(run);
    EXPECT_EQ(info.status, RunStatus::Recording);
    seenMidway = checkSamplesExact(reader, run);
    EXPECT_GT(seenMidway, 200u);  // commits every 0.2 s
    const DecimatedChannel overview = reader.readDecimated(run, "ch1", 0.0, 0.2, 10);
    EXPECT_EQ(overview.min[0], expected(0, 1));
  }
  producer.join();
  EXPECT_TRUE(done);
  recorder.finish(RunOutcome{});
  RunDatabase db(path);
  EXPECT_EQ(checkSamplesExact(db, run), 1500u);
  EXPECT_LT(seenMidway, 1500u);
}

// A recorder that cannot write (here: another connection holds the file's write lock, as a full
// disk or a damaged file would make every commit fail) says so at once, so the caller can stop
// the run; before this, the failure was only known at finish(), after the whole run.
TEST(RunRecorder, AWriterThatCannotCommitReportsTheFailureWhileTheRunGoesOn) {
  test::TempDir dir;
  const std::string path = dir.file("runs.db");
  RecorderOptions options;
  options.commitIntervalS = 0.05;
  options.database.busyTimeoutMs = 20;
  RunRecorder recorder(path, options);
  const RunId run = recorder.begin(spec1kHz(), channels32());
  EXPECT_FALSE(recorder.failed());
  EXPECT_EQ(recorder.failure(), "");
  test::RawDb blocker(path);
  blocker.exec("BEGIN IMMEDIATE");  // holds the write lock until ROLLBACK
  double frame[kChannelCount];
  const auto deadline = Clock::now() + std::chrono::seconds(5);
  std::uint64_t i = 0;
  while (!recorder.failed() && Clock::now() < deadline) {
    makeFrame(i++, frame);
    recorder.appendFrame(frame, kChannelCount);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_TRUE(recorder.failed()) << "no failure reported within 5 s";
  EXPECT_NE(recorder.failure().find("locked"), std::string::npos) << recorder.failure();
  std::thread release([&] {  // the lock goes away while finish() tries to store the outcome
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    blocker.exec("ROLLBACK");
  });
  RunOutcome outcome;
  outcome.status = RunStatus::Tripped;
  outcome.tripReason = "recording_failed: recorder";
  EXPECT_THROW(recorder.finish(outcome), std::runtime_error);
  release.join();
  RunDatabase db(path);
  const RunInfo info = db.run(run);
  EXPECT_EQ(info.status, RunStatus::Tripped);  // the caller's verdict stays
  EXPECT_NE(info.tripReason.find("recorder failed: "), std::string::npos) << info.tripReason;
}

// Deleting a run while it is recorded would lose everything the recorder still writes.
TEST(RunRecorder, DeletingARunThatIsBeingRecordedIsRefusedAndAllowedOnceItFinished) {
  test::TempDir dir;
  const std::string path = dir.file("runs.db");
  RunRecorder recorder(path);
  const RunId run = recorder.begin(spec1kHz(), channels32());
  double frame[kChannelCount];
  makeFrame(0, frame);
  recorder.appendFrame(frame, kChannelCount);
  {
    RunDatabase browser(path);  // the workbench's or the CLI's connection
    try {
      browser.deleteRun(run);
      ADD_FAILURE() << "a run being recorded was deleted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("is being recorded"), std::string::npos) << e.what();
    }
  }
  recorder.finish(RunOutcome{});
  RunDatabase browser(path);
  EXPECT_EQ(browser.run(run).sampleCount, 1u);
  browser.deleteRun(run);
  EXPECT_TRUE(browser.findRuns().empty());
}

// The crash test: a child process records at 1 kHz and is killed with SIGKILL mid-run.
TEST(RunRecorder, AKilledRecordingProcessLeavesAnIntactFileAnInterruptedRunAndAtMostOneSecondLost) {
  test::TempDir dir;
  const std::string path = dir.file("runs.db");
  { RunDatabase create(path); }  // schema exists before the child starts
  // Frames appended by the child, shared with the parent.
  auto* appended = static_cast<std::atomic<std::uint64_t>*>(
      mmap(nullptr, sizeof(std::atomic<std::uint64_t>), PROT_READ | PROT_WRITE,
           MAP_SHARED | MAP_ANONYMOUS, -1, 0));
  ASSERT_NE(appended, MAP_FAILED);
  new (appended) std::atomic<std::uint64_t>(0);

  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    try {
      RunRecorder recorder(path);  // default options: commit every 0.5 s
      recorder.begin(spec1kHz(), channels32());
      double frame[kChannelCount];
      auto next = Clock::now();
      for (std::uint64_t i = 0; i < 60000; ++i) {
        makeFrame(i, frame);
        if (recorder.appendFrame(frame, kChannelCount) != Status::Ok) _exit(3);
        appended->store(i + 1, std::memory_order_release);
        next += std::chrono::microseconds(1000);
        std::this_thread::sleep_until(next);
      }
    } catch (...) {
      _exit(2);
    }
    _exit(1);  // never reached in time: the parent kills it first
  }
  const auto deadline = Clock::now() + std::chrono::seconds(20);
  while (appended->load(std::memory_order_acquire) < 2300 && Clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_EQ(kill(child, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status)) << "child exited with " << WEXITSTATUS(status);
  const std::uint64_t produced = appended->load(std::memory_order_acquire);
  munmap(appended, sizeof(std::atomic<std::uint64_t>));
  ASSERT_GE(produced, 2300u);

  EXPECT_EQ(test::RawDb(path).scalar("PRAGMA integrity_check"), "ok");
  RunDatabase db(path);
  ASSERT_EQ(db.recoveredRuns().size(), 1u);
  const RunId run = db.recoveredRuns()[0];
  EXPECT_EQ(db.run(run).status, RunStatus::Interrupted);
  const std::uint64_t stored = checkSamplesExact(db, run);
  EXPECT_LE(stored, produced);
  EXPECT_GE(stored + 1000, produced)
      << "more than 1 s of samples lost: produced " << produced << ", stored " << stored;
  EXPECT_EQ(test::RawDb(path).scalar("PRAGMA integrity_check"), "ok");
  std::printf("crash test: %llu frames appended before SIGKILL, %llu stored (%.3f s lost)\n",
              static_cast<unsigned long long>(produced), static_cast<unsigned long long>(stored),
              1e-3 * static_cast<double>(produced - stored));
}

}  // namespace
}  // namespace rigbench::db
