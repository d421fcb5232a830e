#include "tools/cloud_metrics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <utility>

#include "decoder/parallel_for.h"
#include "decoder/radix_sort.h"

namespace oic {
namespace {

using Coords = std::array<int32_t, 3>;

constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();
// Work is split into pieces of this many voxels or points whatever the thread count, and their sums added in
// order, so that the results do not depend on the threads.
constexpr size_t kPiece = size_t{1} << 15;

// Spreads the low 21 bits of v so that bit k lands at bit 3k, and back (decoder/morton.h's, for 21 bits).
uint64_t Spread21(uint64_t v) {
  v &= 0x1FFFFF;
  v = (v | v << 32) & 0x1F00000000FFFFull;
  v = (v | v << 16) & 0x1F0000FF0000FFull;
  v = (v | v << 8) & 0x100F00F00F00F00Full;
  v = (v | v << 4) & 0x10C30C30C30C30C3ull;
  v = (v | v << 2) & 0x1249249249249249ull;
  return v;
}
uint32_t Compact21(uint64_t v) {
  v &= 0x1249249249249249ull;
  v = (v ^ (v >> 2)) & 0x10C30C30C30C30C3ull;
  v = (v ^ (v >> 4)) & 0x100F00F00F00F00Full;
  v = (v ^ (v >> 8)) & 0x1F0000FF0000FFull;
  v = (v ^ (v >> 16)) & 0x1F00000000FFFFull;
  v = (v ^ (v >> 32)) & 0x1FFFFF;
  return static_cast<uint32_t>(v);
}

// Voxel keys: the Morton codes of the voxels above a corner shared by both clouds, so that both clouds' keys
// compare, in as few bits as the clouds need. The corner is the origin unless a coordinate is negative, so a
// cloud in octree order (Bvo::ToVoxels, oicdec's PLY) is already in key order and needs no sort.
class KeySpace {
 public:
  KeySpace(const VoxelCloud& a, const VoxelCloud& b) {
    Coords hi = a.points[0];
    for (const VoxelCloud* cloud : {&a, &b}) {
      for (const Coords& p : cloud->points) {
        for (int k = 0; k < 3; ++k) {
          lo_[k] = std::min(lo_[k], p[k]);
          hi[k] = std::max(hi[k], p[k]);
        }
      }
    }
    int64_t extent = 0;
    for (int k = 0; k < 3; ++k) extent = std::max(extent, int64_t{hi[k]} - lo_[k]);
    int bits = 0;
    while ((int64_t{1} << bits) <= extent) ++bits;
    bits_ = 3 * bits;
  }

  int bits() const { return bits_; }
  uint64_t Key(const Coords& p) const {
    uint64_t key = 0;
    for (int k = 0; k < 3; ++k) key |= Spread21(static_cast<uint64_t>(int64_t{p[k]} - lo_[k])) << k;
    return key;
  }
  Coords CoordsOf(uint64_t key) const {
    Coords p;
    for (int k = 0; k < 3; ++k) p[k] = static_cast<int32_t>(lo_[k] + int64_t{Compact21(key >> k)});
    return p;
  }

 private:
  Coords lo_{0, 0, 0};
  int bits_ = 0;
};

// A cloud by voxel: its points sorted by voxel (a stable radix sort, so the order is the same on every run),
// and each distinct voxel's key (ascending), point count and colour sum.
struct VoxelGroups {
  struct Point {
    uint64_t key;
    uint32_t index;  // into the cloud
    uint32_t voxel;  // into the voxels below
  };
  std::vector<Point> points;
  std::vector<uint64_t> keys;
  std::vector<uint32_t> counts;
  std::vector<std::array<uint64_t, 3>> colour_sums;  // empty without colour

  size_t size() const { return keys.size(); }
};

VoxelGroups GroupByVoxel(const VoxelCloud& cloud, const KeySpace& space) {
  VoxelGroups groups;
  groups.points.resize(cloud.points.size());
  for (size_t i = 0; i < cloud.points.size(); ++i)
    groups.points[i] = {space.Key(cloud.points[i]), static_cast<uint32_t>(i), 0};
  auto key_of = [](const VoxelGroups::Point& p) { return p.key; };
  if (!std::is_sorted(
          groups.points.begin(), groups.points.end(),
          [](const VoxelGroups::Point& x, const VoxelGroups::Point& y) { return x.key < y.key; })) {
    RadixSortBy(groups.points, space.bits(), key_of);
  }
  const bool colour = !cloud.colours.empty();
  for (VoxelGroups::Point& p : groups.points) {
    if (groups.keys.empty() || groups.keys.back() != p.key) {
      groups.keys.push_back(p.key);
      groups.counts.push_back(0);
      if (colour) groups.colour_sums.push_back({0, 0, 0});
    }
    p.voxel = static_cast<uint32_t>(groups.keys.size() - 1);
    ++groups.counts.back();
    if (colour) {
      for (int c = 0; c < 3; ++c) groups.colour_sums.back()[c] += cloud.colours[p.index][c];
    }
  }
  return groups;
}

// For each voxel of a, the same voxel of b (kNone when b does not have it), and the other way: a merge of the
// two ascending key lists.
void MatchVoxels(const VoxelGroups& a, const VoxelGroups& b, std::vector<uint32_t>* a_in_b,
                 std::vector<uint32_t>* b_in_a) {
  a_in_b->assign(a.size(), kNone);
  b_in_a->assign(b.size(), kNone);
  size_t j = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    while (j < b.size() && b.keys[j] < a.keys[i]) ++j;
    if (j < b.size() && b.keys[j] == a.keys[i]) {
      (*a_in_b)[i] = static_cast<uint32_t>(j);
      (*b_in_a)[j] = static_cast<uint32_t>(i);
    }
  }
}

// Exact nearest voxels: a k-d tree over a cloud's voxels, split at the median of the longest side, kept as an
// implicit heap (node k's children are 2k + 1 and 2k + 2, each the half of its range), so only the splits
// are stored beside the voxels. A search keeps the squared distance from the query to the cell it is in
// (Arya and Mount's incremental distance) and enters a cell only when that is no more than the best distance
// yet, so every voxel at the nearest distance is found, not only one.
class VoxelKdTree {
 public:
  VoxelKdTree(const std::vector<uint64_t>& keys, const KeySpace& space) : entries_(keys.size()) {
    for (size_t i = 0; i < keys.size(); ++i)
      entries_[i] = {space.CoordsOf(keys[i]), static_cast<uint32_t>(i)};
    size_t levels = 0;
    for (size_t size = keys.size(); size > kLeaf; size = (size + 1) / 2) ++levels;
    splits_.resize((size_t{1} << levels) - 1);
  }

  // Splits every node, level by level while there are few of them, then each subtree as a task. The result
  // is the same whatever the threads: each node's split depends on its own range only.
  Status Build(unsigned threads) {
    struct Range {
      size_t node, begin, end;
    };
    std::vector<Range> level = {{0, 0, entries_.size()}};
    while (!level.empty() && level.size() < kSubtrees) {
      std::vector<size_t> mids(level.size());
      OIC_RETURN_IF_ERROR(ParallelFor(level.size(), threads, [&](size_t i, size_t) {
        mids[i] = SplitRange(level[i].node, level[i].begin, level[i].end);
      }));
      std::vector<Range> next;
      for (size_t i = 0; i < level.size(); ++i) {
        if (mids[i] == kNoSplit) continue;
        next.push_back({2 * level[i].node + 1, level[i].begin, mids[i]});
        next.push_back({2 * level[i].node + 2, mids[i], level[i].end});
      }
      level = std::move(next);
    }
    return ParallelFor(level.size(), threads,
                       [&](size_t i, size_t) { BuildSubtree(level[i].node, level[i].begin, level[i].end); });
  }

  // The squared distance from q to its nearest voxels, whose ids go to *ties.
  int64_t Nearest(const Coords& q, std::vector<uint32_t>* ties) const {
    Query query{q, {0, 0, 0}, 0, std::numeric_limits<int64_t>::max(), ties};
    ties->clear();
    Search(0, 0, entries_.size(), query);
    return query.best;
  }

 private:
  static constexpr size_t kLeaf = 16;
  static constexpr size_t kSubtrees = 64;  // tasks enough to keep every thread busy to the end
  static constexpr size_t kNoSplit = std::numeric_limits<size_t>::max();

  struct Entry {
    Coords p;
    uint32_t id;
  };
  // The lower half of a node's range holds coordinates up to `value` on `axis`, the upper half from it. (The
  // value is kept: building the halves moves other voxels to the middle of the range.)
  struct Split {
    int32_t value;
    uint8_t axis;
  };
  struct Query {
    Coords q;
    std::array<int64_t, 3> offset;  // per axis, the distance from q to the current cell
    int64_t cell_distance;          // the sum of the offsets' squares
    int64_t best;
    std::vector<uint32_t>* ties;
  };

  void BuildSubtree(size_t node, size_t begin, size_t end) {
    const size_t mid = SplitRange(node, begin, end);
    if (mid == kNoSplit) return;
    BuildSubtree(2 * node + 1, begin, mid);
    BuildSubtree(2 * node + 2, mid, end);
  }

  // Splits the node's range at its median along its longest side; returns the middle, or kNoSplit for a leaf.
  size_t SplitRange(size_t node, size_t begin, size_t end) {
    if (end - begin <= kLeaf) return kNoSplit;
    Coords lo = entries_[begin].p, hi = lo;
    for (size_t i = begin + 1; i < end; ++i) {
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::min(lo[a], entries_[i].p[a]);
        hi[a] = std::max(hi[a], entries_[i].p[a]);
      }
    }
    int axis = 0;
    for (int a = 1; a < 3; ++a) {
      if (int64_t{hi[a]} - lo[a] > int64_t{hi[axis]} - lo[axis]) axis = a;
    }
    const size_t mid = begin + (end - begin) / 2;
    std::nth_element(entries_.begin() + static_cast<std::ptrdiff_t>(begin),
                     entries_.begin() + static_cast<std::ptrdiff_t>(mid),
                     entries_.begin() + static_cast<std::ptrdiff_t>(end),
                     [axis](const Entry& x, const Entry& y) { return x.p[axis] < y.p[axis]; });
    splits_[node] = {entries_[mid].p[axis], static_cast<uint8_t>(axis)};
    return mid;
  }

  void Search(size_t node, size_t begin, size_t end, Query& query) const {
    if (end - begin <= kLeaf) {
      for (size_t i = begin; i < end; ++i) {
        int64_t d2 = 0;
        for (int a = 0; a < 3; ++a) {
          const int64_t d = int64_t{entries_[i].p[a]} - query.q[a];
          d2 += d * d;
        }
        if (d2 < query.best) {
          query.best = d2;
          query.ties->clear();
        }
        if (d2 == query.best) query.ties->push_back(entries_[i].id);
      }
      return;
    }
    const int axis = splits_[node].axis;
    const size_t mid = begin + (end - begin) / 2;
    const int64_t diff = int64_t{query.q[axis]} - splits_[node].value;
    const bool below = diff < 0;
    if (below) {
      Search(2 * node + 1, begin, mid, query);
    } else {
      Search(2 * node + 2, mid, end, query);
    }
    const int64_t old = query.offset[axis];
    const int64_t far_distance = query.cell_distance - old * old + diff * diff;
    if (far_distance > query.best) return;
    query.offset[axis] = below ? -diff : diff;
    query.cell_distance = far_distance;
    if (below) {
      Search(2 * node + 2, mid, end, query);
    } else {
      Search(2 * node + 1, begin, mid, query);
    }
    query.offset[axis] = old;
    query.cell_distance = far_distance - diff * diff + old * old;
  }

  std::vector<Entry> entries_;
  std::vector<Split> splits_;
};

std::array<double, 3> Bt709(double r, double g, double b) {
  const double y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
  return {y, (b - y) / 1.8556 + 128, (r - y) / 1.5748 + 128};
}

// One direction, a -> b: for every point of a, b's nearest voxels.
struct DirectionSums {
  double d1 = 0;                   // squared distances
  std::array<double, 3> colour{};  // squared Y', Cb, Cr differences
  uint64_t exact = 0;              // points whose own voxel is in b with exactly their colour
  uint64_t unmatched = 0;          // voxels of a that b does not have
};

// `match`: MatchVoxels' list for a's voxels.
StatusOr<DirectionSums> Direction(const VoxelCloud& a_cloud, const VoxelGroups& a, const VoxelGroups& b,
                                  const std::vector<uint32_t>& match, const KeySpace& space, bool colour,
                                  unsigned threads) {
  DirectionSums total;
  total.unmatched = static_cast<uint64_t>(std::count(match.begin(), match.end(), kNone));
  // The tree only when some voxel has no twin: a lossless geometry never builds one.
  std::optional<VoxelKdTree> tree;
  if (total.unmatched > 0) {
    tree.emplace(b.keys, space);
    OIC_RETURN_IF_ERROR(tree->Build(threads));
  }

  const size_t voxels = a.size();
  const size_t voxel_pieces = (voxels + kPiece - 1) / kPiece;
  std::vector<DirectionSums> sums(voxel_pieces);
  // b's colour as each voxel of a sees it: the mean of the points of b's nearest voxels.
  std::vector<std::array<double, 3>> seen(colour ? voxels : 0);
  std::vector<std::vector<uint32_t>> ties(ParallelWorkers(voxel_pieces, threads));
  OIC_RETURN_IF_ERROR(ParallelFor(voxel_pieces, threads, [&](size_t piece, size_t worker) {
    const size_t end = std::min(voxels, (piece + 1) * kPiece);
    std::vector<uint32_t>& nearest = ties[worker];
    for (size_t v = piece * kPiece; v < end; ++v) {
      if (match[v] != kNone) {
        if (!colour) continue;
        nearest.assign(1, match[v]);
      } else {
        const int64_t d2 = tree->Nearest(space.CoordsOf(a.keys[v]), &nearest);
        sums[piece].d1 += static_cast<double>(d2) * a.counts[v];
      }
      if (!colour) continue;
      std::array<uint64_t, 3> sum{};
      uint64_t count = 0;
      for (const uint32_t id : nearest) {
        for (int c = 0; c < 3; ++c) sum[c] += b.colour_sums[id][c];
        count += b.counts[id];
      }
      for (int c = 0; c < 3; ++c) seen[v][c] = static_cast<double>(sum[c]) / static_cast<double>(count);
    }
  }));
  for (const DirectionSums& s : sums) total.d1 += s.d1;
  if (!colour) return total;

  // Each point against what its voxel sees, in voxel order.
  const size_t points = a.points.size();
  const size_t point_pieces = (points + kPiece - 1) / kPiece;
  std::vector<DirectionSums> colour_sums(point_pieces);
  OIC_RETURN_IF_ERROR(ParallelFor(point_pieces, threads, [&](size_t piece, size_t) {
    const size_t end = std::min(points, (piece + 1) * kPiece);
    DirectionSums& s = colour_sums[piece];
    for (size_t i = piece * kPiece; i < end; ++i) {
      const Rgba8& rgb = a_cloud.colours[a.points[i].index];
      const uint32_t v = a.points[i].voxel;
      const std::array<double, 3> own = Bt709(rgb[0], rgb[1], rgb[2]);
      const std::array<double, 3> other = Bt709(seen[v][0], seen[v][1], seen[v][2]);
      for (int c = 0; c < 3; ++c) s.colour[c] += (own[c] - other[c]) * (own[c] - other[c]);
      if (const uint32_t m = match[v]; m != kNone) {
        bool same = true;
        for (int c = 0; c < 3; ++c) same = same && b.colour_sums[m][c] == uint64_t{rgb[c]} * b.counts[m];
        s.exact += same;
      }
    }
  }));
  for (const DirectionSums& s : colour_sums) {
    for (int c = 0; c < 3; ++c) total.colour[c] += s.colour[c];
    total.exact += s.exact;
  }
  return total;
}

Status CheckCloud(const VoxelCloud& cloud, const char* name) {
  if (cloud.points.empty()) return InvalidArgument("the ", name, " cloud has no points");
  if (cloud.points.size() >= kNone)
    return LimitExceeded("the ", name, " cloud has too many points to compare");
  if (!cloud.colours.empty() && cloud.colours.size() != cloud.points.size()) {
    return InvalidArgument("the ", name, " cloud has ", cloud.points.size(), " points but ",
                           cloud.colours.size(), " colours");
  }
  for (size_t i = 0; i < cloud.points.size(); ++i) {
    for (int a = 0; a < 3; ++a) {
      if (cloud.points[i][a] < -kCloudCoordinateLimit || cloud.points[i][a] >= kCloudCoordinateLimit) {
        return InvalidArgument("point ", i, " of the ", name, " cloud lies at voxel (", cloud.points[i][0],
                               ", ", cloud.points[i][1], ", ", cloud.points[i][2], "), beyond the ",
                               kCloudCoordinateLimit, " voxels a comparison reaches");
      }
    }
  }
  return Status::Ok();
}

// A model-space point's voxel index, or an error naming the point when it is beyond the limit.
Status CheckIndex(double v, size_t i, const std::array<double, 3>& p) {
  if (v >= -kCloudCoordinateLimit && v < kCloudCoordinateLimit) return Status::Ok();  // also false for NaN
  return InvalidArgument("point ", i, " (", p[0], ", ", p[1], ", ", p[2], ") lies more than ",
                         kCloudCoordinateLimit, " voxels from the cube");
}

std::string Decibels(double psnr) {
  if (std::isinf(psnr)) return psnr > 0 ? "inf" : "-inf";
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", psnr);
  return text;
}

}  // namespace

StatusOr<VoxelCloud> VoxelizeReference(std::span<const std::array<double, 3>> positions,
                                       std::span<const Rgba8> colours, const CubeMapping& mapping,
                                       uint32_t resolution) {
  if (!colours.empty() && colours.size() != positions.size()) {
    return InvalidArgument(positions.size(), " points but ", colours.size(), " colours");
  }
  if (!(mapping.scale > 0) || resolution == 0) return InvalidArgument("the cube mapping is empty");
  const double inverse_scale = 1.0 / mapping.scale;
  const double top = static_cast<double>(resolution - 1);
  VoxelCloud cloud;
  cloud.points.resize(positions.size());
  for (size_t i = 0; i < positions.size(); ++i) {
    const std::array<double, 3>& p = positions[i];
    for (int a = 0; a < 3; ++a) {
      double v = std::floor((p[a] - mapping.origin[a]) * inverse_scale);
      if (v >= -1.0 && v <= top + 1.0) v = std::clamp(v, 0.0, top);
      OIC_RETURN_IF_ERROR(CheckIndex(v, i, p));
      cloud.points[i][a] = static_cast<int32_t>(v);
    }
  }
  cloud.colours.assign(colours.begin(), colours.end());
  return cloud;
}

StatusOr<VoxelCloud> RoundToVoxels(std::span<const std::array<double, 3>> positions,
                                   std::span<const Rgba8> colours) {
  if (!colours.empty() && colours.size() != positions.size()) {
    return InvalidArgument(positions.size(), " points but ", colours.size(), " colours");
  }
  VoxelCloud cloud;
  cloud.points.resize(positions.size());
  for (size_t i = 0; i < positions.size(); ++i) {
    for (int a = 0; a < 3; ++a) {
      const double v = std::round(positions[i][a]);
      OIC_RETURN_IF_ERROR(CheckIndex(v, i, positions[i]));
      cloud.points[i][a] = static_cast<int32_t>(v);
    }
  }
  cloud.colours.assign(colours.begin(), colours.end());
  return cloud;
}

double D1Psnr(double mse, double peak) {
  if (mse == 0) return std::numeric_limits<double>::infinity();
  return 10 * std::log10(3 * peak * peak / mse);
}

double ColourPsnr(double mse) {
  if (mse == 0) return std::numeric_limits<double>::infinity();
  return 10 * std::log10(255.0 * 255.0 / mse);
}

StatusOr<CloudComparison> CompareClouds(const VoxelCloud& reference, const VoxelCloud& decoded,
                                        const CloudCompareOptions& options) {
  OIC_RETURN_IF_ERROR(CheckCloud(reference, "reference"));
  OIC_RETURN_IF_ERROR(CheckCloud(decoded, "decoded"));
  if (!(options.peak > 0)) return InvalidArgument("the peak must be positive, not ", options.peak);
  const unsigned threads = ResolveThreads(options.threads);
  CloudComparison result;
  result.peak = options.peak;
  result.reference_colour = !reference.colours.empty();
  result.decoded_colour = !decoded.colours.empty();
  const bool colour = result.colour();

  const KeySpace space(reference, decoded);
  const VoxelGroups a = GroupByVoxel(reference, space), b = GroupByVoxel(decoded, space);
  std::vector<uint32_t> a_in_b, b_in_a;
  MatchVoxels(a, b, &a_in_b, &b_in_a);
  OIC_ASSIGN_OR_RETURN(const DirectionSums forward,
                       Direction(reference, a, b, a_in_b, space, colour, threads));
  OIC_ASSIGN_OR_RETURN(const DirectionSums backward,
                       Direction(decoded, b, a, b_in_a, space, colour, threads));

  result.reference_points = reference.points.size();
  result.reference_voxels = a.size();
  result.decoded_points = decoded.points.size();
  result.decoded_voxels = b.size();
  result.missing = forward.unmatched;
  result.extra = backward.unmatched;
  const double na = static_cast<double>(result.reference_points),
               nb = static_cast<double>(result.decoded_points);
  result.d1_mse_reference = forward.d1 / na;
  result.d1_mse_decoded = backward.d1 / nb;
  result.d1_mse = std::max(result.d1_mse_reference, result.d1_mse_decoded);
  if (colour) {
    for (int c = 0; c < 3; ++c) {
      result.colour_mse_reference[c] = forward.colour[c] / na;
      result.colour_mse_decoded[c] = backward.colour[c] / nb;
      result.colour_mse[c] = std::max(result.colour_mse_reference[c], result.colour_mse_decoded[c]);
    }
    result.exact_points = forward.exact;
  }
  return result;
}

uint64_t EstimateCompareBytes(uint64_t reference_points, uint64_t decoded_points) {
  // Per point at most: its sorted entry (16) and the sort's scratch (16), and per voxel its key (8), count
  // (4), colour sum (24), twin (4), the other side's colour (24), a k-d tree entry (16) and split (2).
  constexpr uint64_t kBytesPerPoint = 114;
  return (reference_points + decoded_points) * kBytesPerPoint;
}

std::string FormatComparison(const CloudComparison& c, const std::string& decoded_without_colour) {
  char peak[32];
  std::snprintf(peak, sizeof peak, "%.15g", c.peak);
  std::string text = StrCat("geometry: ", c.missing, " missing, ", c.extra, " extra, D1 PSNR ",
                            Decibels(D1Psnr(c.d1_mse, c.peak)), " dB (peak ", peak, ")\n");
  if (!c.colour()) {
    return StrCat(text, "colour: not compared (",
                  !c.reference_colour ? std::string("the reference has no colour") : decoded_without_colour,
                  ")\n");
  }
  char exact[32];
  std::snprintf(exact, sizeof exact, "%.2f",
                100.0 * static_cast<double>(c.exact_points) / static_cast<double>(c.reference_points));
  return StrCat(text, "colour: Y-PSNR ", Decibels(ColourPsnr(c.colour_mse[0])), " dB, U-PSNR ",
                Decibels(ColourPsnr(c.colour_mse[1])), " dB, V-PSNR ", Decibels(ColourPsnr(c.colour_mse[2])),
                " dB (BT.709, symmetric)\n", "exact: ", exact, " % of reference points\n");
}

}  // namespace oic
