// The flight controller's receiver (kMaxPayloadBytes), and what every capacity shares: the names
// of the rejection reasons and the stats. The state machine is in receiver_impl.hpp.
#include "quv/dronecan/receiver_impl.hpp"

namespace quv::dronecan {

const char* rx_reject_name(RxReject reason) {
  switch (reason) {
    case RxReject::kErrorFrame: return "error_frame";
    case RxReject::kRemoteFrame: return "remote_frame";
    case RxReject::kNotExtended: return "not_extended";
    case RxReject::kCanFdFrame: return "can_fd_frame";
    case RxReject::kBadLength: return "bad_length";
    case RxReject::kServiceFrame: return "service_frame";
    case RxReject::kServiceNotForUs: return "service_not_for_us";
    case RxReject::kAnonymousFrame: return "anonymous_frame";
    case RxReject::kUnknownDataType: return "unknown_data_type";
    case RxReject::kNoFreeSlot: return "no_free_slot";
    case RxReject::kMissedStart: return "missed_start";
    case RxReject::kWrongToggle: return "wrong_toggle";
    case RxReject::kWrongTransferId: return "wrong_transfer_id";
    case RxReject::kShortFirstFrame: return "short_first_frame";
    case RxReject::kPayloadOverflow: return "payload_overflow";
    case RxReject::kBadCrc: return "bad_crc";
    case RxReject::kCount: break;
  }
  return "unknown";
}

std::uint32_t RxStats::total_rejected() const {
  std::uint32_t n = 0;
  for (std::size_t i = 0; i < kRxRejectCount; ++i)
    if (i != static_cast<std::size_t>(RxReject::kServiceNotForUs)) n += rejected[i];
  return n;
}

template class BasicReceiver<kMaxPayloadBytes>;

}  // namespace quv::dronecan
