#include "particle/neighbor_list.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>

#include "particle/simd_kernels.hpp"
#include "particle/thread_team.hpp"

namespace rheoband::particle {

NeighborList::DiameterRange NeighborList::diameterRange(const ParticleState& s) {
  const std::size_t n = s.size();
  if (n == 0) return {1.0, 1.0, true};
  struct alignas(64) Part {
    double small, large;
  };
  const int threads = engineThreads(n);
  std::vector<Part> parts(static_cast<std::size_t>(threads));
  forEachRange(threads, n, [&](std::size_t t, std::size_t begin, std::size_t end) {
    double small = std::numeric_limits<double>::infinity();
    double large = -std::numeric_limits<double>::infinity();
    const double* __restrict d = s.diameter.data();
    // (min and max of finite values do not depend on the order: the loop may vectorize)
#pragma omp simd reduction(min : small) reduction(max : large)
    for (std::size_t i = begin; i < end; ++i) {
      small = std::min(small, d[i]);
      large = std::max(large, d[i]);
    }
    parts[t] = {small, large};
  });
  DiameterRange r{parts[0].small, parts[0].large, true};
  for (const Part& p : parts) {
    r.small = std::min(r.small, p.small);
    r.large = std::max(r.large, p.large);
  }
  std::vector<ThreadResult> other(static_cast<std::size_t>(threads));
  forEachRange(threads, n, [&](std::size_t t, std::size_t begin, std::size_t end) {
    int found = 0;
    const double* __restrict d = s.diameter.data();
    const double small = r.small, large = r.large;
#pragma omp simd reduction(| : found)
    for (std::size_t i = begin; i < end; ++i) {
      found |= static_cast<int>(d[i] != small && d[i] != large);
    }
    other[t].flag = found;
  });
  r.twoSizes = std::none_of(other.begin(), other.end(),
                            [](const ThreadResult& o) { return o.flag != 0; });
  return r;
}

bool NeighborList::needsRebuild(const ParticleState& s, const LeesEdwardsBox& box) const {
  return needsRebuild(
      maxDisplacement2(s, box, [&](std::size_t i) { return s.x[i]; },
                       [&](std::size_t i) { return s.y[i]; }),
      box);
}

bool NeighborList::needsRebuild(double maxDisplacement2, const LeesEdwardsBox& box) const {
  // The margin covers the round-off of the unwrapped coordinates: x + unwrapX grows with the
  // strain (to ~1e5 in long runs of large boxes), and each step rounds it by ~1e-11 there.
  constexpr double kMargin = 1e-6;
  return !valid_ ||
         2.0 * std::sqrt(maxDisplacement2) + std::abs(strainSinceBuild(box)) * listRadius_ +
                 kMargin >=
             skin_;
}

double NeighborList::strainSinceBuild(const LeesEdwardsBox& box) const {
  return (box.offset() - refOffset_) / box.length();
}

void NeighborList::buildCells(const ParticleState& s, const LeesEdwardsBox& box) {
  const double length = box.length();
  const double rList = diameters_.large * cutoffFactor_ + skin_;
  // |tilt| <= 1/2, so a lab distance r spans at most r sqrt(1 + 1/4) in the sheared coordinate.
  cellsX_ = static_cast<int>(length / (rList * std::sqrt(1.25)));
  cellsY_ = static_cast<int>(length / rList);
  const std::size_t n = s.size();
  cellOf_.resize(n);
  if (cellsX_ < 3 || cellsY_ < 3) {  // small box: one cell, all pairs
    cellsX_ = cellsY_ = 1;
  }
  listRadius_ = rList;
  const double tilt = box.wrappedOffset() / length;
  const double invCellX = cellsX_ / length, invCellY = cellsY_ / length;
  forEachRange(engineThreads(n), n, [&](std::size_t, std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      double sx = s.x[i] - tilt * s.y[i];
      if (sx < 0) sx += length;
      if (sx >= length) sx -= length;
      // clamped: positions are inside the cell (the integrator guarantees it), the clamp only
      // keeps round-off at the edges in range
      const int cx = std::clamp(static_cast<int>(sx * invCellX), 0, cellsX_ - 1);
      const int cy = std::clamp(static_cast<int>(s.y[i] * invCellY), 0, cellsY_ - 1);
      cellOf_[i] = cy * cellsX_ + cx;
    }
  });
  // Counting sort, deterministic and stable (a cell's particles in increasing index), in
  // parallel: thread t counts its particles per cell, and its particles of cell c go after those
  // of cell c of the threads before it.
  const std::size_t cells = static_cast<std::size_t>(cellsX_) * cellsY_;
  const int threads = engineThreads(n);
  const auto teams = static_cast<std::size_t>(threads);
  threadCellCount_.assign(teams * cells, 0);
  forEachRange(threads, n, [&](std::size_t t, std::size_t begin, std::size_t end) {
    std::int32_t* count = threadCellCount_.data() + t * cells;
    for (std::size_t i = begin; i < end; ++i) ++count[cellOf_[i]];
  });
  cellStart_.resize(cells + 1);
  std::int32_t total = 0;
  for (std::size_t c = 0; c < cells; ++c) {
    cellStart_[c] = total;
    for (std::size_t t = 0; t < teams; ++t) {  // the count becomes the thread's first slot
      std::int32_t& count = threadCellCount_[t * cells + c];
      const std::int32_t slots = count;
      count = total;
      total += slots;
    }
  }
  cellStart_[cells] = total;
  cellParticles_.resize(n);
  forEachRange(threads, n, [&](std::size_t t, std::size_t begin, std::size_t end) {
    std::int32_t* slot = threadCellCount_.data() + t * cells;
    for (std::size_t i = begin; i < end; ++i) {
      cellParticles_[slot[cellOf_[i]]++] = static_cast<std::int32_t>(i);
    }
  });
  // the candidates' positions and diameters in cell order: the pair search reads them contiguously
  cellX_.resize(n);
  cellY_.resize(n);
  cellD_.resize(n);
  forEachRange(threads, n, [&](std::size_t, std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k) {
      const auto j = static_cast<std::size_t>(cellParticles_[k]);
      cellX_[k] = s.x[j];
      cellY_[k] = s.y[j];
      cellD_[k] = s.diameter[j];
    }
  });
}

void NeighborList::reorderByCell(ParticleState& s) {
  const std::size_t n = s.size();
  auto permute = [&](auto& a) {
    auto copy = a;
    forEachRange(engineThreads(n), n, [&](std::size_t, std::size_t begin, std::size_t end) {
      for (std::size_t k = begin; k < end; ++k) a[k] = copy[cellParticles_[k]];
    });
  };
  for (auto* a : {&s.x, &s.y, &s.vx, &s.vy, &s.fx, &s.fy, &s.unwrapX, &s.unwrapY, &s.diameter}) {
    permute(*a);
  }
  permute(s.species);
  permute(s.id);
  // the cells are rebuilt by the caller for the new order
}

void NeighborList::build(ParticleState& s, const LeesEdwardsBox& box, bool reorder) {
  const std::size_t n = s.size();
  diameters_ = diameterRange(s);
  buildCells(s, box);
  if (reorder) {
    reorderByCell(s);
    buildCells(s, box);
  }
  buildPairs(s, box);
  refX_.resize(n);
  refY_.resize(n);
  forEachRange(engineThreads(n), n, [&](std::size_t, std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      refX_[i] = s.x[i] + s.unwrapX[i];
      refY_[i] = s.y[i] + s.unwrapY[i];
    }
  });
  refOffset_ = box.offset();
  valid_ = true;
  ++builds_;
}

void NeighborList::buildPairs(const ParticleState& s, const LeesEdwardsBox& box) {
  const std::size_t n = s.size();
  counts_.resize(n);
  const double* __restrict pd = s.diameter.data();
  const double* __restrict candX = cellX_.data();
  const double* __restrict candY = cellY_.data();
  const double* __restrict candD = cellD_.data();
  const std::int32_t* __restrict candIndex = cellParticles_.data();
  const int threads = engineThreads(n);
  std::vector<ThreadResult> overflowed(static_cast<std::size_t>(threads));
  bool overflow = true;
  while (overflow) {
    scratch_.resize(n * stride_);
    // cell by cell: the candidate rows are found once per cell, and the cells of a row share
    // them (each particle's row of scratch_ does not depend on the order)
    const std::size_t cells = static_cast<std::size_t>(cellsX_) * static_cast<std::size_t>(cellsY_);
    forEachRange(threads, cells, [&](std::size_t t, std::size_t firstCell, std::size_t endCell) {
      bool full = false;  // a row of scratch_ overflowed
      const SimdKernels& kernels = engineKernels();
      std::vector<std::int32_t> kept;  // this particle's partners, before the copy to scratch_
      for (std::size_t cell = firstCell; cell < endCell; ++cell) {
        const int cx = static_cast<int>(cell % static_cast<std::size_t>(cellsX_));
        const int cy = static_cast<int>(cell / static_cast<std::size_t>(cellsX_));
        const int reach = (cellsX_ == 1) ? 0 : 1;
        // Candidates of a cell row [cx - reach, cx + reach] are contiguous in the cell order
        // unless the columns wrap around x.
        std::array<ListRange, 6> ranges{};
        std::size_t rangeCount = 0, candidates = 0;
        auto add = [&](int from, int to) {
          ranges[rangeCount++] = {from, to};
          candidates += static_cast<std::size_t>(to - from);
        };
        for (int oy = -reach; oy <= reach; ++oy) {
          // Across the y boundary the sheared frame is periodic with no extra shift.
          const int ny = (cy + oy + cellsY_) % cellsY_;
          const int row = ny * cellsX_, lo = cx - reach, hi = cx + reach;
          if (lo >= 0 && hi < cellsX_) {
            add(cellStart_[row + lo], cellStart_[row + hi + 1]);
          } else {  // wraps: the columns from lo (mod cellsX) to the end, then from 0 to hi
            const int a = (lo + cellsX_) % cellsX_, b = (hi + cellsX_) % cellsX_;
            add(cellStart_[row + a], cellStart_[row + cellsX_]);
            add(cellStart_[row], cellStart_[row + b + 1]);
          }
        }
        if (kept.size() < candidates + 8) kept.resize(candidates + 8);
        for (auto k0 = static_cast<std::size_t>(cellStart_[cell]);
             k0 < static_cast<std::size_t>(cellStart_[cell + 1]); ++k0) {
          const auto i = static_cast<std::size_t>(candIndex[k0]);
          const double xi = candX[k0], yi = candY[k0], di = candD[k0];
          std::int32_t* __restrict out = kept.data();
          std::size_t found = 0;
          // The test is branch-free (a kept candidate advances the count): which candidates pass
          // is unpredictable, and mispredictions dominated the scalar loop.
          const ListSearch search{xi, yi, di, static_cast<std::int32_t>(i), cutoffFactor_, skin_,
                                  box};
          const ListCandidates candidate{candIndex, candX, candY, candD};
          found = kernels.keepListCandidates(search, candidate, ranges.data(), rangeCount, out);
          if (found >= stride_) full = true;  // retried with a larger stride
          const auto count = static_cast<std::int32_t>(std::min(found, stride_ - 1));
          counts_[i] = count;
          std::int32_t* row = &scratch_[i * stride_];
          if (count <= 8) {  // the usual case: one fixed-size copy (a row has at least 8 slots,
                             // kept at least 8 entries), not a call per particle
            std::memcpy(row, out, 8 * sizeof(std::int32_t));
          } else {
            std::copy(out, out + count, row);
          }
          // insertion sort by index (a handful of entries)
          for (std::int32_t a = 1; a < count; ++a) {
            const std::int32_t v = row[a];
            std::int32_t b = a - 1;
            for (; b >= 0 && row[b] > v; --b) row[b + 1] = row[b];
            row[b + 1] = v;
          }
        }
      }
      overflowed[t].flag = full ? 1 : 0;
    });
    overflow = std::any_of(overflowed.begin(), overflowed.end(),
                           [](const ThreadResult& r) { return r.flag != 0; });
    if (overflow) stride_ *= 2;
  }
  // The rows' starts, a prefix sum in two levels: each thread's pairs, then its range's sums
  // from its offset. Also the longest row.
  struct alignas(64) RangePairs {
    std::size_t pairs = 0;
    std::int32_t longest = 0;
  };
  std::vector<RangePairs> ranges(static_cast<std::size_t>(threads));
  forEachRange(threads, n, [&](std::size_t t, std::size_t begin, std::size_t end) {
    RangePairs r;
    for (std::size_t i = begin; i < end; ++i) {
      r.pairs += static_cast<std::size_t>(counts_[i]);
      r.longest = std::max(r.longest, counts_[i]);
    }
    ranges[t] = r;
  });
  pairStart_.resize(n + 1);
  std::size_t pairs = 0;
  maxPairs_ = 0;
  for (RangePairs& r : ranges) {
    const std::size_t count = r.pairs;
    r.pairs = pairs;  // now the range's first pair
    pairs += count;
    maxPairs_ = std::max(maxPairs_, r.longest);
  }
  forEachRange(threads, n, [&](std::size_t t, std::size_t begin, std::size_t end) {
    std::size_t start = ranges[t].pairs;
    for (std::size_t i = begin; i < end; ++i) {
      pairStart_[i] = start;
      start += static_cast<std::size_t>(counts_[i]);
    }
  });
  pairStart_[n] = pairs;
  pairFirst_.resize(pairs);
  pairSecond_.resize(pairs);
  pairDiameter_.resize(pairs);
  // two sizes (the model's bidisperse disks): a code 2 c_i + c_j per pair, c = 1 for the larger
  const double small = diameters_.small, large = diameters_.large;
  codeDiameter_ = {0.5 * (small + small), 0.5 * (small + large), 0.5 * (large + small),
                   0.5 * (large + large)};
  pairCode_.resize(pairs + 8);  // 8 spare: the kernel loads whole vectors of codes
  std::fill(pairCode_.end() - 8, pairCode_.end(), std::uint8_t{0});
  forEachRange(threads, n, [&](std::size_t, std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      const std::int32_t* in = &scratch_[i * stride_];
      const std::size_t start = pairStart_[i];
      for (std::int32_t k = 0; k < counts_[i]; ++k) {
        const auto j = static_cast<std::size_t>(in[k]);
        const std::size_t p = start + static_cast<std::size_t>(k);
        pairFirst_[p] = static_cast<std::int32_t>(i);
        pairSecond_[p] = in[k];
        pairDiameter_[p] = 0.5 * (pd[i] + pd[j]);
        pairCode_[p] =
            static_cast<std::uint8_t>(2 * (pd[i] == large ? 1 : 0) + (pd[j] == large ? 1 : 0));
      }
    }
  });
}

std::size_t NeighborList::memoryBytes() const {
  return pairStart_.capacity() * sizeof(std::size_t) +
         (scratch_.capacity() + counts_.capacity() + pairFirst_.capacity() +
          pairSecond_.capacity() + cellOf_.capacity() + threadCellCount_.capacity() +
          cellParticles_.capacity() + cellStart_.capacity()) * sizeof(std::int32_t) +
         (refX_.capacity() + refY_.capacity() + pairDiameter_.capacity() +
          cellX_.capacity() + cellY_.capacity() + cellD_.capacity()) *
             sizeof(double) +
         pairCode_.capacity() * sizeof(std::uint8_t);
}

}  // namespace rheoband::particle
