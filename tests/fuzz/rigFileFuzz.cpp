/// @file rigFileFuzz.cpp
/// Fuzz target of the rig parameter file readers (sim/jointConfig.h, which reads
/// core/params/parameterFile.h and sim/actuatorConfig.h on the way). Any input must either be
/// refused with std::invalid_argument or give a configuration that passes its own isValid().

#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "core/params/parameterFile.h"
#include "sim/jointConfig.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rigbench;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const sim::JointSimulatorConfig config = sim::parseJointSimulatorConfig(text, "fuzz.toml");
    if (!config.isValid(nullptr)) std::abort();  // accepted, so it must be valid
    const ParameterFile file = ParameterFile::parse(text, "fuzz.toml");
    (void)loadActuatorLimits(file);  // may refuse; must not crash
  } catch (const std::invalid_argument&) {
    return 0;  // refused, with a message
  }
  return 0;
}
