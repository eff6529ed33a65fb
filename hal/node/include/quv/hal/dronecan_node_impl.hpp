#pragma once
// The out-of-line members of BasicDronecanNode, included only by the two files that instantiate
// it (dronecan_node.cpp: DronecanNode; dronecan_node_tool.cpp: ToolDronecanNode), so that a
// program that uses one does not link the other.
#include "quv/hal/dronecan_node.hpp"

namespace quv::hal {

template <class R, std::size_t N>
bool BasicDronecanNode<R, N>::register_service(const dronecan::DataTypeRegistration& type) {
  if (receiver_.local_node_id() != node_id_ && !receiver_.set_local_node_id(node_id_)) return false;
  if (node_id_ == 0) return false;  // set_local_node_id(0) succeeds, but means services off
  return receiver_.register_type(type);
}

template <class R, std::size_t N> bool BasicDronecanNode<R, N>::send_all(const dronecan::TxTransfer& t) {
  dronecan::TransferFrames frames(t);
  if (frames.error() != dronecan::TxError::kNone) {
    ++tx_failures_;
    return false;
  }
  while (frames.next(tx_frame_)) {
    if (!port_.send(tx_frame_)) {
      ++tx_failures_;
      return false;
    }
  }
  return true;
}

template <class R, std::size_t N> bool BasicDronecanNode<R, N>::next_transfer(uint64_t now_us, Transfer& out) {
  while (port_.receive(rx_frame_)) {
    if (receiver_.on_frame(rx_frame_, now_us, out).status == dronecan::RxStatus::kTransferComplete) return true;
  }
  return false;
}

}  // namespace quv::hal
