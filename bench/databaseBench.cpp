// Run database figures: recording throughput and CPU cost at 1 kHz x 32 channels, the effect of
// the chunk size on writing, reading and file size, read time of a long run (full and
// decimated), and rig-log CSV import speed next to the sqlite3 shell's own .import.
//
//   databaseBench [--benchmark_filter=...]      (files go to $TMPDIR or /tmp, removed after)

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <benchmark/benchmark.h>
#include <stdlib.h>
#include <sys/resource.h>

#include "db/rigLogTransfer.h"
#include "db/runDatabase.h"
#include "db/runRecorder.h"

namespace {

using namespace rigbench::db;
using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

constexpr std::size_t kChannels = 32;
constexpr double kRateHz = 1000.0;

/// A scratch directory removed at exit.
struct Scratch {
  fs::path dir;
  Scratch() {
    std::string pattern = (fs::temp_directory_path() / "rigbench-dbbench-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    dir = pattern;
  }
  ~Scratch() {
    std::error_code ignored;
    fs::remove_all(dir, ignored);
  }
  std::string file(const std::string& name) const { return (dir / name).string(); }
};
Scratch& scratch() {
  static Scratch s;
  return s;
}

std::uintmax_t databaseBytes(const std::string& path) {
  std::uintmax_t total = 0;
  for (const char* suffix : {"", "-wal"}) {
    std::error_code ec;
    const auto n = fs::file_size(path + suffix, ec);
    if (!ec) total += n;
  }
  return total;
}

void removeDatabase(const std::string& path) {
  for (const char* suffix : {"", "-wal", "-shm", "-recording.lock"}) fs::remove(path + suffix);
}

std::vector<ChannelSpec> channelSpecs() {
  std::vector<ChannelSpec> c{{"t", "s", 0}};
  for (std::size_t i = 1; i < kChannels; ++i) c.push_back({"ch" + std::to_string(i), "V", 0});
  return c;
}

RunSpec runSpec() {
  RunSpec s;
  s.sampleRateHz = kRateHz;
  s.controller = "pd";
  s.backend = "bench";
  return s;
}

/// A plausible sample: smooth signals with sensor noise (so the data does not compress to nothing).
double sampleValue(std::uint64_t i, std::size_t c) {
  const double t = static_cast<double>(i) / kRateHz;
  if (c == 0) return t;
  const double noise = static_cast<double>((i * 2654435761u + c * 40503u) % 1000) * 1e-6;
  return std::sin(0.5 * static_cast<double>(c) * t) + noise;
}

double cpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// Sustained recording throughput: a producer pushes one minute of 1 kHz x 32 frames as fast as
// the recorder takes them (retrying when the ring is full); time until finish() has committed all.
void BM_RecorderThroughput(benchmark::State& state) {
  const std::uint64_t frames = 60000;
  double frame[kChannels];
  for (auto _ : state) {
    const std::string path = scratch().file("throughput.db");
    removeDatabase(path);
    std::uint64_t retries = 0;
    double seconds = 0.0;
    {
      RunRecorder recorder(path);
      const auto start = Clock::now();
      recorder.begin(runSpec(), channelSpecs());
      for (std::uint64_t i = 0; i < frames; ++i) {
        for (std::size_t c = 0; c < kChannels; ++c) frame[c] = sampleValue(i, c);
        while (recorder.appendFrame(frame, kChannels) != rigbench::Status::Ok) {
          ++retries;
          std::this_thread::yield();
        }
      }
      recorder.finish(RunOutcome{});
      seconds = std::chrono::duration<double>(Clock::now() - start).count();
    }  // closed: the WAL is checkpointed into the file
    state.SetIterationTime(seconds);
    const double samplesPerS = static_cast<double>(frames * kChannels) / seconds;
    state.counters["samples_per_s"] = samplesPerS;
    state.counters["x_realtime_1kHz_32ch"] = samplesPerS / (kRateHz * kChannels);
    state.counters["ring_full_retries"] = static_cast<double>(retries);
    state.counters["file_MB_per_run_min"] = static_cast<double>(databaseBytes(path)) / 1e6;
  }
}
BENCHMARK(BM_RecorderThroughput)->UseManualTime()->Iterations(2)->Unit(benchmark::kMillisecond);

// CPU cost of recording in real time: 3 s of frames paced at 1 kHz; CPU time of the whole
// process (the producer mostly sleeps) over wall time.
void BM_RecorderCpuAt1kHz(benchmark::State& state) {
  const std::uint64_t frames = 3000;
  double frame[kChannels];
  for (auto _ : state) {
    const std::string path = scratch().file("paced.db");
    removeDatabase(path);
    RunRecorder recorder(path);
    recorder.begin(runSpec(), channelSpecs());
    const double cpu0 = cpuSeconds();
    const auto start = Clock::now();
    auto next = start;
    for (std::uint64_t i = 0; i < frames; ++i) {
      for (std::size_t c = 0; c < kChannels; ++c) frame[c] = sampleValue(i, c);
      recorder.appendFrame(frame, kChannels);
      next += std::chrono::microseconds(1000);
      std::this_thread::sleep_until(next);
    }
    recorder.finish(RunOutcome{});
    const double wall = std::chrono::duration<double>(Clock::now() - start).count();
    state.SetIterationTime(wall);
    state.counters["cpu_percent_of_one_core"] = 100.0 * (cpuSeconds() - cpu0) / wall;
    state.counters["frames_dropped"] = static_cast<double>(recorder.framesDropped());
  }
}
BENCHMARK(BM_RecorderCpuAt1kHz)->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);

// Chunk size: 30 s of 1 kHz x 32 written in one transaction per second (as the recorder does),
// then one channel read back in full. Argument: samples per chunk.
void BM_ChunkSize(benchmark::State& state) {
  const auto chunk = static_cast<std::size_t>(state.range(0));
  const std::uint64_t seconds = 30;
  const auto perFlush = static_cast<std::size_t>(kRateHz);
  std::vector<std::vector<double>> columns(kChannels, std::vector<double>(perFlush));
  std::vector<const double*> pointers;
  for (const auto& c : columns) pointers.push_back(c.data());
  for (auto _ : state) {
    const std::string path = scratch().file("chunk.db");
    removeDatabase(path);
    DatabaseOptions options;
    options.chunkSamples = chunk;
    auto db = std::make_unique<RunDatabase>(path, options);
    const RunId run = db->createRun(runSpec(), channelSpecs());
    const auto start = Clock::now();
    for (std::uint64_t s = 0; s < seconds; ++s) {
      for (std::size_t c = 0; c < kChannels; ++c) {
        for (std::size_t i = 0; i < perFlush; ++i) columns[c][i] = sampleValue(s * perFlush + i, c);
      }
      db->appendSamples(run, s * perFlush, perFlush, pointers);  // its own transaction
    }
    const double writeS = std::chrono::duration<double>(Clock::now() - start).count();
    const auto readStart = Clock::now();
    const auto values = db->readChannel(run, "ch7");
    const double readS = std::chrono::duration<double>(Clock::now() - readStart).count();
    db.reset();  // closed: the WAL is checkpointed into the file
    benchmark::DoNotOptimize(values.data());
    state.SetIterationTime(writeS);
    state.counters["write_samples_per_s"] =
        static_cast<double>(seconds * perFlush * kChannels) / writeS;
    state.counters["read_1ch_30s_ms"] = 1e3 * readS;
    state.counters["bytes_per_sample"] = static_cast<double>(databaseBytes(path)) /
                                         static_cast<double>(seconds * perFlush * kChannels);
  }
}
// Chunks never exceed one flush (1000 samples at 1 kHz with a commit per second), so larger
// arguments would measure the same layout; chunk 1 is the row-per-sample layout.
BENCHMARK(BM_ChunkSize)
    ->Arg(1)
    ->Arg(10)
    ->Arg(100)
    ->Arg(1000)
    ->UseManualTime()
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

// A long run: 10 minutes of 1 kHz x 32, written once and read by the benchmarks below.
struct LongRun {
  std::string path;
  RunId run = 0;
  double durationS = 600.0;
  LongRun() : path(scratch().file("long.db")) {
    RunDatabase db(path);
    run = db.createRun(runSpec(), channelSpecs());
    const auto perFlush = static_cast<std::size_t>(kRateHz);
    std::vector<std::vector<double>> columns(kChannels, std::vector<double>(perFlush));
    std::vector<const double*> pointers;
    for (const auto& c : columns) pointers.push_back(c.data());
    for (std::uint64_t s = 0; s < static_cast<std::uint64_t>(durationS); ++s) {
      for (std::size_t c = 0; c < kChannels; ++c) {
        for (std::size_t i = 0; i < perFlush; ++i) columns[c][i] = sampleValue(s * perFlush + i, c);
      }
      db.appendSamples(run, s * perFlush, perFlush, pointers);
    }
    db.finishRun(run, RunOutcome{});
  }
};
LongRun& longRun() {
  static LongRun r;
  return r;
}

void BM_ReadLongRunChannelFull(benchmark::State& state) {
  LongRun& r = longRun();
  RunDatabase db(r.path);
  std::size_t n = 0;
  for (auto _ : state) {
    const auto values = db.readChannel(r.run, "ch5");
    n = values.size();
    benchmark::DoNotOptimize(values.data());
  }
  state.counters["samples"] = static_cast<double>(n);
  state.counters["file_MB_per_run_min"] =
      static_cast<double>(databaseBytes(r.path)) / 1e6 / (r.durationS / 60.0);
}
BENCHMARK(BM_ReadLongRunChannelFull)->Unit(benchmark::kMillisecond);

void BM_ReadLongRunDecimatedWhole(benchmark::State& state) {
  LongRun& r = longRun();
  RunDatabase db(r.path);
  for (auto _ : state) {
    const auto d = db.readDecimated(r.run, "ch5", 0.0, r.durationS, 1000);
    benchmark::DoNotOptimize(d.min.data());
  }
  state.counters["buckets"] = 1000;
}
BENCHMARK(BM_ReadLongRunDecimatedWhole)->Unit(benchmark::kMillisecond);

void BM_ReadLongRunDecimatedTenSeconds(benchmark::State& state) {
  LongRun& r = longRun();
  RunDatabase db(r.path);
  for (auto _ : state) {
    const auto d = db.readDecimated(r.run, "ch5", 300.0, 310.0, 1000);
    benchmark::DoNotOptimize(d.min.data());
  }
  state.counters["buckets"] = 1000;
}
BENCHMARK(BM_ReadLongRunDecimatedTenSeconds)->Unit(benchmark::kMillisecond);

// Import of a 10-minute 1 kHz rig-log CSV (11 columns) against the sqlite3 shell's .import of
// the same rows into a plain table.
void BM_ImportTenMinuteRigLog(benchmark::State& state) {
  const std::string csv = scratch().file("ten_minutes.csv");
  const std::uint64_t rows = 600000;
  {
    std::ofstream out(csv);
    out << "# format: rig-log-csv/1\n# sample_rate_hz: 1000\n# controller: pd\n";
    out << "t,gamma_des,gamma_des_dot,gamma_des_ddot,f1_cmd,f2_cmd,lvdt1,lvdt2,fs1,fs2,gamma\n";
    char line[512];
    for (std::uint64_t i = 0; i < rows; ++i) {
      const double t = static_cast<double>(i) / kRateHz;
      std::snprintf(line, sizeof line, "%.3f,%.6g,%.6g,%.6g,%.5g,%.5g,%.6g,%.6g,%.5g,%.5g,%.6g\n",
                    t, sampleValue(i, 1), sampleValue(i, 2), sampleValue(i, 3),
                    100 * sampleValue(i, 4), 100 * sampleValue(i, 5), 0.01 * sampleValue(i, 6),
                    0.01 * sampleValue(i, 7), 100 * sampleValue(i, 8), 100 * sampleValue(i, 9),
                    sampleValue(i, 10));
      out << line;
    }
  }
  const double csvBytes = static_cast<double>(fs::file_size(csv));
  for (auto _ : state) {
    const std::string path = scratch().file("import.db");
    removeDatabase(path);
    const auto start = Clock::now();
    double parsed = 0.0;
    {
      RunDatabase db(path);
      // importRigLogFile's two phases, timed apart: parse the file, then write the run.
      const RigLog log = readRigLogFile(csv);
      parsed = std::chrono::duration<double>(Clock::now() - start).count();
      importRigLog(db, log);
    }
    const double ours = std::chrono::duration<double>(Clock::now() - start).count();
    state.SetIterationTime(ours);

    const std::string plain = scratch().file("plain.db");
    removeDatabase(plain);
    const std::string command =
        "sqlite3 '" + plain + "' '.import --csv --skip 4 " + csv + " samples' 2>/dev/null";
    // --skip 4 drops the metadata and the header; the shell then creates a table with columns
    // named from the first data row, which is fine for a timing reference.
    const std::string create = "sqlite3 '" + plain + "' 'CREATE TABLE samples(t,gamma_des," +
                               "gamma_des_dot,gamma_des_ddot,f1_cmd,f2_cmd,lvdt1,lvdt2,fs1,fs2," +
                               "gamma)'";
    double shell = NAN;
    if (std::system(create.c_str()) == 0) {
      const auto shellStart = Clock::now();
      if (std::system(command.c_str()) == 0) {
        shell = std::chrono::duration<double>(Clock::now() - shellStart).count();
      }
    }
    state.counters["ours_s"] = ours;
    state.counters["ours_parse_s"] = parsed;
    state.counters["ours_write_s"] = ours - parsed;
    state.counters["sqlite3_shell_import_s"] = shell;
    state.counters["ratio_ours_over_shell"] = ours / shell;
    state.counters["rows_per_s"] = static_cast<double>(rows) / ours;
    state.counters["db_MB_per_run_min"] = static_cast<double>(databaseBytes(path)) / 1e6 / 10.0;
    state.counters["csv_MB_per_run_min"] = csvBytes / 1e6 / 10.0;
  }
}
BENCHMARK(BM_ImportTenMinuteRigLog)->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
