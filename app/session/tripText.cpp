#include "app/session/tripText.h"

#include <cmath>
#include <sstream>

namespace rigbench::app {

std::string tripText(const hw::Trip& trip) {
  if (!trip.tripped()) return "not tripped";
  std::ostringstream out;
  out.precision(4);
  out << trip.name() << ": " << trip.signal;
  if (trip.actuator != 0) out << ' ' << trip.actuator;
  if (std::isfinite(trip.value)) out << " = " << trip.value;
  if (std::isfinite(trip.limit)) out << " (limit " << trip.limit << ')';
  out.precision(6);
  out << " at t = " << trip.time << " s, tick " << trip.tick;
  return out.str();
}

}  // namespace rigbench::app
