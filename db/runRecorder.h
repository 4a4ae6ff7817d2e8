#pragma once
/// @file runRecorder.h
/// Records a run into the run database from a producer thread (the 1 kHz control loop) without
/// ever blocking it: frames go through a lock-free SPSC ring to a writer thread that groups them
/// into chunks and commits one transaction per flush, at least every commitIntervalS.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/common/spscRing.h"
#include "core/common/status.h"
#include "db/runDatabase.h"

namespace rigbench::db {

/// Settings of a RunRecorder.
struct RecorderOptions {
  std::size_t ringFrames = 8192;    ///< frames the ring can hold (8 s at 1 kHz), >= 2
  double commitIntervalS = 0.5;     ///< longest time between commits, s, in (0, 1]
  std::size_t chunkSamples = 1000;  ///< largest stored chunk, samples (DatabaseOptions)
  double pollIntervalS = 0.002;     ///< writer's sleep when the ring is empty, s, in (0, 0.1]
  DatabaseOptions database;  ///< how the writer opens the file (chunkSamples is set from above)

  /// Validator contract: messages name field, value and rule.
  bool isValid(std::string* error) const;
};

/// Records one run at a time.
///
/// Usage: begin() before the producer starts, appendFrame() from exactly one producer thread,
/// finish() after the producer stopped. The writer thread owns its own RunDatabase connection;
/// other connections (a GUI, a CLI export) can read the file at any time and see everything up to
/// the last commit. If the process dies, the run stays `recording` in the file and the next
/// RunDatabase open marks it `interrupted`; at most the last commitIntervalS (plus the time the
/// frames waited in the ring) of samples is lost, and the samples stored are exact.
///
/// Not copyable or movable (owns a thread and a connection).
class RunRecorder {
 public:
  /// @throws std::invalid_argument for invalid options (field, value, rule).
  explicit RunRecorder(std::string databasePath, const RecorderOptions& options = {});
  /// If a run is still being recorded, finishes it as `aborted` ("recorder destroyed").
  ~RunRecorder();
  RunRecorder(const RunRecorder&) = delete;
  RunRecorder& operator=(const RunRecorder&) = delete;
  RunRecorder(RunRecorder&&) = delete;
  RunRecorder& operator=(RunRecorder&&) = delete;

  /// Opens the database, creates the run (status `recording`, channel 0 "t" in s, see
  /// RunDatabase::createRun) and starts the writer thread. Not real-time safe.
  /// @throws std::logic_error when a run is already being recorded; as RunDatabase otherwise.
  RunId begin(const RunSpec& spec, const std::vector<ChannelSpec>& channels);

  /// Queues one frame: values[c] is the sample of channel c (values[0] the time, s, finite;
  /// NaN elsewhere means "not recorded").
  /// @return Ok; InvalidInput when n differs from the channel count or the time is not finite
  ///   (frame ignored); Error when no run is being recorded, or when the ring is full (the frame
  ///   is dropped and counted in framesDropped(); recording goes on).
  /// @note real-time safe: no allocation, no locks, no I/O; wait-free. One producer thread only.
  Status appendFrame(const double* values, std::size_t n) noexcept;

  /// Queues an event, written with the next commit. Not real-time safe (takes a mutex,
  /// allocates). @throws std::logic_error when no run is being recorded.
  void addEvent(const Event& event);

  /// Stops the writer after it stored every queued frame, then records the outcome (drops of the
  /// recorder's ring are added to outcome.statistics.drops). Not real-time safe.
  /// @throws std::logic_error when no run is being recorded; std::runtime_error when the writer
  ///   failed (its message; the run is then marked `aborted`, or stays `tripped`, with
  ///   "recorder failed: <message>" in its reason, if the file accepts it within 2 s).
  RunId finish(RunOutcome outcome);

  bool isRecording() const { return recording_.load(std::memory_order_acquire); }
  /// True once the writer could not store frames (disk full, file locked or damaged) in the
  /// current run: nothing after the failure reaches the file. The caller must stop the run.
  /// @note real-time safe: one atomic load; any thread.
  bool failed() const noexcept { return failed_.load(std::memory_order_acquire); }
  /// The writer's error ("database or disk is full", ...), once failed() is true; else empty.
  /// Any thread (written once, before failed() turns true).
  std::string failure() const { return failed() ? writerError_ : std::string(); }
  /// Frames refused because the ring was full, in the current (or last) run.
  std::uint64_t framesDropped() const { return ring_ ? ring_->drops() : 0; }
  /// Frames committed to the file so far in the current (or last) run.
  std::uint64_t framesCommitted() const { return committed_.load(std::memory_order_acquire); }

 private:
  void writerLoop();
  void flush(std::vector<std::vector<double>>& pending);

  std::string path_;
  RecorderOptions options_;
  std::unique_ptr<RunDatabase> db_;
  std::unique_ptr<SpscRing<double>> ring_;
  std::size_t channelCount_ = 0;
  RunId run_ = 0;
  std::uint64_t nextIndex_ = 0;
  std::thread writer_;
  std::atomic<bool> recording_{false};
  std::atomic<bool> stop_{false};
  std::atomic<bool> failed_{false};
  std::atomic<std::uint64_t> committed_{0};
  std::mutex eventsMutex_;
  std::vector<Event> events_;
  std::string writerError_;  // set by the writer thread before failed_, then not again in the run
};

}  // namespace rigbench::db
