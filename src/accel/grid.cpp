#include "accel/grid.h"

#include "accel/clip.h"

#include "core/prepared_ray.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include <tbb/parallel_for.h>

namespace whitted {

Grid::Config Grid::Config::from(const AccelOptions& o) {
  Config c;
  c.lambda = o.get_double(kName, "lambda", c.lambda, 0.01, 64.0);
  c.max_resolution = o.get_int(kName, "max_resolution", c.max_resolution, 1, 2048);
  o.reject_unread(kName);
  return c;
}

void Grid::build(const Geometry& geometry, std::span<const Aabb> boxes,
                 std::span<const Vec3> centres) {
  (void)centres;
  const auto t0 = std::chrono::steady_clock::now();
  geometry_ = &geometry;
  stats_ = {};
  stats_.name = kName;
  stats_.primitives = boxes.size();
  box_ = Aabb{};
  std::vector<uint32_t> ids;
  for (uint32_t i = 0; i < boxes.size(); ++i)
    if (boxes[i].finite() && !boxes[i].empty()) {
      ids.push_back(i);
      box_.extend(boxes[i]);
    }
  cell_start_.clear();
  refs_.clear();
  res_ = glm::ivec3(0);
  if (!ids.empty()) {
    // Flat or point-like scenes get a little thickness so every axis has a cell.
    const Vec3 ext = box_.extent();
    const float pad = 1e-5f * std::max(max_component(ext),
                                       max_component(abs(box_.lo)) + max_component(abs(box_.hi)));
    for (int a = 0; a < 3; ++a)
      if (!(ext[a] > pad)) {
        box_.lo[a] -= pad;
        box_.hi[a] += pad;
      }
    const Vec3 e = box_.extent();
    const double volume = double(e.x) * e.y * e.z;
    const double density = config_.lambda * std::cbrt(double(ids.size()) / volume);
    for (int a = 0; a < 3; ++a)
      res_[a] =
          std::clamp(static_cast<int>(std::lround(e[a] * density)), 1, config_.max_resolution);
    cell_size_ = e / Vec3(res_);
    inv_cell_size_ = Vec3(res_) / e;
    const size_t cells = size_t(res_.x) * res_.y * res_.z;

    // Cell range of a box, widened by a small fraction of a cell so that rounding
    // never leaves a primitive out of a cell it touches.
    auto range = [&](const Aabb& b, glm::ivec3& lo, glm::ivec3& hi) {
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::clamp(
            static_cast<int>(std::floor((b.lo[a] - box_.lo[a]) * inv_cell_size_[a] - 1e-4f)), 0,
            res_[a] - 1);
        hi[a] = std::clamp(
            static_cast<int>(std::floor((b.hi[a] - box_.lo[a]) * inv_cell_size_[a] + 1e-4f)), 0,
            res_[a] - 1);
      }
    };
    // A primitive is listed in the cells of its box range that it touches
    // (triangles clipped exactly).
    auto for_each_cell = [&](uint32_t id, auto&& visit) {
      glm::ivec3 lo, hi;
      range(boxes[id], lo, hi);
      const bool single = lo == hi;
      for (int z = lo.z; z <= hi.z; ++z)
        for (int y = lo.y; y <= hi.y; ++y)
          for (int x = lo.x; x <= hi.x; ++x) {
            const Vec3 cell_lo = box_.lo + Vec3(float(x), float(y), float(z)) * cell_size_;
            const Aabb cell{cell_lo, cell_lo + cell_size_};
            if (single || touches_cell(geometry, id, boxes[id], cell)) visit(cell_index(x, y, z));
          }
    };
    // One exact pass in parallel over chunks of primitives; each chunk keeps
    // its (cell, primitive) pairs in id order, so the scatter below gives
    // every cell an ascending list whatever the thread count.
    constexpr size_t kChunk = 2048;
    std::vector<std::vector<std::pair<uint32_t, uint32_t>>> pairs((ids.size() + kChunk - 1) /
                                                                  kChunk);
    tbb::parallel_for(size_t(0), pairs.size(), [&](size_t k) {
      const size_t end = std::min(ids.size(), (k + 1) * kChunk);
      for (size_t i = k * kChunk; i < end; ++i)
        for_each_cell(ids[i],
                      [&](size_t c) { pairs[k].emplace_back(static_cast<uint32_t>(c), ids[i]); });
    });
    std::vector<uint32_t> count(cells + 1, 0);
    for (const auto& chunk : pairs)
      for (const auto& [c, id] : chunk) ++count[c];
    cell_start_.assign(cells + 1, 0);
    for (size_t c = 0; c < cells; ++c) cell_start_[c + 1] = cell_start_[c] + count[c];
    refs_.resize(cell_start_[cells]);
    std::vector<uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (const auto& chunk : pairs)
      for (const auto& [c, id] : chunk) refs_[fill[c]++] = id;
    size_t empty = 0;
    for (size_t c = 0; c < cells; ++c) empty += count[c] == 0;
    stats_.nodes = cells;
    stats_.leaves = cells - empty;
    stats_.avg_leaf_size = stats_.leaves ? double(refs_.size()) / double(stats_.leaves) : 0.0;
    stats_.empty_share = cells ? double(empty) / double(cells) : 0.0;
    stats_.references = refs_.size();
    stats_.max_depth = 1;
  }
  stats_.bytes = cell_start_.size() * sizeof(uint32_t) + refs_.size() * sizeof(uint32_t);
  stats_.build_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

template <bool kAnyHit, bool kCount>
bool Grid::traverse(const Ray& ray, Hit& hit, TraversalStats* stats) const {
  if (refs_.empty() || !is_finite(ray.dir) || !is_finite(ray.org)) return false;
  if (ray.dir == Vec3(0.f)) return false;  // no direction: nothing to walk
  constexpr float kSlack = kConservativeSlack;
  const PreparedRay pr(ray);
  const float t_enter = intersect_box(box_, pr, ray.tmin, hit.t * kSlack);
  if (t_enter == kInfinity) return false;
  const Vec3 p = ray.org + t_enter * ray.dir;
  glm::ivec3 cell(0), step(0);
  Vec3 t_next(0.f), t_delta(0.f);
  for (int a = 0; a < 3; ++a) {
    cell[a] = std::clamp(static_cast<int>(std::floor((p[a] - box_.lo[a]) * inv_cell_size_[a])), 0,
                         res_[a] - 1);
    if (ray.dir[a] > 0.f) {
      step[a] = 1;
      t_next[a] = (box_.lo[a] + (cell[a] + 1) * cell_size_[a] - ray.org[a]) * pr.inv_dir[a];
      t_delta[a] = cell_size_[a] * pr.inv_dir[a];
    } else if (ray.dir[a] < 0.f) {
      step[a] = -1;
      t_next[a] = (box_.lo[a] + cell[a] * cell_size_[a] - ray.org[a]) * pr.inv_dir[a];
      t_delta[a] = -cell_size_[a] * pr.inv_dir[a];
    } else {
      step[a] = 0;
      t_next[a] = kInfinity;
      t_delta[a] = kInfinity;
    }
    // An origin exactly on the next wall with a denormal direction component
    // (1/d = inf) gives 0 x inf: the ray is on that wall already, so it crosses
    // it now (NUMERICS.md N18); a NaN here would derail the axis choice below.
    if (std::isnan(t_next[a])) t_next[a] = 0.f;
  }
  // A tiny mailbox: primitives spanning several cells are tested once per ray
  // while they are recent (the answer would be the same; this only saves work).
  uint32_t mailbox[8];
  std::fill(std::begin(mailbox), std::end(mailbox), kNoPrimitive);
  unsigned mail = 0;
  bool found = false;
  const int max_steps = res_.x + res_.y + res_.z + 3;
  for (int steps = 0; steps < max_steps; ++steps) {
    if (kCount) ++stats->nodes;
    const size_t c = cell_index(cell.x, cell.y, cell.z);
    for (uint32_t i = cell_start_[c]; i < cell_start_[c + 1]; ++i) {
      const uint32_t prim = refs_[i];
      if (std::find(std::begin(mailbox), std::end(mailbox), prim) != std::end(mailbox)) continue;
      mailbox[mail++ & 7] = prim;
      if (kCount) ++stats->tests;
      if (geometry_->intersect(prim, pr, hit)) {
        found = true;
        if (kAnyHit) return true;
      }
    }
    const int a =
        t_next.x < t_next.y ? (t_next.x < t_next.z ? 0 : 2) : (t_next.y < t_next.z ? 1 : 2);
    const float t_exit = t_next[a];
    // Every hit before this cell's exit lies in a visited cell: done. (The slack
    // goes one cell further when rounding leaves it in doubt; with hit.t still
    // tmax this also ends a segment that stops inside the cell.)
    if (hit.t * kSlack < t_exit || t_exit == kInfinity) return found;
    cell[a] += step[a];
    if (cell[a] < 0 || cell[a] >= res_[a]) return found;
    t_next[a] += t_delta[a];
  }
  return found;
}

template bool Grid::traverse<false, false>(const Ray&, Hit&, TraversalStats*) const;
template bool Grid::traverse<true, false>(const Ray&, Hit&, TraversalStats*) const;
template bool Grid::traverse<false, true>(const Ray&, Hit&, TraversalStats*) const;
template bool Grid::traverse<true, true>(const Ray&, Hit&, TraversalStats*) const;

}  // namespace whitted
