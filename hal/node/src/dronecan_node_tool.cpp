// ToolDronecanNode on its own object file: the MCU image links only DronecanNode's.
#include "quv/hal/dronecan_node_impl.hpp"

namespace quv::hal {

template class BasicDronecanNode<dronecan::LargeReceiver, kToolRequestTargets>;

}  // namespace quv::hal
