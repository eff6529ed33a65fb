// The tools' receiver (kLargeMaxPayloadBytes, config.hpp), in its own object file so that an image
// that only uses Receiver links none of it.
#include "quv/dronecan/receiver_impl.hpp"

namespace quv::dronecan {

template class BasicReceiver<kLargeMaxPayloadBytes>;

}  // namespace quv::dronecan
