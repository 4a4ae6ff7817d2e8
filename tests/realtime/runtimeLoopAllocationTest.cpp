// Proves that the hw runtime's control thread allocates nothing: one ControlTick (read, control
// law, supervisor, write, telemetry fan-out, trips included), the jitter histogram, and a whole
// ControlLoop run, counted on the control thread itself by a rig decorator.
#include <optional>
#include <vector>

#include <gtest/gtest.h>

#include "core/trajectory/standardTrajectory.h"
#include "hw/controlLoop.h"
#include "hw/controlTick.h"
#include "hw/experiment.h"
#include "hw/idealJointRig.h"
#include "sim/jointConfig.h"
#include "sim/simulatedRig.h"

#include "support/allocationCounter.h"

namespace rigbench::hw {
namespace {

TEST(RuntimeAllocation, ControlTicksWithTelemetryAndATripAllocateNothing) {
  test::IdealJointRig rig;
  const LinearParabolicBlend trajectory = standardTrajectory();
  JointControlLaw law(JointControlLawConfig{}, trajectory);
  SafetySupervisor supervisor(SupervisorLimits{}, rig);
  Telemetry telemetry;
  telemetry.addConsumer("plot", 4096);
  telemetry.addConsumer("stalled", 4);  // fills at once: the drop path runs too
  ControlTick tick(law, supervisor, rig, telemetry);
  ASSERT_EQ(supervisor.arm(), Status::Ok);
  rig.inject(test::Fault::NotFinite, test::Channel::Lvdt2, 2000);

  rigbench::test::AllocationCounter guard;
  tick.begin(0.0);
  Trip trip;
  std::uint64_t k = 0;
  for (; k < 2100 && !trip.tripped(); ++k) {
    trip = tick.step(static_cast<double>(k) * 1e-3, static_cast<double>(k) * 1e-3, k, false);
  }
  EXPECT_EQ(guard.allocations(), 0u);
  EXPECT_EQ(trip.what, TripReason::SensorNotFinite);
  EXPECT_EQ(k, 2001u);
  EXPECT_GT(telemetry.drops(1), 0u);
}

TEST(RuntimeAllocation, JitterHistogramRecordsWithoutAllocating) {
  JitterHistogram h;
  rigbench::test::AllocationCounter guard;
  for (int i = 0; i < 10000; ++i) h.record(1e-6 * (i % 300));
  h.record(1.0);  // beyond the range
  EXPECT_EQ(guard.allocations(), 0u);
}

/// Wraps the ideal rig and counts the allocations of the thread that calls it, from its first
/// read() to its latest write(): that is the control thread's whole loop.
class CountingRig final : public RigInterface {
 public:
  explicit CountingRig(RigInterface& inner) : inner_(inner) {}
  Status read(SensorFrame* out) noexcept override {
    if (!guard_)
      guard_.emplace(rigbench::test::EigenHeap::Allowed);  // the main thread may use Eigen
    return inner_.read(out);
  }
  Status write(const CommandFrame& command) noexcept override {
    const Status s = inner_.write(command);
    if (allocateInWrite_) scratch_ = std::vector<int>(4, 1);  // shows the count is live (below)
    if (guard_) allocations_ = guard_->allocations();
    ++writes_;
    return s;
  }
  Status arm() override { return inner_.arm(); }
  Status disarm() noexcept override { return inner_.disarm(); }
  void safeState() noexcept override { inner_.safeState(); }
  const char* name() const override { return inner_.name(); }
  bool lockstep() const override { return inner_.lockstep(); }

  void allocateInWrite() { allocateInWrite_ = true; }
  std::size_t allocations() const { return allocations_; }
  std::uint64_t writes() const { return writes_; }

 private:
  RigInterface& inner_;
  std::optional<rigbench::test::AllocationCounter> guard_;
  std::size_t allocations_ = 0;
  std::uint64_t writes_ = 0;
  bool allocateInWrite_ = false;
  std::vector<int> scratch_;
};

/// Runs the standard trajectory through a full loop; returns the control thread's allocations.
std::size_t controlThreadAllocations(bool asFastAsPossible, bool allocateInWrite) {
  test::IdealJointRigConfig rigConfig;
  rigConfig.lockstep = asFastAsPossible;
  test::IdealJointRig ideal(rigConfig);
  CountingRig rig(ideal);
  if (allocateInWrite) rig.allocateInWrite();
  const LinearParabolicBlend trajectory = standardTrajectory();
  JointControlLaw law(JointControlLawConfig{}, trajectory);
  SafetySupervisor supervisor(SupervisorLimits{}, rig);
  Telemetry telemetry;
  telemetry.addConsumer("plot", 1 << 12);
  telemetry.addConsumer("stalled", 8);
  ControlLoopConfig config;
  config.asFastAsPossible = asFastAsPossible;
  config.duration = asFastAsPossible ? 2.5 : 0.3;
  config.realtimePriority = false;
  config.lockMemory = false;
  ControlLoop loop(config, law, supervisor, rig, telemetry);
  const ExperimentResult r = loop.run();
  EXPECT_EQ(r.outcome, RunOutcome::Completed) << describe(r.trip);
  EXPECT_EQ(rig.writes(), r.ticks);
  return rig.allocations();
}

TEST(RuntimeAllocation, TheControlThreadCounterSeesAnAllocationInTheLoop) {
  EXPECT_EQ(controlThreadAllocations(true, true), 2500u);  // one per write
}

TEST(RuntimeAllocation, ALockstepRunAllocatesNothingOnTheControlThread) {
  EXPECT_EQ(controlThreadAllocations(true, false), 0u);
}

TEST(RuntimeAllocation, AWallClockRunAllocatesNothingOnTheControlThread) {
  EXPECT_EQ(controlThreadAllocations(false, false), 0u);
}

TEST(RuntimeAllocation, AStandardExperimentOnTheSimulatedRigCompletesAndAllocatesNothing) {
  // The whole stack: experiment -> loop -> JointControlLaw -> supervisor -> the joint simulator
  // (two hydraulic actuators with their lead-lag force loops, 12-bit sensors) as the backend.
  sim::SimulatedRig simulated(sim::loadJointSimulatorConfig(RIGBENCH_RESOURCE_DIR "/rig.toml"));
  CountingRig rig(simulated);
  Experiment e;  // PD on the standard trajectory, backend "sim"
  e.loop.asFastAsPossible = true;
  e.loop.realtimePriority = false;
  e.loop.lockMemory = false;
  Telemetry telemetry;
  telemetry.addConsumer("recorder", 4096);
  const ExperimentResult r = runExperiment(e, rig, telemetry);
  EXPECT_EQ(r.outcome, RunOutcome::Completed) << describe(r.trip);
  EXPECT_EQ(r.ticks, 2500u);
  EXPECT_EQ(r.drops.at(0).drops, 0u);
  EXPECT_EQ(rig.allocations(), 0u);
}

}  // namespace
}  // namespace rigbench::hw
