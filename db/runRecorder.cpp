#include "db/runRecorder.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "core/common/validation.h"

namespace rigbench::db {

bool RecorderOptions::isValid(std::string* error) const {
  Validator v("RecorderOptions");
  v.require(ringFrames >= 2, "ringFrames", static_cast<double>(ringFrames), "must be >= 2")
      .require(commitIntervalS > 0.0 && commitIntervalS <= 1.0, "commitIntervalS", commitIntervalS,
               "must lie in (0, 1] (commit at least once a second)")
      .require(chunkSamples >= 1 && chunkSamples <= 1000000, "chunkSamples",
               static_cast<double>(chunkSamples), "must lie in [1, 1000000]")
      .require(pollIntervalS > 0.0 && pollIntervalS <= 0.1, "pollIntervalS", pollIntervalS,
               "must lie in (0, 0.1]");
  std::string databaseError;
  DatabaseOptions database2 = database;
  database2.chunkSamples = chunkSamples;
  if (!database2.isValid(&databaseError)) v.require(false, "database", 0.0, databaseError);
  return v.report(error);
}

RunRecorder::RunRecorder(std::string databasePath, const RecorderOptions& options)
    : path_(std::move(databasePath)), options_(options) {
  std::string error;
  if (!options_.isValid(&error)) throw std::invalid_argument(error);
  options_.database.chunkSamples = options_.chunkSamples;
  options_.database.readOnly = false;
}

RunRecorder::~RunRecorder() {
  if (!isRecording()) return;
  try {
    RunOutcome outcome;
    outcome.status = RunStatus::Aborted;
    outcome.tripReason = "recorder destroyed before finish()";
    finish(outcome);
  } catch (...) {
    // A destructor must not throw; the run is then found `interrupted` on the next open.
  }
}

RunId RunRecorder::begin(const RunSpec& spec, const std::vector<ChannelSpec>& channels) {
  if (isRecording()) {
    throw std::logic_error("RunRecorder::begin: run " + std::to_string(run_) +
                           " is still being recorded; call finish() first");
  }
  if (!db_) db_ = std::make_unique<RunDatabase>(path_, options_.database);
  run_ = db_->createRun(spec, channels);
  channelCount_ = channels.size();
  nextIndex_ = 0;
  committed_.store(0, std::memory_order_release);
  writerError_.clear();
  failed_.store(false, std::memory_order_release);
  events_.clear();
  ring_ = std::make_unique<SpscRing<double>>(
      SpscRing<double>::roundUpCapacity(options_.ringFrames * channelCount_));
  stop_.store(false, std::memory_order_release);
  recording_.store(true, std::memory_order_release);
  writer_ = std::thread([this] { writerLoop(); });
  return run_;
}

Status RunRecorder::appendFrame(const double* values, std::size_t n) noexcept {
  if (!recording_.load(std::memory_order_acquire)) return Status::Error;
  if (n != channelCount_ || values == nullptr || !std::isfinite(values[0])) {
    return Status::InvalidInput;
  }
  return ring_->tryPush(values, n) ? Status::Ok : Status::Error;
}

void RunRecorder::addEvent(const Event& event) {
  if (!isRecording()) throw std::logic_error("RunRecorder::addEvent: no run is being recorded");
  std::lock_guard<std::mutex> lock(eventsMutex_);
  events_.push_back(event);
}

void RunRecorder::flush(std::vector<std::vector<double>>& pending) {
  std::vector<Event> events;
  {
    std::lock_guard<std::mutex> lock(eventsMutex_);
    events.swap(events_);
  }
  const std::size_t count = pending[0].size();
  if (count == 0 && events.empty()) return;
  std::vector<const double*> columns(pending.size());
  for (std::size_t c = 0; c < pending.size(); ++c) columns[c] = pending[c].data();
  RunDatabase::Transaction tx(*db_);
  db_->appendSamples(run_, nextIndex_, count, columns);
  for (const Event& e : events) db_->addEvent(run_, e);
  tx.commit();
  nextIndex_ += count;
  committed_.store(nextIndex_, std::memory_order_release);
  for (auto& column : pending) column.clear();
}

void RunRecorder::writerLoop() {
  using Clock = std::chrono::steady_clock;
  const auto interval = std::chrono::duration<double>(options_.commitIntervalS);
  const auto poll = std::chrono::duration<double>(options_.pollIntervalS);
  std::vector<std::vector<double>> pending(channelCount_);
  for (auto& column : pending) column.reserve(options_.ringFrames);
  std::vector<double> frame(channelCount_);
  auto lastCommit = Clock::now();
  try {
    while (true) {
      const bool stopping = stop_.load(std::memory_order_acquire);
      std::size_t popped = 0;
      while (pending[0].size() < options_.ringFrames &&
             ring_->tryPop(frame.data(), channelCount_)) {
        for (std::size_t c = 0; c < channelCount_; ++c) pending[c].push_back(frame[c]);
        ++popped;
      }
      const auto now = Clock::now();
      if (stopping || now - lastCommit >= interval || pending[0].size() >= options_.chunkSamples) {
        flush(pending);
        lastCommit = now;
      }
      if (stopping && ring_->size() == 0) break;
      if (popped == 0) std::this_thread::sleep_for(poll);
    }
  } catch (const std::exception& e) {
    writerError_ = e.what();
    failed_.store(true, std::memory_order_release);
  }
}

RunId RunRecorder::finish(RunOutcome outcome) {
  if (!isRecording()) throw std::logic_error("RunRecorder::finish: no run is being recorded");
  stop_.store(true, std::memory_order_release);
  writer_.join();
  recording_.store(false, std::memory_order_release);
  outcome.statistics.drops += ring_->drops();
  if (!writerError_.empty()) {
    // A run whose caller tripped it on the failure (recording_failed) stays tripped.
    if (outcome.status != RunStatus::Tripped) outcome.status = RunStatus::Aborted;
    outcome.tripReason = (outcome.tripReason.empty() ? "" : outcome.tripReason + "; ") +
                         "recorder failed: " + writerError_;
  }
  if (writerError_.empty()) {
    db_->finishRun(run_, outcome);
  } else {
    // The file refused the samples; try for a while to store at least the outcome and why (a
    // lock held by another program or a disk that an operator frees may come back).
    const auto giveUp = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    for (;;) {
      try {
        db_->finishRun(run_, outcome);
        break;
      } catch (const std::exception& e) {
        if (std::chrono::steady_clock::now() > giveUp) {
          throw std::runtime_error("RunRecorder: " + writerError_ +
                                   "; the outcome could not be stored either: " + e.what());
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
    }
    throw std::runtime_error("RunRecorder: " + writerError_);
  }
  return run_;
}

}  // namespace rigbench::db
