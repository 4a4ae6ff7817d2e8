// RunRecorder::appendFrame, called by the telemetry pump, allocates nothing on the producer side.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "db/runRecorder.h"
#include "support/allocationCounter.h"

namespace rigbench::db {
namespace {

TEST(RunRecorderAllocation, AppendFrameAllocatesNothingOnTheProducerThread) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("rigbench-rt-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  constexpr std::size_t kChannels = 32;
  std::vector<ChannelSpec> channels{{"t", "s", 0}};
  for (std::size_t i = 1; i < kChannels; ++i) channels.push_back({"ch" + std::to_string(i), "V", 0});
  RunSpec spec;
  spec.sampleRateHz = 1000;
  spec.controller = "pd";
  spec.backend = "sim";
  {
    RunRecorder recorder((dir / "runs.db").string());
    recorder.begin(spec, channels);
    double frame[kChannels] = {};
    std::size_t allocations = 0;
    {
      test::AllocationCounter guard;
      for (std::uint64_t i = 0; i < 3000; ++i) {
        frame[0] = 0.001 * static_cast<double>(i);
        for (std::size_t c = 1; c < kChannels; ++c) frame[c] = static_cast<double>(i + c);
        recorder.appendFrame(frame, kChannels);  // Ok or a counted drop: never an allocation
      }
      allocations = guard.allocations();
    }
    EXPECT_EQ(allocations, 0u);
    recorder.finish(RunOutcome{});
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace rigbench::db
