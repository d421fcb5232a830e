#include "decoder/av1_decoder.h"

#include "decoder/ycbcr.h"

#if OIC_HAVE_DAV1D
#include <dav1d/dav1d.h>
#include <dlfcn.h>

#include <cerrno>
#include <climits>
#include <cstring>
#include <memory>
#include <string>
#include <variant>
#endif

namespace oic {

#if OIC_HAVE_DAV1D
namespace {

// dav1d is loaded when the first AV1 stream is met, not at start-up: most streams hold PNG or JPEG, and
// linking it would cost every run of oicdec a third of a MiB of RSS (docs/performance.md, start-up).
struct Dav1dApi {
  decltype(&dav1d_default_settings) default_settings;
  decltype(&dav1d_open) open;
  decltype(&dav1d_parse_sequence_header) parse_sequence_header;
  decltype(&dav1d_send_data) send_data;
  decltype(&dav1d_get_picture) get_picture;
  decltype(&dav1d_close) close;
  decltype(&dav1d_picture_unref) picture_unref;
  decltype(&dav1d_data_wrap) data_wrap;
  decltype(&dav1d_data_unref) data_unref;
};

// The library's functions, or why they cannot be had. Loaded once per process and never unloaded.
const std::variant<Dav1dApi, std::string>& LoadedDav1d() {
  static const std::variant<Dav1dApi, std::string> loaded = []() -> std::variant<Dav1dApi, std::string> {
    void* library = dlopen(OIC_DAV1D_SONAME, RTLD_NOW | RTLD_LOCAL);
    if (library == nullptr) {
      const char* why = dlerror();
      return std::string("cannot load " OIC_DAV1D_SONAME ": ") + (why ? why : "unknown reason");
    }
    Dav1dApi api{};
    std::string missing;
    auto find = [&](auto& function, const char* name) {
      void* symbol = dlsym(library, name);
      if (symbol == nullptr) missing = name;
      function = reinterpret_cast<std::remove_reference_t<decltype(function)>>(symbol);
    };
    find(api.default_settings, "dav1d_default_settings");
    find(api.open, "dav1d_open");
    find(api.parse_sequence_header, "dav1d_parse_sequence_header");
    find(api.send_data, "dav1d_send_data");
    find(api.get_picture, "dav1d_get_picture");
    find(api.close, "dav1d_close");
    find(api.picture_unref, "dav1d_picture_unref");
    find(api.data_wrap, "dav1d_data_wrap");
    find(api.data_unref, "dav1d_data_unref");
    if (!missing.empty()) return OIC_DAV1D_SONAME " has no " + missing;
    return api;
  }();
  return loaded;
}

class ContextCloser {
 public:
  explicit ContextCloser(const Dav1dApi* api = nullptr) : api_(api) {}
  void operator()(Dav1dContext* c) const { api_->close(&c); }

 private:
  const Dav1dApi* api_;
};
using Context = std::unique_ptr<Dav1dContext, ContextCloser>;

// A picture dav1d gave us, released with its context still open.
class Picture {
 public:
  explicit Picture(const Dav1dApi& api) : api_(api) { std::memset(&picture_, 0, sizeof picture_); }
  ~Picture() { Reset(); }
  Picture(const Picture&) = delete;
  Picture& operator=(const Picture&) = delete;
  void Reset() {
    if (picture_.data[0] != nullptr) api_.picture_unref(&picture_);
  }
  Dav1dPicture* get() { return &picture_; }
  const Dav1dPicture& operator*() const { return picture_; }
  bool empty() const { return picture_.data[0] == nullptr; }

 private:
  const Dav1dApi& api_;
  Dav1dPicture picture_;
};

Status Dav1dFailure(int code, const char* what) {
  return Corrupt("AV1: ", what, " (dav1d: ", std::strerror(-code), ")");
}

// The sequence header's colour description as this decoder reads it, or why it cannot.
StatusOr<YcbcrPlanes> PlanesFor(const Dav1dSequenceHeader& seq) {
  if (seq.hbd != 0)
    return Corrupt("AV1: ", seq.hbd == 1 ? 10 : 12, "-bit samples (only 8-bit streams are allowed)");
  YcbcrPlanes planes;
  switch (seq.layout) {
    case DAV1D_PIXEL_LAYOUT_I400:
      planes.monochrome = true;
      break;
    case DAV1D_PIXEL_LAYOUT_I420:
      planes.shift_x = planes.shift_y = 1;
      break;
    case DAV1D_PIXEL_LAYOUT_I422:
      planes.shift_x = 1;
      break;
    case DAV1D_PIXEL_LAYOUT_I444:
      break;
  }
  planes.full_range = seq.color_range != 0;
  switch (seq.mtrx) {
    case DAV1D_MC_IDENTITY:
      if (seq.layout != DAV1D_PIXEL_LAYOUT_I444)
        return Corrupt("AV1: identity matrix (RGB) with subsampled chroma");
      planes.matrix = YcbcrMatrix::kIdentity;
      break;
    case DAV1D_MC_BT709:
      planes.matrix = YcbcrMatrix::kBt709;
      break;
    case DAV1D_MC_UNKNOWN:  // as AVIF and JFIF read it
    case DAV1D_MC_BT470BG:
    case DAV1D_MC_BT601:
      planes.matrix = YcbcrMatrix::kBt601;
      break;
    default:
      return Corrupt("AV1: matrix coefficients ", static_cast<int>(seq.mtrx),
                     " (allowed: 0 identity, 1 BT.709, 2 unspecified, 5 and 6 BT.601)");
  }
  return planes;
}

// Checks the OBU framing of the low-overhead format (AV1 §5.3) before dav1d sees the bytes, so that a cut is
// Truncated, trailing bytes are Corrupt and every sequence header's size is within the limit: each OBU has
// obu_has_size_field set and ends inside the stream; the types are 1-7 and 15 (no reserved types, no tile
// list); a temporal delimiter only first. `each_sequence_header` gets every sequence header OBU, its own
// bytes only (header included).
template <typename OnSequenceHeader>
Status CheckObuFraming(std::span<const uint8_t> bytes, OnSequenceHeader each_sequence_header) {
  constexpr int kSequenceHeader = 1, kTemporalDelimiter = 2, kTileList = 8, kPadding = 15;
  size_t at = 0;
  while (at < bytes.size()) {
    const size_t start = at;
    const uint8_t header = bytes[at];
    const int type = (header >> 3) & 15;
    if (header & 0x80) return Corrupt("AV1: OBU at byte ", start, ": forbidden bit set");
    if (!(header & 0x02)) return Corrupt("AV1: OBU at byte ", start, " has no size field");
    at += (header & 0x04) ? 2 : 1;  // the extension byte
    uint64_t size = 0;
    for (int i = 0;; ++i) {
      if (at >= bytes.size()) return Truncated("AV1: the stream ends inside the OBU header at byte ", start);
      if (i == 8) return Corrupt("AV1: OBU at byte ", start, ": size field longer than 8 bytes");
      const uint8_t b = bytes[at++];
      size |= uint64_t{b & 0x7Fu} << (7 * i);
      if (!(b & 0x80)) break;
    }
    if (size > bytes.size() - at) {
      return Truncated("AV1: OBU at byte ", start, " (type ", type, ") holds ", size, " bytes, ",
                       bytes.size() - at, " are left");
    }
    if (type == 0 || (type > kTileList && type != kPadding)) {
      return Corrupt("AV1: OBU at byte ", start, ": reserved type ", type);
    }
    if (type == kTileList)
      return Corrupt("AV1: OBU at byte ", start, ": a tile list (large-scale tile decoding)");
    if (type == kTemporalDelimiter && start != 0) {
      return Corrupt("AV1: a second temporal unit at byte ", start);
    }
    at += size;
    if (type == kSequenceHeader) OIC_RETURN_IF_ERROR(each_sequence_header(bytes.subspan(start, at - start)));
  }
  return Status::Ok();
}

}  // namespace

bool Av1DecodingAvailable() { return std::holds_alternative<Dav1dApi>(LoadedDav1d()); }

StatusOr<DecodedImage> DecodeAv1(std::span<const uint8_t> bytes, uint64_t max_pixels) {
  const auto& loaded = LoadedDav1d();
  if (const auto* why = std::get_if<std::string>(&loaded)) return Unsupported("AV1: ", *why);
  const Dav1dApi& dav1d = std::get<Dav1dApi>(loaded);
  if (bytes.empty()) return Truncated("AV1: empty stream");
  // Every sequence header, not only the first: a later one may allow larger frames or another form.
  bool any_sequence_header = false;
  OIC_RETURN_IF_ERROR(CheckObuFraming(bytes, [&](std::span<const uint8_t> from) -> Status {
    Dav1dSequenceHeader seq;
    if (const int r = dav1d.parse_sequence_header(&seq, from.data(), from.size()); r != 0) {
      return Dav1dFailure(r, "bad sequence header");
    }
    if (uint64_t{static_cast<uint32_t>(seq.max_width)} * static_cast<uint32_t>(seq.max_height) > max_pixels) {
      return LimitExceeded("AV1: a sequence header allows ", seq.max_width, "x", seq.max_height,
                           " pixels, more than the limit of ", max_pixels);
    }
    any_sequence_header = true;
    return PlanesFor(seq).status();
  }));
  if (!any_sequence_header) return Corrupt("AV1: no sequence header");

  Dav1dSettings settings;
  dav1d.default_settings(&settings);
  settings.n_threads = 1;
  settings.max_frame_delay = 1;
  settings.apply_grain = 0;
  settings.all_layers = 0;
  settings.frame_size_limit = static_cast<unsigned>(std::min<uint64_t>(max_pixels, UINT_MAX));
  settings.strict_std_compliance = 1;
  settings.logger.callback = nullptr;
  Dav1dContext* raw = nullptr;
  if (const int r = dav1d.open(&raw, &settings); r < 0) return Dav1dFailure(r, "cannot open the decoder");
  const Context context(raw, ContextCloser(&dav1d));

  Dav1dData data;
  std::memset(&data, 0, sizeof data);
  // The bytes outlive the decode: nothing for dav1d to free.
  if (const int r = dav1d.data_wrap(
          &data, bytes.data(), bytes.size(), [](const uint8_t*, void*) {}, nullptr);
      r < 0) {
    return Dav1dFailure(r, "cannot take the data");
  }
  Picture picture(dav1d), extra(dav1d);
  // Take every picture the data makes: sending stops (EAGAIN) while a picture waits to be taken.
  auto take = [&]() -> Status {
    while (true) {
      Picture& into = picture.empty() ? picture : extra;
      const int r = dav1d.get_picture(context.get(), into.get());
      if (r == DAV1D_ERR(EAGAIN)) return Status::Ok();
      if (r < 0) return Dav1dFailure(r, "bad frame");
      if (&into == &extra) return Corrupt("AV1: more than one frame");
    }
  };
  while (data.sz > 0) {
    const int r = dav1d.send_data(context.get(), &data);
    if (r < 0 && r != DAV1D_ERR(EAGAIN)) {
      dav1d.data_unref(&data);
      // dav1d's frame_size_limit: a frame larger than its sequence header's maximum.
      if (r == DAV1D_ERR(ERANGE)) return LimitExceeded("AV1: a frame of more than ", max_pixels, " pixels");
      return Dav1dFailure(r, "bad data");
    }
    if (const Status s = take(); !s.ok()) {
      dav1d.data_unref(&data);
      return s;
    }
  }
  OIC_RETURN_IF_ERROR(take());
  if (picture.empty()) return Truncated("AV1: the stream ends before a whole frame");

  const Dav1dPicture& p = *picture;
  if (p.p.bpc != 8) return Corrupt("AV1: ", p.p.bpc, "-bit samples (only 8-bit streams are allowed)");
  // The frame's own sequence header (one of those checked above) says how to read its planes.
  if (p.seq_hdr == nullptr) return Corrupt("AV1: a frame without its sequence header");
  OIC_ASSIGN_OR_RETURN(YcbcrPlanes planes, PlanesFor(*p.seq_hdr));
  if (p.p.w <= 0 || p.p.h <= 0) return Corrupt("AV1: empty frame");
  DecodedImage image;
  image.width = static_cast<uint32_t>(p.p.w);
  image.height = static_cast<uint32_t>(p.p.h);
  if (uint64_t{image.width} * image.height > max_pixels) {
    return LimitExceeded("AV1: a ", image.width, "x", image.height, " frame, more than the limit of ",
                         max_pixels, " pixels");
  }
  planes.width = image.width;
  planes.height = image.height;
  for (int i = 0; i < 3; ++i) {
    planes.plane[i] = static_cast<const uint8_t*>(p.data[i]);
    planes.stride[i] = p.stride[i == 0 ? 0 : 1];
  }
  std::vector<uint8_t> rgb(size_t{3} * image.width * image.height);
  YcbcrToRgb(planes, rgb);
  if (planes.monochrome) {
    image.channels = 1;
    image.pixels.resize(size_t{image.width} * image.height);
    for (size_t i = 0; i < image.pixels.size(); ++i) image.pixels[i] = rgb[3 * i];
  } else {
    image.channels = 3;
    image.pixels = std::move(rgb);
  }
  return image;
}

#else

bool Av1DecodingAvailable() { return false; }

StatusOr<DecodedImage> DecodeAv1(std::span<const uint8_t>, uint64_t) {
  return Unsupported("AV1: this build of oic has no AV1 decoder (configured with OIC_WITH_AV1=OFF)");
}

#endif

}  // namespace oic
