#include "app/session/softwareVersion.h"

#include "rigbench/buildRevision.h"

namespace rigbench::app {

std::string softwareVersion() { return std::string("rigbench ") + RIGBENCH_VERSION_TEXT; }

std::string sourceRevision() { return RIGBENCH_SOURCE_REVISION_TEXT; }

}  // namespace rigbench::app
