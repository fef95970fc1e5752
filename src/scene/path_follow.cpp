#include "scene/path_follow.h"

#include <algorithm>
#include <cmath>

#include "scene/scene_map.h"

namespace gm {

size_t advanceWaypoint(const NavPath& path, size_t next, float x, float y, const WaypointRule& r) {
  const double thresh = r.thresh, clearance = r.clearance;
  const NavMesh* lookahead = r.lookahead;
  const SceneMap* map = r.map;
  const size_t nw = path.points.size() / 3;
  if (nw < 2) return 0;
  next = std::min(std::max<size_t>(next, 1), nw - 1);
  const float* p = path.points.data();
  while (next + 1 < nw) {
    const float d = std::hypot(x - p[3 * next], y - p[3 * next + 1]);
    if (d >= thresh) break;
    // Moving on before the waypoint (farther than 0.3 m) needs a straight way to the next
    // one 0.25 m clear of obstacles: else the body cuts the corner into the door jamb or
    // pillar the waypoint was moved off.
    if (map && d > 0.3f &&
        !map->clearLine(x, y, p[3 * next + 3], p[3 * next + 4],
                        std::min(static_cast<float>(clearance), 0.25f)))
      break;
    ++next;
  }
  if (lookahead) {
    const float from[3] = {x, y, p[3 * next + 2]};
    for (size_t j = nw - 1; j > next; --j)
      if (lookahead->lineOfWalk(from, &p[3 * j]) &&
          (!map || map->clearLine(x, y, p[3 * j], p[3 * j + 1], static_cast<float>(clearance))))
        return j;
  }
  return next;
}

bool pickDetour(const DetourScene& s, const std::vector<float>& xy, int k, std::mt19937_64& rng,
                float out[2], int away) {
  const NavMesh& nav = s.nav;
  const SceneMap& map = s.map;
  const double sep = s.sep;
  bool found = false;
  float best = -1;
  const float px = xy[2 * k], py = xy[2 * k + 1];
  std::uniform_real_distribution<float> angle(0, 6.2831853f), radius(0.6f, 1.5f);
  for (int tries = 0; tries < 40; ++tries) {
    const float a = angle(rng), r = radius(rng);
    const float x = px + r * std::cos(a), y = py + r * std::sin(a);
    float h;
    if (!nav.heightAt(x, y, &h, 0.05f) || map.obstacleDistance(x, y) < 0.45f ||
        !map.clearLine(px, py, x, y, 0.3f))
      continue;
    bool apart = true;
    for (size_t o = 0; o < xy.size() / 2 && apart; ++o)
      apart = static_cast<int>(o) == k ||
              std::hypot(x - xy[2 * o], y - xy[2 * o + 1]) >= static_cast<float>(sep) + 0.3f;
    if (!apart) continue;
    const float score = away >= 0 ? std::hypot(x - xy[2 * away], y - xy[2 * away + 1]) : 0.f;
    if (!found || score > best) out[0] = x, out[1] = y, best = score;
    found = true;
    if (away < 0) return true;
  }
  return found;
}

PathFollower::PathFollower(const PathFollowOptions& o, const NavMesh& nav, const SceneMap& map,
                           std::vector<NavPath> paths, uint64_t seed)
    : o_(o), nav_(nav), map_(map), paths_(std::move(paths)), rng_(seed) {
  const size_t B = paths_.size();
  wp_.assign(B, 1);
  stuck_.assign(B, 0);
  stood_.assign(B, 0);
  detour_left_.assign(B, 0);
  detour_.assign(2 * B, 0);
}

std::array<float, 3> PathFollower::target(int k, const std::vector<float>& cur, float floor,
                                          bool arrived) {
  const float px = cur[2 * k], py = cur[2 * k + 1];
  const bool detours = o_.avoid;
  // Alone (interact: false), a body's detours and escapes see no other body.
  const std::vector<float> self = {px, py};
  const std::vector<float>& xy = o_.interact ? cur : self;
  const int me = o_.interact ? k : 0;
  if (!arrived && detour_left_[k] > 0 &&
      (--detour_left_[k] == 0 ||
       std::hypot(detour_[2 * k] - px, detour_[2 * k + 1] - py) < 0.35f)) {
    detour_left_[k] = 0;  // detour done: a new path from here
    const float from[3] = {px, py, floor};
    NavPath again = nav_.findPath(from, &paths_[k].points[paths_[k].points.size() - 3]);
    if (again.status == PathStatus::Ok && again.points.size() >= 6) {
      paths_[k] = std::move(again);
      wp_[k] = 1;
    }
  }
  // Within goal_radius of its goal (reached, walking on to its stop radius) a body that
  // stood heads for the goal again: an escape step or a detour would walk it off the goal
  // it has reached (then it stands and may go a little deeper: avoid.stuck_slack).
  const float* end = &paths_[k].points[paths_[k].points.size() - 3];
  const bool near_goal =
      arrived || (o_.goal_radius > 0 && std::hypot(px - end[0], py - end[1]) < o_.goal_radius);
  if (detours && !near_goal && detour_left_[k] == 0 && stoodRun(k) >= kPatience &&
      pickDetour({nav_, map_, o_.min_separation}, xy, me, rng_, &detour_[2 * k])) {
    detour_left_[k] = kDetourLevels;
    stood_[k] = 0;
  }
  const NavPath& path = paths_[k];
  if (!arrived)
    wp_[k] = advanceWaypoint(path, wp_[k], px, py,
                             {.thresh = o_.waypoint_thresh,
                              .lookahead = o_.lookahead ? &nav_ : nullptr,
                              .map = o_.avoid ? &map_ : nullptr,
                              .clearance = o_.agent_radius + o_.clearance});
  const float* w = &path.points[3 * wp_[k]];
  if (detour_left_[k] > 0) return {detour_[2 * k], detour_[2 * k + 1], w[2]};
  if (stuck_[k] && !near_goal) {
    const auto e = escapeStep(map_, xy.data(), 2, xy.size() / 2, me, w[0], w[1]);
    return {e[0], e[1], w[2]};
  }
  return {w[0], w[1], w[2]};
}

std::array<float, 2> escapeStep(const SceneMap& map, const float* xy, size_t stride, size_t n,
                                size_t k, float gx, float gy) {
  // Stuck against a wall or another body: head 0.8 m away from the nearest obstacle (the
  // distance field's gradient) and from bodies within 1.2 m (turned 60 degrees to the
  // right, so that two bodies face to face both keep right), leaning towards (gx, gy).
  const float px = xy[stride * k], py = xy[stride * k + 1];
  float ox, oy;
  map.obstacleChange(px, py, 0.1f, &ox, &oy);
  const float on = std::hypot(ox, oy), wn = std::max(std::hypot(gx - px, gy - py), 1e-3f);
  float dx = (on > 1e-4f ? ox / on : 0) + 0.5f * (gx - px) / wn;
  float dy = (on > 1e-4f ? oy / on : 0) + 0.5f * (gy - py) / wn;
  for (size_t o = 0; o < n; ++o) {
    const float rx = px - xy[stride * o], ry = py - xy[stride * o + 1], rn = std::hypot(rx, ry);
    if (o == k || rn > 1.2f || rn < 1e-4f) continue;
    const float ux = rx / rn, uy = ry / rn;  // away; then 60 degrees clockwise
    dx += 0.5f * ux + 0.866f * uy;
    dy += -0.866f * ux + 0.5f * uy;
  }
  const float d = std::max(std::hypot(dx, dy), 1e-3f);
  return {px + 0.8f * dx / d, py + 0.8f * dy / d};
}

bool PathFollower::makeWay(int o, int k, const std::vector<float>& cur) {
  if (!pickDetour({nav_, map_, o_.min_separation}, cur, o, rng_, &detour_[2 * o], k)) return false;
  detour_left_[o] = kDetourLevels;
  stood_[k] = 0;  // k waits for o instead of detouring itself
  return true;
}

void PathFollower::level(const std::vector<float>& pelvis, const float* floor, bool* H,
                         float* goal) {
  const int B = static_cast<int>(paths_.size());
  std::vector<float> cur(2 * B);
  for (int k = 0; k < B; ++k) cur[2 * k] = pelvis[3 * k], cur[2 * k + 1] = pelvis[3 * k + 1];
  for (int k = 0; k < B && o_.avoid && o_.interact; ++k) {
    if (H[k] || stoodRun(k) < kPatience) continue;
    for (int o = 0; o < B; ++o)
      if (H[o] &&
          std::hypot(cur[2 * k] - cur[2 * o], cur[2 * k + 1] - cur[2 * o + 1]) <
              o_.min_separation + 0.5 &&
          makeWay(o, k, cur)) {
        H[o] = false;
        break;
      }
  }
  for (int k = 0; k < B; ++k) {
    const auto t = target(k, cur, floor[k], H[k]);
    std::copy(t.begin(), t.end(), goal + 3 * k);
  }
}

void PathFollower::stood(int k, bool stood) {
  stuck_[k] = stood;
  stood_[k] = ((stood_[k] << 1) | (stood ? 1u : 0u)) & ((1u << kWindow) - 1);
}

}  // namespace gm
