#include "decoder/bvo.h"

#include <algorithm>
#include <bit>

#include "decoder/morton.h"
#include "decoder/radix_sort.h"

namespace oic {

int DepthForResolution(uint32_t resolution) {
  if (resolution <= 1) return 0;
  return std::bit_width(resolution - 1);  // ceil(log2 R)
}

Status CheckResolution(uint32_t resolution) {
  if (resolution < 1 || resolution > kMaxResolution) {
    return InvalidArgument("octreeResolution ", resolution, " is outside [1, ", kMaxResolution, "]");
  }
  return Status::Ok();
}

void RadixSortKeys(std::vector<uint64_t>& keys, int significant_bits) {
  if (keys.size() < 256) {
    std::sort(keys.begin(), keys.end());
    return;
  }
  RadixSortBy(keys, significant_bits, [](uint64_t key) { return key; });
}

StatusOr<std::vector<uint64_t>> ValidateNodeBytes(uint32_t resolution, std::span<const uint8_t> nodes,
                                                  uint64_t max_voxels) {
  OIC_RETURN_IF_ERROR(CheckResolution(resolution));
  const int depth = DepthForResolution(resolution);
  std::vector<uint64_t> counts(depth + 1, 0);
  if (nodes.empty()) return counts;  // the empty octree
  if (depth == 0)
    return Corrupt("a depth-0 octree (R = 1) has no node bytes, but ", nodes.size(), " were given");

  const bool clipped = resolution != (1u << depth);
  // For a clipped cube, the minimum corner of each node of the current level (its Morton prefix). Levels
  // never shrink, so checking each level's count against max_voxels first bounds this by max_voxels.
  std::vector<uint64_t> prefixes, next_prefixes;
  if (clipped) prefixes.push_back(0);

  counts[0] = 1;
  size_t offset = 0;
  for (int level = 0; level < depth; ++level) {
    const uint64_t count = counts[level];
    if (count > nodes.size() - offset) {
      return Corrupt("node bytes end inside level ", level, ": it needs ", count, " bytes, ",
                     nodes.size() - offset, " are left (byte offset ", offset, ")");
    }
    const std::span<const uint8_t> bytes = nodes.subspan(offset, count);
    uint64_t children = 0;
    for (uint64_t j = 0; j < count; ++j) {
      if (bytes[j] == 0) {
        return Corrupt("node byte ", offset + j, " (level ", level, ") is zero: a node with no children");
      }
      children += std::popcount(bytes[j]);
    }
    if (children > max_voxels) {
      return Corrupt("level ", level + 1, " has ", children, " nodes, more than the ", max_voxels,
                     " voxels the stream declares");
    }
    if (clipped) {
      const int child_shift = depth - level - 1;  // log2 of a child's side in voxels
      const bool keep = level + 1 < depth;        // the last level's prefixes are not needed
      if (keep) next_prefixes.reserve(children);
      for (uint64_t j = 0; j < count; ++j) {
        for (int c = 0; c < 8; ++c) {
          if (!(bytes[j] & (1u << c))) continue;
          const uint64_t child = (prefixes[j] << 3) | static_cast<uint64_t>(c);
          uint32_t x, y, z;
          MortonDecode(child, x, y, z);
          const uint64_t limit = resolution;
          if ((uint64_t{x} << child_shift) >= limit || (uint64_t{y} << child_shift) >= limit ||
              (uint64_t{z} << child_shift) >= limit) {
            return Corrupt("node byte ", offset + j, " (level ", level, ") marks child ", c,
                           " outside the cube of side ", resolution);
          }
          if (keep) next_prefixes.push_back(child);
        }
      }
      prefixes.swap(next_prefixes);
      next_prefixes.clear();
    }
    offset += count;
    counts[level + 1] = children;
  }
  if (offset != nodes.size()) {
    return Corrupt(nodes.size() - offset, " node bytes follow the last level (byte offset ", offset, ")");
  }
  return counts;
}

StatusOr<Bvo> Bvo::FromVoxels(uint32_t resolution, std::span<const Voxel> voxels) {
  OIC_RETURN_IF_ERROR(CheckResolution(resolution));
  std::vector<uint64_t> codes(voxels.size());
  for (size_t i = 0; i < voxels.size(); ++i) {
    const Voxel& v = voxels[i];
    if (v.x >= resolution || v.y >= resolution || v.z >= resolution) {
      return InvalidArgument("voxel ", i, " (", v.x, ", ", v.y, ", ", v.z, ") is outside [0, ", resolution,
                             ")^3");
    }
    codes[i] = MortonEncode(v.x, v.y, v.z);
  }
  return FromMortonCodes(resolution, std::move(codes));
}

StatusOr<Bvo> Bvo::FromMortonCodes(uint32_t resolution, std::vector<uint64_t> codes) {
  OIC_RETURN_IF_ERROR(CheckResolution(resolution));
  const int depth = DepthForResolution(resolution);
  for (size_t i = 0; i < codes.size(); ++i) {
    uint32_t x, y, z;
    MortonDecode(codes[i], x, y, z);
    if ((codes[i] >> (3 * kMaxDepth)) != 0 || x >= resolution || y >= resolution || z >= resolution) {
      return InvalidArgument("Morton code ", i, " is outside the cube of side ", resolution);
    }
  }
  RadixSortKeys(codes, 3 * depth);
  codes.erase(std::unique(codes.begin(), codes.end()), codes.end());

  Bvo bvo;
  bvo.resolution_ = resolution;
  bvo.depth_ = depth;
  bvo.level_counts_.assign(depth + 1, 0);
  bvo.level_counts_[depth] = codes.size();
  if (codes.empty()) return bvo;

  // Level by level from the leaves up: each run of codes sharing a parent prefix makes one parent byte.
  // Breadth-first order within a level is ascending prefix order, which the sort already gives.
  std::vector<std::vector<uint8_t>> level_bytes(depth);
  for (int level = depth - 1; level >= 0; --level) {
    std::vector<uint8_t>& bytes = level_bytes[level];
    size_t parents = 0;
    for (size_t i = 0; i < codes.size();) {
      const uint64_t parent = codes[i] >> 3;
      uint8_t byte = 0;
      for (; i < codes.size() && (codes[i] >> 3) == parent; ++i)
        byte |= static_cast<uint8_t>(1u << (codes[i] & 7));
      bytes.push_back(byte);
      codes[parents++] = parent;  // in place: the write index never passes the read index
    }
    codes.resize(parents);
    bvo.level_counts_[level] = parents;
  }
  size_t total = 0;
  for (const auto& bytes : level_bytes) total += bytes.size();
  bvo.nodes_.reserve(total);
  for (const auto& bytes : level_bytes) bvo.nodes_.insert(bvo.nodes_.end(), bytes.begin(), bytes.end());
  return bvo;
}

StatusOr<Bvo> Bvo::FromNodeBytes(uint32_t resolution, std::vector<uint8_t> nodes, uint64_t voxel_count) {
  OIC_ASSIGN_OR_RETURN(std::vector<uint64_t> counts, ValidateNodeBytes(resolution, nodes, voxel_count));
  const int depth = DepthForResolution(resolution);
  if (depth == 0) {
    if (voxel_count > 1) return Corrupt("a depth-0 octree holds at most one voxel, not ", voxel_count);
    counts[0] = voxel_count;
  } else if (counts[depth] != voxel_count) {
    return Corrupt("the node bytes mark ", counts[depth], " voxels, the stream says ", voxel_count);
  }
  Bvo bvo;
  bvo.resolution_ = resolution;
  bvo.depth_ = depth;
  bvo.nodes_ = std::move(nodes);
  bvo.level_counts_ = std::move(counts);
  return bvo;
}

std::span<const uint8_t> Bvo::LevelBytes(int level) const {
  size_t offset = 0;
  for (int k = 0; k < level; ++k) offset += level_counts_[k];
  return std::span<const uint8_t>(nodes_).subspan(offset, level_counts_[level]);
}

namespace {

// Expands the octree level by level down to level `depth`: each node's value becomes its children's,
// child(parent, c) for each set bit c of its byte, in order. The levels' sizes are known, so every array is
// written by index; a set-bit loop instead of a test per child keeps the branches predictable.
template <class T, class Child>
std::vector<T> ExpandLevels(std::span<const uint8_t> nodes, std::span<const uint64_t> level_counts, int depth,
                            T root, Child child) {
  std::vector<T> current = {root}, next;
  size_t offset = 0;
  for (int level = 0; level < depth; ++level) {
    next.resize(level_counts[static_cast<size_t>(level) + 1]);
    size_t j = 0;
    for (const T& parent : current) {
      for (unsigned mask = nodes[offset++]; mask != 0; mask &= mask - 1) {
        next[j++] = child(parent, static_cast<unsigned>(std::countr_zero(mask)));
      }
    }
    current.swap(next);
  }
  return current;
}

}  // namespace

std::vector<uint64_t> Bvo::ToMortonCodes() const {
  if (empty()) return {};
  return ExpandLevels<uint64_t>(nodes_, level_counts_, depth_, 0,
                                [](uint64_t prefix, unsigned c) { return (prefix << 3) | c; });
}

namespace {

Voxel ChildVoxel(const Voxel& v, unsigned c) {
  return {2 * v.x + (c & 1), 2 * v.y + ((c >> 1) & 1), 2 * v.z + (c >> 2)};
}

}  // namespace

std::vector<Voxel> Bvo::ToVoxels() const {
  if (empty()) return {};
  return ExpandLevels<Voxel>(nodes_, level_counts_, depth_, Voxel{}, ChildVoxel);
}

void Bvo::ForEachVoxelChunk(size_t chunk, const std::function<void(std::span<const Voxel>)>& visit) const {
  if (empty()) return;
  if (depth_ == 0) {
    const Voxel root{};
    visit(std::span<const Voxel>(&root, 1));
    return;
  }
  // Depth first, which meets every level's nodes in their breadth-first order (both are Morton order): the
  // children of the next node met at level k start at next[k + 1] in level k + 1. Memory: the chunk and a
  // few words a level, whatever the size of the octree.
  std::array<size_t, 17> level_start{}, next{};
  for (int k = 1; k < depth_; ++k) level_start[k] = level_start[k - 1] + level_counts_[k - 1];
  struct Node {
    Voxel corner;
    int level;
    size_t index;  // in its level
  };
  std::array<Node, 16 * 8> stack;  // at most 8 siblings waiting per level
  size_t top = 0;
  stack[top++] = {Voxel{}, 0, 0};
  chunk = std::max<size_t>(chunk, 8);
  std::vector<Voxel> out(chunk);
  size_t used = 0;
  while (top > 0) {
    const Node node = stack[--top];
    const uint8_t byte = nodes_[level_start[node.level] + node.index];
    if (node.level + 1 == depth_) {
      if (chunk - used < 8) {
        visit(std::span<const Voxel>(out.data(), used));
        used = 0;
      }
      for (unsigned mask = byte; mask != 0; mask &= mask - 1) {
        out[used++] = ChildVoxel(node.corner, static_cast<unsigned>(std::countr_zero(mask)));
      }
      continue;
    }
    // The children go on the stack last first, so that they come off in order.
    const size_t first = next[node.level + 1];
    const int count = std::popcount(byte);
    next[node.level + 1] += static_cast<size_t>(count);
    size_t i = 0;
    for (unsigned mask = byte; mask != 0; mask &= mask - 1, ++i) {
      const unsigned c = static_cast<unsigned>(std::countr_zero(mask));
      stack[top + static_cast<size_t>(count) - 1 - i] = {ChildVoxel(node.corner, c), node.level + 1,
                                                         first + i};
    }
    top += static_cast<size_t>(count);
  }
  if (used > 0) visit(std::span<const Voxel>(out.data(), used));
}

Bvo Bvo::CutToLevel(int level) const {
  level = std::clamp(level, 0, depth_);
  const int dropped = depth_ - level;
  Bvo cut;
  cut.resolution_ = static_cast<uint32_t>((uint64_t{resolution_} + (uint64_t{1} << dropped) - 1) >> dropped);
  cut.depth_ = level;
  cut.level_counts_.assign(level_counts_.begin(), level_counts_.begin() + level + 1);
  if (empty()) cut.level_counts_.back() = 0;
  size_t bytes = 0;
  for (int k = 0; k < level; ++k) bytes += level_counts_[k];
  cut.nodes_.assign(nodes_.begin(), nodes_.begin() + static_cast<std::ptrdiff_t>(bytes));
  cut.mapping_ = mapping_;
  cut.mapping_.scale = mapping_.scale * static_cast<double>(uint64_t{1} << dropped);
  return cut;
}

}  // namespace oic
