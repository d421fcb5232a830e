#include "decoder/range_decoder.h"

namespace oic {

Status RangeDecoder::Close() const {
  failure_seen_ = Failed();
  if (position_ > data_.size()) {
    return Truncated("range-coded stream of ", data_.size(), " bytes ended ", position_ - data_.size(),
                     " bytes early");
  }
  if (out_of_interval_) return Corrupt("range-coded stream: a code value outside the coding interval");
  if (position_ < data_.size()) {
    return Corrupt("range-coded stream: ", data_.size() - position_, " trailing bytes after the ", position_,
                   " bytes coded");
  }
  return Status::Ok();
}

}  // namespace oic
