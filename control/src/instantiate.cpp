// Explicit instantiation for the two floating-point scalars (a fixed-point type joins later).
// Compiled without exceptions or RTTI, as on the MCU.
#include "quv/control/backstepping.hpp"
#include "quv/control/controller.hpp"
#include "quv/control/nitsmc.hpp"

namespace quv {
template class TrackingController<double, NitsmcInnerLoop<double>>;
template class TrackingController<double, BacksteppingInnerLoop<double>>;
template class TrackingController<float, NitsmcInnerLoop<float>>;
template class TrackingController<float, BacksteppingInnerLoop<float>>;
}  // namespace quv
