#include "quv/hal/dronecan_node_impl.hpp"

namespace quv::hal {

template class BasicDronecanNode<dronecan::Receiver, 0>;

}  // namespace quv::hal
