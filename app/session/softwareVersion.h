#pragma once
/// @file softwareVersion.h
/// What every recorded run is stamped with: the program's version and the source revision it was
/// built from. One place, so that the command line, the workbench and every procedure write the
/// same text (db::RunSpec::softwareVersion and sourceRevision).

#include <string>

namespace rigbench::app {

/// "rigbench <project version>", e.g. "rigbench 0.1.0" (CMake's project(VERSION)).
std::string softwareVersion();

/// The source revision: `git describe --always --dirty --tags` of the source tree when it was
/// configured (e.g. "v0.1-12-g0123abc" or "0123abc-dirty"), "unknown" outside a git checkout.
std::string sourceRevision();

}  // namespace rigbench::app
