#include "extrapolation.hpp"

namespace mpsfem::coupler {

NodalKinematics extrapolate(const NodalState& start, double elapsed) {
  return {start.displacement + elapsed * start.velocity + 0.5 * elapsed * elapsed * start.acceleration,
          start.velocity + elapsed * start.acceleration};
}

}  // namespace mpsfem::coupler
