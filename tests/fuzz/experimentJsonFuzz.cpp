/// @file experimentJsonFuzz.cpp
/// Fuzz target of the experiment JSON reader (hw/experiment.h). Any input must either be refused
/// with std::invalid_argument or be read; what is read must validate without throwing and, when
/// valid, write back and read back to the same JSON.

#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "hw/experiment.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rigbench::hw;
  Experiment e;
  try {
    e = experimentFromJson(std::string(reinterpret_cast<const char*>(data), size));
  } catch (const std::invalid_argument&) {
    return 0;  // refused, with a message
  }
  std::string error;
  if (!e.isValid(&error)) return 0;
  const std::string once = toJson(e);
  const std::string twice = toJson(experimentFromJson(once));  // must not throw
  if (once != twice) std::abort();
  return 0;
}
