/// @file rigLogCsvFuzz.cpp
/// Fuzz target of the rig-log CSV reader (db/rigLogCsv.h). Any input must either be refused
/// with a RigLogError or be accepted; what is accepted must write back (or be refused by the
/// writer with std::invalid_argument) and read back with the same columns, bit for bit.

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>

#include "db/rigLogCsv.h"

namespace {
bool sameValue(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) || std::memcmp(&a, &b, sizeof a) == 0;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rigbench::db;
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  RigLog log;
  try {
    log = parseRigLog(in, "fuzz");
  } catch (const RigLogError&) {
    return 0;  // refused, with a message: what the reader must do with bad input
  }
  std::ostringstream out;
  try {
    writeRigLog(log, out);
  } catch (const std::invalid_argument&) {
    return 0;  // a metadata string that would read back as JSON: the writer says so
  }
  std::istringstream again(out.str());
  const RigLog reread = parseRigLog(again, "fuzz round trip");  // must not throw
  if (reread.columnNames != log.columnNames || reread.rowCount() != log.rowCount()) std::abort();
  for (std::size_t c = 0; c < log.columns.size(); ++c) {
    for (std::size_t r = 0; r < log.rowCount(); ++r) {
      if (!sameValue(log.columns[c][r], reread.columns[c][r])) std::abort();
    }
  }
  return 0;
}
