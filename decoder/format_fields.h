// Sizes and offsets from the field lists (VisitHeaderFields and friends in decoder/container.h), as libjxl's
// fields.h visitors do: the list that reads and writes a record also measures it, so no size or offset of the
// format is kept by hand. Everything here works in constant expressions.
#pragma once

#include <cstdint>

namespace oic {

// Where a field lies in its record, and how many bytes it takes.
struct FieldPlace {
  uint64_t offset = 0;
  uint64_t size = 0;
};

namespace format_internal {

// Sums the stored size of every field; with a target, also notes where that field starts.
class FieldMeasurer {
 public:
  constexpr explicit FieldMeasurer(const void* target = nullptr) : target_(target) {}
  constexpr void U8(const uint8_t& v) { Field(&v, 1); }
  constexpr void U16(const uint16_t& v) { Field(&v, 2); }
  constexpr void U32(const uint32_t& v) { Field(&v, 4); }
  constexpr void U64(const uint64_t& v) { Field(&v, 8); }
  constexpr void F32(const float& v) { Field(&v, 4); }
  constexpr void F64(const double& v) { Field(&v, 8); }
  constexpr void Bool(const bool& v) { Field(&v, 1); }  // one byte, 0 or 1

  constexpr uint64_t size() const { return size_; }
  constexpr bool found() const { return found_; }
  constexpr FieldPlace place() const { return place_; }

 private:
  constexpr void Field(const void* field, uint64_t bytes) {
    if (field == target_ && !found_) {
      found_ = true;
      place_ = {size_, bytes};
    }
    size_ += bytes;
  }
  const void* target_;
  uint64_t size_ = 0;
  bool found_ = false;
  FieldPlace place_;
};

// Not constexpr: reaching it in a constant evaluation is a compile error.
inline void FieldNotInList() {}

}  // namespace format_internal

// The stored size of Record: the sum of its fields in `visit` (a field list).
template <class Record, class Visit>
consteval uint64_t RecordSize(Visit visit) {
  Record record{};
  format_internal::FieldMeasurer measurer;
  visit(measurer, record);
  return measurer.size();
}

// The place of the field that `select` returns a reference to, e.g.
// FieldPlaceOf<Header>(VisitHeaderFields, [](auto& h) -> auto& { return h.image_count; }). A field the list
// does not visit fails to compile.
template <class Record, class Visit, class Select>
consteval FieldPlace FieldPlaceOf(Visit visit, Select select) {
  Record record{};
  format_internal::FieldMeasurer measurer(&select(record));
  visit(measurer, record);
  if (!measurer.found()) format_internal::FieldNotInList();
  return measurer.place();
}

}  // namespace oic
