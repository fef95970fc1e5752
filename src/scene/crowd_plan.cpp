#include "scene/crowd_plan.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <deque>
#include <functional>

#include "scene/navmesh.h"

namespace gm {

namespace {
constexpr int kMaxExpansions = 80000;  // per agent and plan: then the best state seen
constexpr int kPatience = 15;          // plans without progress before an agent goes first
// Giving way: a held-back agent within kYieldRange [m] makes one at its goal give way for at
// least kYieldPlans plans; after kYieldMax plans it stays wherever it is.
constexpr double kYieldRange = 2.0;
constexpr int kYieldPlans = 15;
constexpr int kYieldMax = 100;
}  // namespace

SpaceTimePlanner::SpaceTimePlanner(const NavMesh& nav, const Options& o)
    : cell_(o.cell),
      dt_(o.cell / o.speed),
      give_way_(o.give_way),
      margin_(o.margin),
      grow_(o.grow),
      trail_(o.trail) {
  steps_ = std::max(2, static_cast<int>(std::ceil(o.window / dt_)));
  float lo[2] = {1e30f, 1e30f}, hi[2] = {-1e30f, -1e30f};
  for (const auto& ol : nav.polygonOutlines())
    for (size_t i = 0; i + 2 < ol.size(); i += 3)
      for (int k = 0; k < 2; ++k)
        lo[k] = std::min(lo[k], ol[i + k]), hi[k] = std::max(hi[k], ol[i + k]);
  if (lo[0] > hi[0]) return;
  ox_ = lo[0] - cell_, oy_ = lo[1] - cell_;
  nx_ = static_cast<int>(std::ceil((hi[0] - lo[0]) / cell_)) + 2;
  ny_ = static_cast<int>(std::ceil((hi[1] - lo[1]) / cell_)) + 2;
  walk_.assign(static_cast<size_t>(nx_) * ny_, 0);
  for (int j = 0; j < ny_; ++j)
    for (int i = 0; i < nx_; ++i) {
      float h;
      const auto c = centre(j * nx_ + i);
      walk_[static_cast<size_t>(j) * nx_ + i] = nav.heightAt(c[0], c[1], &h, 1e-3f);
    }
  edgeCosts(o.edge);
}

void SpaceTimePlanner::edgeCosts(double edge) {
  edge_cost_.assign(walk_.size(), 0.f);
  if (edge <= 0) return;
  const int reach = static_cast<int>(std::ceil(edge / cell_));
  for (int j = 0; j < ny_; ++j)
    for (int i = 0; i < nx_; ++i) {
      if (!walk_[j * nx_ + i]) continue;
      double d = edge;  // to the nearest cell off the grid, centre to centre, less half a cell
      for (int v = j - reach; v <= j + reach; ++v)
        for (int u = i - reach; u <= i + reach; ++u) {
          const bool off = u < 0 || v < 0 || u >= nx_ || v >= ny_ || !walk_[v * nx_ + u];
          if (off) d = std::min(d, std::hypot(u - i, v - j) * cell_ - 0.5 * cell_);
        }
      edge_cost_[j * nx_ + i] = static_cast<float>(0.5 * std::max(0.0, edge - d) / edge);
    }
}

int64_t SpaceTimePlanner::walkableCells() const {
  return std::count(walk_.begin(), walk_.end(), 1);
}

std::array<float, 2> SpaceTimePlanner::centre(int c) const {
  return {static_cast<float>(ox_ + (c % nx_ + 0.5) * cell_),
          static_cast<float>(oy_ + (c / nx_ + 0.5) * cell_)};
}

int SpaceTimePlanner::cellOf(float x, float y) const {
  const int i = static_cast<int>(std::floor((x - ox_) / cell_));
  const int j = static_cast<int>(std::floor((y - oy_) / cell_));
  int best = -1;
  float d = 1e30f;
  for (int r = 0; r <= 4 && best < 0; ++r)  // the nearest walkable cell within 4 rings
    for (int v = j - r; v <= j + r; ++v)
      for (int u = i - r; u <= i + r; ++u) {
        if (u < 0 || v < 0 || u >= nx_ || v >= ny_ || !walk_[v * nx_ + u]) continue;
        const auto c = centre(v * nx_ + u);
        const float e = std::hypot(c[0] - x, c[1] - y);
        if (e < d) d = e, best = v * nx_ + u;
      }
  return best;
}

void SpaceTimePlanner::distances(Agent& a, const std::vector<uint8_t>& blocked) const {
  a.dist.assign(walk_.size(), -1);
  if (a.goal < 0) return;
  // Steps to the goal: 8 neighbours, no corner cutting.
  std::deque<int> q = {a.goal};
  a.dist[a.goal] = 0;
  auto open = [&](int e) { return walk_[e] && (blocked.empty() || !blocked[e]); };
  while (!q.empty()) {
    const int c = q.front();
    q.pop_front();
    const int i = c % nx_, j = c / nx_;
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        const int u = i + di, v = j + dj;
        if ((!di && !dj) || u < 0 || v < 0 || u >= nx_ || v >= ny_) continue;
        const int e = v * nx_ + u;
        if (!open(e) || a.dist[e] >= 0) continue;
        if (di && dj && (!open(j * nx_ + u) || !open(v * nx_ + i))) continue;
        a.dist[e] = a.dist[c] + 1;
        q.push_back(e);
      }
  }
}

int SpaceTimePlanner::add(float gx, float gy, float radius) {
  Agent a;
  a.radius = radius;
  a.goal = cellOf(gx, gy);
  rmax_ = std::max(rmax_, radius);
  distances(a, {});
  agents_.push_back(std::move(a));
  return static_cast<int>(agents_.size()) - 1;
}

void SpaceTimePlanner::parkedChanged(const std::vector<int>& start,
                                     const std::vector<uint8_t>& arrived) {
  // Agents standing at their goals are walls for the others' way there: without them in
  // the distance fields, the window's search keeps heading for a way a standing agent
  // closes (and never sees the way round).
  const int K = static_cast<int>(agents_.size());
  for (int k = 0; k < K; ++k) {
    if (arrived[k]) continue;
    std::vector<uint8_t> blocked(walk_.size(), 0);
    for (int o = 0; o < K; ++o) {
      if (!arrived[o] || start[o] < 0) continue;
      const float r = agents_[o].radius + agents_[k].radius;
      const int reach = static_cast<int>(std::ceil(r / cell_));
      const int i = start[o] % nx_, j = start[o] / nx_;
      for (int v = std::max(0, j - reach); v <= std::min(ny_ - 1, j + reach); ++v)
        for (int u = std::max(0, i - reach); u <= std::min(nx_ - 1, i + reach); ++u)
          if (std::hypot((u - i) * cell_, (v - j) * cell_) < r) blocked[v * nx_ + u] = 1;
    }
    Agent& a = agents_[k];
    if (a.goal >= 0 && blocked[a.goal]) blocked.clear();  // its goal is taken: to beside it
    distances(a, blocked);
    if (start[k] >= 0 && a.dist[start[k]] < 0) distances(a, {});  // walled in: ignore them
  }
}

std::vector<uint8_t> SpaceTimePlanner::giveWay(const std::vector<int>& start,
                                               const std::vector<uint8_t>& arrived) {
  std::vector<uint8_t> parked(arrived);
  if (!give_way_) return parked;
  const int K = static_cast<int>(agents_.size());
  for (int o = 0; o < K; ++o) {
    Agent& y = agents_[o];
    if (!arrived[o] || start[o] < 0) {
      y.yield = y.away = 0;
      continue;
    }
    bool near = false;
    const auto p = centre(start[o]);
    for (int k = 0; k < K && !near; ++k) {
      if (arrived[k] || start[k] < 0 || agents_[k].stalled < kPatience) continue;
      const auto q = centre(start[k]);
      near = std::hypot(p[0] - q[0], p[1] - q[1]) < kYieldRange;
    }
    if (near && y.away < kYieldMax)
      y.yield = kYieldPlans;
    else if (y.yield > 0 && (start[o] == y.goal || y.away >= kYieldMax))
      --y.yield;  // back on its goal cell (or given way long enough): counts down there
    y.away = y.yield > 0 ? y.away + 1 : 0;
    parked[o] = y.yield == 0;
  }
  return parked;
}

float SpaceTimePlanner::shrink(int t) const {
  if (grow_ <= 0) return 0.f;
  return static_cast<float>(2 * margin_ * std::max(0.0, 1 - t * dt_ / grow_));
}

const std::vector<std::array<int, 2>>& SpaceTimePlanner::discOffsets(float r) {
  // The cells of a disc of radius r, as offsets from its centre cell: the same for every
  // disc of that radius (most of a plan's marks), so computed once.
  uint32_t key;
  std::memcpy(&key, &r, sizeof key);
  auto it = discs_.find(key);
  if (it != discs_.end()) return it->second;
  std::vector<std::array<int, 2>> d;
  const int reach = static_cast<int>(std::ceil(r / cell_));
  for (int dv = -reach; dv <= reach; ++dv)
    for (int du = -reach; du <= reach; ++du)
      if (std::hypot(du * cell_, dv * cell_) < r) d.push_back({du, dv});
  return discs_.emplace(key, std::move(d)).first->second;
}

void SpaceTimePlanner::mark(int c, int t, float radius, int delta) {
  const auto& disc = discOffsets(radius + rmax_ - shrink(t));
  const int i = c % nx_, j = c / nx_;
  uint16_t* row = &reserved_[static_cast<size_t>(t) * walk_.size()];
  for (const auto& o : disc) {
    const int u = i + o[0], v = j + o[1];
    if (u >= 0 && v >= 0 && u < nx_ && v < ny_)
      row[v * nx_ + u] = static_cast<uint16_t>(row[v * nx_ + u] + delta);
  }
}

void SpaceTimePlanner::planOne(int k, int start, bool stay, bool yielding) {
  Agent& a = agents_[k];
  const int N = static_cast<int>(walk_.size());
  a.path.assign(1, start);
  a.reaches = start == a.goal;
  if (stay || start < 0 || a.goal < 0 || a.dist[start] < 0 || (start == a.goal && !yielding))
    return;
  if (++search_ == 0) {  // wrapped: every stamp is stale again
    for (auto& st : states_) st.search = 0;
    search_ = 1;
  }
  // The best cost so far of state s (none yet this search: 1e30).
  auto bestOf = [&](int s) {
    const State& st = states_[s];
    return st.search == search_ ? st.best : 1e30f;
  };
  // Costs: a time step each, and a little for the way walked (0.01 a cell), so that of
  // plans that arrive at the same time the straight one wins; waiting costs a little less
  // than a step's walk, and more the earlier it is, so that a plan moves first and waits
  // later (a plan made again every primitive would otherwise keep postponing its moves),
  // and waits rather than walking to and fro.
  auto waitCost = [&](int t) {
    return 0.005f * (1.f + static_cast<float>(steps_ - t) / static_cast<float>(steps_));
  };
  // The open list: a binary heap of (f, state), least first, in a buffer kept from search
  // to search (std::priority_queue's own push_heap / pop_heap, so the same order).
  auto& open = open_;
  open.clear();
  const auto later = std::greater<std::pair<float, int>>();
  auto push = [&](float f, int s) {
    open.emplace_back(f, s);
    std::push_heap(open.begin(), open.end(), later);
  };
  states_[start] = {0.f, -1, search_};
  push(static_cast<float>(a.dist[start]), start);
  int end = start, end_h = a.dist[start], expanded = 0;
  const bool boxed = reserved_[static_cast<size_t>(N) + start] != 0;
  while (!open.empty() && expanded < kMaxExpansions) {
    std::pop_heap(open.begin(), open.end(), later);
    const auto [f, s] = open.back();
    open.pop_back();
    const int t = s / N, c = s % N;
    const float g = states_[s].best;
    if (f > g + static_cast<float>(a.dist[c]) + 1e-6f) continue;  // a stale entry
    ++expanded;
    const int h = a.dist[c];
    if (h < end_h || (h == end_h && t > end / N)) end = s, end_h = h;
    bool free_after = c == a.goal;  // at the goal and nobody needs the cell later
    for (int u = t; u <= steps_ && free_after; ++u)
      free_after = !reserved_[static_cast<size_t>(u) * N + c];
    if (free_after || t == steps_) {
      end = s;
      break;
    }
    const int i = c % nx_, j = c / nx_;
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        const int u = i + di, v = j + dj;
        if (u < 0 || v < 0 || u >= nx_ || v >= ny_) continue;
        const int e = v * nx_ + u;
        if (!walk_[e] || a.dist[e] < 0) continue;
        if (di && dj && (!walk_[j * nx_ + u] || !walk_[v * nx_ + i])) continue;
        // An agent already inside another's disc takes its first step regardless, to part
        // (the search keeps the bodies' hard separation).
        if ((t >= 1 || !boxed) && reserved_[static_cast<size_t>(t + 1) * N + e]) continue;
        const int ns = (t + 1) * N + e;
        const float ng = g + 1 + (e == c ? waitCost(t) : (di && dj ? 0.0141f : 0.01f)) +
                         offPrevious(a, t + 1, e) + edge_cost_[e];
        if (ng >= bestOf(ns)) continue;
        states_[ns] = {ng, s, search_};
        push(ng + static_cast<float>(a.dist[e]), ns);
      }
  }
  std::vector<int32_t> rev;
  for (int s = end; s != start; s = states_[s].parent) rev.push_back(s % N);
  a.path.insert(a.path.end(), rev.rbegin(), rev.rend());
  a.reaches = a.path.back() == a.goal;
}

float SpaceTimePlanner::offPrevious(const Agent& a, int t, int e) const {
  // Keeping to the last plan: of plans about as fast, the one like the last wins (without
  // it, two ways round a table that take the same time swap from one plan to the next and
  // the body walks to and fro).
  const size_t i = static_cast<size_t>(t + shift_);
  if (a.previous.empty() || i >= a.previous.size()) return 0.f;
  const int p = a.previous[i];
  const int di = std::abs(p % nx_ - e % nx_), dj = std::abs(p / nx_ - e / nx_);
  return std::max(di, dj) > 1 ? 0.02f : 0.f;
}

void SpaceTimePlanner::plan(const std::vector<float>& pos, const std::vector<uint8_t>& arrived,
                            double elapsed, const std::vector<uint8_t>& stuck) {
  shift_ = static_cast<int>(std::lround(elapsed / dt_));
  for (auto& a : agents_) a.previous = a.path;
  const int K = static_cast<int>(agents_.size());
  const size_t N = walk_.size();
  reserved_.assign(static_cast<size_t>(steps_ + 1) * N, 0);
  if (states_.size() != reserved_.size()) states_.assign(reserved_.size(), {1e30f, -1, 0});
  std::vector<int> start(K);
  for (int k = 0; k < K; ++k) start[k] = cellOf(pos[2 * k], pos[2 * k + 1]);
  const std::vector<uint8_t> parked = giveWay(start, arrived);
  if (parked != parked_) {
    parked_ = parked;
    parkedChanged(start, parked);
    for (auto& a : agents_) a.best_dist = 1 << 30, a.stalled = 0;  // other distances now
  }
  // Priorities: agents at their goals first (they stay), then those held back kPatience
  // plans without progress towards their goals, then the others, each group in index
  // order (a fixed order alone lets one agent block another for good; an order that
  // changes every plan makes two agents take turns stepping aside).
  for (int k = 0; k < K; ++k) {
    Agent& a = agents_[k];
    const int d = start[k] >= 0 && a.dist[start[k]] >= 0 ? a.dist[start[k]] : a.best_dist;
    if (d < a.best_dist)
      a.best_dist = d, a.stalled = 0;
    else
      ++a.stalled;
  }
  std::vector<int> order;
  for (int k = 0; k < K; ++k)
    if (parked[k]) order.push_back(k);
  auto isStuck = [&](int k) {
    return !arrived[k] && k < static_cast<int>(stuck.size()) && stuck[k];
  };
  std::vector<int> moving;
  for (int k = 0; k < K; ++k)
    if (!arrived[k] && !isStuck(k)) moving.push_back(k);
  std::stable_sort(moving.begin(), moving.end(), [&](int x, int y) {
    return (agents_[x].stalled >= kPatience) > (agents_[y].stalled >= kPatience);
  });
  // Stuck agents stand where they are for the others: reserved before anyone moves
  // (a stuck agent held back its plan long enough would otherwise go first, and the others
  // would wait for a plan its body does not walk), and planned after them.
  for (int k = 0; k < K; ++k)
    if (isStuck(k) && start[k] >= 0)
      for (int t = 0; t <= steps_; ++t) mark(start[k], t, agents_[k].radius, 1);
  order.insert(order.end(), moving.begin(), moving.end());
  for (int k = 0; k < K; ++k)  // those giving way go last: they step out of the others' plans
    if (arrived[k] && !parked[k]) order.push_back(k);
  for (int k = 0; k < K; ++k)
    if (isStuck(k)) order.push_back(k);
  for (int k : order) {
    if (isStuck(k) && start[k] >= 0)  // its own disc is no obstacle to its plan
      for (int t = 0; t <= steps_; ++t) mark(start[k], t, agents_[k].radius, -1);
    planOne(k, start[k], parked[k] != 0, arrived[k] && !parked[k]);
    const auto& p = agents_[k].path;
    if (p.empty() || p[0] < 0 || isStuck(k)) continue;
    reserve(k);
  }
}

void SpaceTimePlanner::reserve(int k) {
  const auto& p = agents_[k].path;
  auto cellAt = [&](int t) { return p[std::min<size_t>(t, p.size() - 1)]; };
  for (int t = 0; t <= steps_; ++t) {
    mark(cellAt(t), t, agents_[k].radius, 1);
    if (trail_ >= 1) continue;
    // The trail: discs every third step back to trail * t (its end too), each cell once
    // in a row (a waiting plan repeats its cell).
    const int from = static_cast<int>(std::floor(trail_ * t));
    int last = cellAt(t);
    for (int s = t - 3; s > from; s -= 3)
      if (cellAt(s) != last) mark(last = cellAt(s), t, agents_[k].radius, 1);
    if (cellAt(from) != last) mark(cellAt(from), t, agents_[k].radius, 1);
  }
}

std::array<float, 2> SpaceTimePlanner::at(int k, double t) const {
  const auto& p = agents_[k].path;
  if (p.empty() || p[0] < 0) return {0, 0};
  const double s = std::max(0.0, t / dt_);
  const size_t i = static_cast<size_t>(s);
  if (i + 1 >= p.size()) return centre(p.back());
  const float f = static_cast<float>(s - i);
  const auto a = centre(p[i]), b = centre(p[i + 1]);
  return {a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])};
}

}  // namespace gm
