#include "sim/diagnosis/nominalParameterFile.h"

#include "core/params/parameterFile.h"
#include "sim/actuatorConfig.h"

namespace rigbench::diagnosis {

NominalParameterFile loadNominalParameterFile(const std::string& path) {
  NominalParameterFile f;
  f.path = path.empty() ? sim::defaultRigFile() : path;
  f.text = readParameterFileText(f.path);
  f.config = sim::parseJointSimulatorConfig(f.text, f.path);
  return f;
}

}  // namespace rigbench::diagnosis
