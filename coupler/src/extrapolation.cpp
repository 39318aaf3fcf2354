#include "extrapolation.hpp"

namespace mpsfem::coupler {

NodalKinematics extrapolate(const NodalState& start, double elapsed) {
  return {start.displacement + elapsed * start.velocity + 0.5 * elapsed * elapsed * start.acceleration,
          start.velocity + elapsed * start.acceleration};
}

NodalKinematics interpolate(const NodalKinematics& start, const NodalKinematics& end, double elapsed, double window) {
  const double s = elapsed / window, s2 = s * s, s3 = s2 * s;
  // Hermite basis (start value, start slope, end value, end slope) and its derivatives in s.
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = 3 * s2 - 2 * s3, h11 = s3 - s2;
  const double d00 = 6 * s2 - 6 * s, d10 = 3 * s2 - 4 * s + 1, d01 = 6 * s - 6 * s2, d11 = 3 * s2 - 2 * s;
  return {h00 * start.displacement + h10 * window * start.velocity + h01 * end.displacement + h11 * window * end.velocity,
          (d00 * start.displacement + d01 * end.displacement) / window + d10 * start.velocity + d11 * end.velocity};
}

}  // namespace mpsfem::coupler
