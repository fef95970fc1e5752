#include "scene/crowd_lead.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "scene/navmesh.h"
#include "scene/path_follow.h"
#include "scene/scene_map.h"

namespace gm {

namespace {
// Largest crowd agent disc [m] (the crowd's neighbour grid is sized for it).
constexpr float kMaxAgentRadius = 0.6f;
}  // namespace

CrowdLead::CrowdLead(const CrowdLeadOptions& o, const NavMesh& nav, const SceneMap& map,
                     CrowdBodies bodies)
    : o_(o),
      nav_(nav),
      map_(map),
      crowd_(nav, o.crowd, static_cast<int>(bodies.goals.size() / 3), kMaxAgentRadius),
      ends_(std::move(bodies.goals)) {
  const std::vector<float>& starts = bodies.starts;
  const std::vector<float>& pelvis = bodies.pelvis;
  const float* markers = bodies.markers;
  const int64_t K = bodies.K;
  const std::vector<int>& ids = bodies.ids;
  // One agent per body: its disc keeps half the separation (or holds the body's start
  // pose, arms included, with crowd.radius_from_body); its height is the body's.
  const int64_t B = static_cast<int64_t>(ends_.size() / 3);
  for (int64_t k = 0; k < B; ++k) {
    const float* q = markers + k * K * 3;
    float reach = 0, lo = 1e9f, hi = -1e9f;
    for (int64_t j = 0; j < K; ++j) {
      reach =
          std::max(reach, std::hypot(q[3 * j] - pelvis[3 * k], q[3 * j + 1] - pelvis[3 * k + 1]));
      lo = std::min(lo, q[3 * j + 2]), hi = std::max(hi, q[3 * j + 2]);
    }
    float r = static_cast<float>(o.min_separation / 2 + o.crowd.radius_margin);
    if (o.crowd.radius_from_body)
      r = std::max(r, reach + static_cast<float>(o.crowd.radius_margin));
    GAMMA_CHECK(crowd_.add(&starts[3 * k], &ends_[3 * k], std::min(r, kMaxAgentRadius), hi - lo) ==
                    static_cast<int>(k),
                o.scene + ": body " + std::to_string(ids[k]) +
                    ": no navmesh polygon near its start or goal for its crowd agent");
  }
}

void CrowdLead::sync(const std::vector<float>& cur, const std::vector<float>& prev, double dt,
                     std::vector<float>& out) {
  const int B = crowd_.size();
  out.assign(B, -1.f);
  if (dt <= 0) return;
  for (int k = 0; k < B; ++k) {
    float v[3];
    for (int i = 0; i < 3; ++i) v[i] = static_cast<float>((cur[3 * k + i] - prev[3 * k + i]) / dt);
    out[k] = crowd_.sync(k, &cur[3 * k], v);
  }
}

void CrowdLead::plan(const std::vector<float>& cur, double dt, const bool* arrived,
                     const std::vector<uint8_t>& stood, float* goal, std::vector<uint8_t>& wait,
                     float* track) {
  // A body that stood stuck_after primitives in a row (waiting for its plan neither counts
  // nor breaks the run) is stuck for the plan.
  // (`wait` holds the last primitive's waits until it is assigned below.)
  const int B = crowd_.size();
  GAMMA_CHECK(static_cast<int>(stood.size()) == B, "CrowdLead::plan: one stood flag per body");
  wait.resize(B, 0);  // (none yet: the first primitive)
  stood_run_.resize(B, 0);
  for (int k = 0; k < B && o_.crowd.stuck_after > 0; ++k) {
    if (arrived[k])
      stood_run_[k] = 0;
    else if (stood[k])
      ++stood_run_[k];
    else if (!wait[k])
      stood_run_[k] = 0;
    crowd_.setStuck(k, stood_run_[k] >= o_.crowd.stuck_after);
  }
  crowd_.advance(dt);
  const double lead_s = o_.crowd.lead / o_.crowd.max_speed;
  wait.assign(B, 0);
  for (int k = 0; k < B; ++k) {
    std::array<float, 3> t = {ends_[3 * k], ends_[3 * k + 1], ends_[3 * k + 2]};
    // A body at its goal that gives way to another walks its plan like the others.
    const bool yielding = arrived[k] && crowd_.yielding(k);
    const bool moving = !arrived[k] || yielding;
    if (moving && stood[k] && o_.avoid) {
      // Every candidate was rejected last primitive (an arm against a wall or a jamb, or
      // another body as close as the separation allows): step out, leaning towards the plan.
      const auto p = crowd_.ahead(k, lead_s);
      const auto e = escapeStep(map_, cur.data(), 3, B, k, p[0], p[1]);
      t = {e[0], e[1], p[2]};
    } else if (moving) {
      // The farthest point of the plan within the lead that the body sees in a straight
      // walkable line (the plan turns through doors: a point past the turn would steer the
      // body into the jamb).
      for (double s = lead_s; s >= 0; s -= 0.1) {
        t = crowd_.ahead(k, s);
        if (nav_.lineOfWalk(&cur[3 * k], t.data()) &&
            (!o_.avoid || map_.clearLine(cur[3 * k], cur[3 * k + 1], t[0], t[1],
                                         static_cast<float>(o_.agent_radius))))
          break;
      }
    }
    std::copy(t.begin(), t.end(), goal + 3 * k);
    if (track) {
      const auto p = crowd_.ahead(k, 0);  // advance() has just moved the plan to the end
      std::copy(p.begin(), p.end(), track + 3 * k);
    }
    // The crowd's plan holds this agent back (another comes through first): the body waits
    // standing.
    wait[k] = moving && crowd_.plannedSpeed(k) < o_.crowd.stand_speed &&
              (yielding || std::hypot(cur[3 * k] - ends_[3 * k],
                                      cur[3 * k + 1] - ends_[3 * k + 1]) > o_.goal_thresh);
  }
}

}  // namespace gm
