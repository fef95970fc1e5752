#include "scene/populate.h"

#include <torch/torch.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <random>

#include "body/body_model.h"
#include "body/marker_set.h"
#include "core/dist.h"
#include "core/error.h"
#include "core/fs.h"
#include "core/layout.h"
#include "core/progress.h"
#include "infer/generate.h"
#include "infer/latent.h"
#include "infer/models.h"
#include "infer/start.h"
#include "infer/synthesizer.h"
#include "models/load.h"
#include "rl/policy_latent.h"
#include "scene/arm_push.h"
#include "scene/crowd_lead.h"
#include "scene/navmesh.h"
#include "scene/path_follow.h"
#include "scene/populate_detail.h"
#include "scene/population_step.h"
#include "scene/scene_map.h"
#include "scene/scene_mesh.h"
#include "scene/scene_search.h"
#include "scene/walkability.h"

namespace gm {

std::string missedCause(const PopulatedBody& b, int64_t primitives, double near) {
  if (b.reached) return "";
  if (b.path_status != pathStatusName(PathStatus::Ok)) return "no path";
  // The stood and waited counts end at the goal; a body that missed it counted them all
  // through its walk.
  const int64_t by_bodies = b.stood - b.stood_scene;
  const int64_t most = std::max({b.stood_scene, by_bodies, b.waited});
  if (primitives > 0 && 4 * most >= primitives) {
    if (most == b.stood_scene) return "scene";
    return most == by_bodies ? "bodies" : "waited";
  }
  return b.final_dist <= near ? "near" : "far";
}

std::string populateSummaryText(const PopulateResult& r) {
  int path_end = 0, no_path = 0, walked = 0;
  double inside = 0, deepest = 0;
  const PopulatedBody* deep = nullptr;
  for (const auto& b : r.bodies) {
    path_end += b.reached_path_end;
    no_path += b.path_status == "no path";
    if (b.seconds <= 0) continue;
    ++walked;
    inside += b.mesh_inside;
    if (b.mesh_depth > deepest) deepest = b.mesh_depth, deep = &b;
  }
  char where[160] = "";
  if (deep)
    std::snprintf(where, sizeof(where), " (body %d, %s, at %.2f s)", deep->index,
                  deep->mesh_deepest_part.c_str(), deep->mesh_deepest_s);
  // The others with a full path, by why they missed (missedCause).
  std::string why;
  for (const char* cause : {"scene", "bodies", "waited", "near", "far"}) {
    int n = 0;
    for (const auto& b : r.bodies) n += b.missed == cause;
    if (n > 0) why += (why.empty() ? "" : ", ") + std::to_string(n) + " " + cause;
  }
  if (!why.empty()) why = "missed their goals: " + why + " (docs/inference.md)\n";
  char line[768];
  std::snprintf(line, sizeof(line),
                "%d of %zu bodies reached their goals; %d goals unreachable (%d without any "
                "navmesh path, %d partial paths, of which %d walked to the path's end); %.1f "
                "body-seconds of walking in %.1f s\nbody meshes against the scene mesh: %.2f %% "
                "of frames with a vertex more than 2 cm inside, deepest %.1f cm%s\n",
                r.reached, r.bodies.size(), r.unreachable, no_path, r.unreachable - no_path,
                path_end, r.body_seconds, r.wall_seconds, walked > 0 ? 100 * inside / walked : 0.0,
                100 * deepest, where);
  return line + why;
}

int64_t framesThrough(const std::vector<int>& t_his, int64_t prim) {
  int64_t frames = prim >= 0 ? kPrimitiveFrames : 0;
  for (int64_t d = 1; d <= prim && d < static_cast<int64_t>(t_his.size()); ++d)
    frames += kPrimitiveFrames - t_his[d];
  return frames;
}

namespace populate_detail {

namespace {

using Clock = std::chrono::steady_clock;

// A random point at least `gap` from every point in `taken` (xy), or the last try.
bool spacedRandomPoint(const NavMesh& nav, std::mt19937_64& rng, float out[3], double max_h,
                       const std::vector<std::array<float, 3>>& taken, double gap) {
  for (int tries = 0; tries < 50; ++tries) {
    if (!nav.randomPoint(rng, out, max_h)) return false;
    bool ok = true;
    for (const auto& t : taken) ok = ok && std::hypot(out[0] - t[0], out[1] - t[1]) >= gap;
    if (ok) return true;
  }
  return true;
}

// The path from p's start to its goal on the wider navmesh, when that navmesh comes within
// `reach` of both and joins them; its ends are then the real start and goal.
bool widePath(const NavMesh& wide, const Plan& p, float reach, NavPath& out) {
  if (wide.distanceOff(p.start[0], p.start[1]) > reach ||
      wide.distanceOff(p.goal[0], p.goal[1]) > reach)
    return false;
  NavPath w = wide.findPath(p.start, p.goal);
  if (w.status != PathStatus::Ok || w.points.size() < 6) return false;
  std::copy(p.start, p.start + 3, w.points.begin());
  std::copy(p.goal, p.goal + 3, w.points.end() - 3);
  out = std::move(w);
  return true;
}

}  // namespace

StartPoseFit startPoseFit(const PopulateConfig& c, InferenceModels& models, const SceneMap& map,
                          const Plan& p) {
  torch::NoGradGuard ng;
  const BodyModel& bm = models.body(p.gender);
  auto betas = at::tensor(p.betas).reshape({1, -1});
  auto placed = placeBodies(models, {p.gender}, betas, at::tensor(p.params).reshape({1, -1}),
                            at::tensor(std::vector<float>{p.start[0], p.start[1]}).reshape({1, 2}),
                            at::tensor(std::vector<float>{p.facing}),
                            at::tensor(std::vector<float>{p.start[2]}));
  auto verts = bm.forward(BodyShape{betas, {}}, BodyPose::fromParams93(placed)).vertices;
  auto mk = verts.index_select(1, at::tensor(models.markers().vertex_ids, at::kLong)).contiguous();
  const LimbCapsules limbs = limbCapsules(models.markers(), c.avoid.limb_radius);
  StartPoseFit f;
  const ScenePenetration pen = scenePenetration(map, mk, models.markers().footIndices(), &limbs);
  f.depth = pen.depth[0];
  f.feet_off = pen.off_walkable[0];
  // Every vertex too: a toe or a shoulder between markers goes through a wall where the
  // markers and capsules stay clear, and the first frame of the motion is this pose.
  f.vertex_depth = scenePenetration(map, verts, {}).depth[0];
  f.score = std::max(f.depth, f.vertex_depth) - static_cast<float>(c.avoid.penetration_slack);
  const float* q = mk.data_ptr<float>();
  f.clearance = 1e9f;
  for (int64_t k = 0; k < mk.size(1); ++k)
    f.clearance = std::min(f.clearance, map.obstacleDistance(q[3 * k], q[3 * k + 1], q[3 * k + 2]));
  if (c.avoid.start_clearance > 0)
    f.score = std::max(f.score, static_cast<float>(c.avoid.start_clearance) - f.clearance);
  // A foot off the walkable area too: a prior pose with a leg swung back puts the heel
  // through a wall (past its thickness, where no obstacle is seen), and every candidate of
  // that body is then rejected for the foot (seed 1's room 000, body 63: it never moved).
  f.score = std::max(f.score, f.feet_off - static_cast<float>(c.avoid.walkable_slack));
  return f;
}

StartPoseFit fitStartPose(const PopulateConfig& c, InferenceModels& models, const SceneMap& map,
                          uint64_t seed, Plan& p) {
  StartPoseFit best = startPoseFit(c, models, map, p);
  std::mt19937_64 rng(seed);
  Plan trial = p;
  for (int k = 0; k < c.avoid.start_fit && best.score > 0; ++k) {
    // A fresh pose only: the betas drawn with it (spread 0) are not used.
    trial.params = sampleRandomBody(models, p.gender, 0, rng, c.start_pose_std).params;
    const StartPoseFit f = startPoseFit(c, models, map, trial);
    if (f.score < best.score) best = f, p.params = trial.params;
  }
  return best;
}

std::vector<Plan> planBodies(const PopulateConfig& c, InferenceModels& models, const NavMesh& nav,
                             const SceneMap& map, const NavMesh* wide) {
  const double max_h = c.scene.bake.max_climb + 0.05;
  // Random starts and goals keep clear of earlier bodies' (bodies stand at their goals).
  const double gap = c.interact ? c.avoid.min_separation + 0.1 : 0;
  std::vector<std::array<float, 3>> starts, goals;
  std::vector<Plan> plans(c.num_bodies);
  const std::vector<Gender> have = randomGenders(models);
  for (int i = 0; i < c.num_bodies; ++i) {
    Plan& p = plans[i];
    std::mt19937_64 rng(c.seed * 1000003ull + static_cast<uint64_t>(i));
    RandomBody rb =
        sampleRandomBody(models, have[rng() % have.size()], c.betas_std, rng, c.start_pose_std);
    p.gender = rb.gender;
    p.betas = std::move(rb.betas);
    p.params = std::move(rb.params);
    const bool given = !c.starts.empty() || !c.goals.empty();
    for (int tries = 0; tries < 300; ++tries) {
      if (!c.starts.empty()) {
        p.start[0] = static_cast<float>(c.starts[i][0]),
        p.start[1] = static_cast<float>(c.starts[i][1]);
        if (!nav.heightAt(p.start[0], p.start[1], &p.start[2], 0.3f)) p.start[2] = 0;
      } else if (!spacedRandomPoint(nav, rng, p.start, max_h, starts, gap)) {
        throw IoError(c.scene.mesh + ": no walkable navmesh point found for starts");
      }
      if (!c.goals.empty()) {
        p.goal[0] = static_cast<float>(c.goals[i][0]),
        p.goal[1] = static_cast<float>(c.goals[i][1]);
        if (!nav.heightAt(p.goal[0], p.goal[1], &p.goal[2], 0.3f)) p.goal[2] = 0;
      } else {
        spacedRandomPoint(nav, rng, p.goal, max_h, goals, gap);
      }
      p.path = nav.findPath(p.start, p.goal);
      if (given || (p.path.status == PathStatus::Ok && p.path.length() >= c.min_path)) break;
    }
    if (p.path.status == PathStatus::Ok) p.reference_length = p.path.length();
    if (wide && p.path.status == PathStatus::Ok) {
      // A start or goal nearer to furniture than the wide radius lies off the wide navmesh
      // by the difference of the radii: within that (and a bake cell) it still joins.
      const float reach = static_cast<float>(c.avoid.plan_radius - c.scene.bake.agent_radius +
                                             c.scene.bake.cell_size);
      p.wide = widePath(*wide, p, reach, p.path);
    }
    if (c.avoid.enabled && !c.crowd.enabled) {
      // Corners of the straight path lie on the navmesh edge, agent_radius from the
      // geometry: too close for a swinging arm. Move them off the obstacles (the waypoint
      // follower heads for them; the crowd plans its own way).
      const float want = static_cast<float>(c.scene.bake.agent_radius + c.avoid.clearance);
      for (size_t k = 3; k + 3 < p.path.points.size(); k += 3)
        map.pushAway(p.path.points[k], p.path.points[k + 1], want, 0.5f);
    }
    if (!c.starts.empty()) {
      const float off = nav.distanceOff(p.start[0], p.start[1]);
      if (off > c.scene.bake.agent_radius) {
        char why[160];
        std::snprintf(why, sizeof(why), "start (%.2f, %.2f) is %.2f m off the navmesh", p.start[0],
                      p.start[1], off);
        p.path = NavPath{};
        p.path.message = why;
      }
    }
    starts.push_back({p.start[0], p.start[1], p.start[2]});
    goals.push_back({p.goal[0], p.goal[1], p.goal[2]});
    if (p.path.points.size() >= 6)
      p.facing =
          std::atan2(p.path.points[4] - p.path.points[1], p.path.points[3] - p.path.points[0]);
    if (c.avoid.start_fit > 0 && p.path.status != PathStatus::NoPath)
      fitStartPose(c, models, map, c.seed * 1000003ull + static_cast<uint64_t>(i) + 0x5742u, p);
  }
  return plans;
}

namespace {

// The bodies of plans `ids` at their starts, facing along their paths.
StartBodies startBodiesOf(InferenceModels& models, const std::vector<Plan>& plans,
                          const std::vector<int>& ids, std::vector<float>& floor) {
  const int64_t B = static_cast<int64_t>(ids.size());
  const int nb = models.body(plans[ids[0]].gender).options().num_betas;
  std::vector<Gender> g;
  std::vector<float> betas, params, xy, facing;
  for (int id : ids) {
    const Plan& p = plans[id];
    g.push_back(p.gender);
    betas.insert(betas.end(), p.betas.begin(), p.betas.end());
    params.insert(params.end(), p.params.begin(), p.params.end());
    xy.insert(xy.end(), {p.start[0], p.start[1]});
    facing.push_back(p.facing);
    floor.push_back(p.start[2]);
  }
  StartBodies sb;
  sb.genders = g;
  sb.betas = at::tensor(betas).reshape({B, nb});
  sb.params = placeBodies(models, g, sb.betas, at::tensor(params).reshape({B, kBodyParams}),
                          at::tensor(xy).reshape({B, 2}), at::tensor(facing), at::tensor(floor));
  return sb;
}

CrowdLeadOptions crowdLeadOptions(const PopulateConfig& c) {
  return {.crowd = c.crowd,
          .avoid = c.avoid.enabled,
          .min_separation = c.avoid.min_separation,
          .goal_thresh = c.goal_thresh,
          .agent_radius = c.scene.bake.agent_radius,
          .scene = c.scene.mesh};
}

PathFollowOptions pathFollowOptions(const PopulateConfig& c) {
  return {.waypoint_thresh = c.waypoint_thresh,
          .lookahead = c.lookahead,
          .avoid = c.avoid.enabled,
          .clearance = c.avoid.clearance,
          .agent_radius = c.scene.bake.agent_radius,
          .min_separation = c.avoid.min_separation,
          .interact = c.interact,
          .goal_radius = c.goal_thresh};
}

// The crowd's re-sync corrections [m] of one primitive into the runs of the bodies not yet
// arrived.
void addCorrections(const std::vector<float>& corrections, const std::vector<int>& ids,
                    std::vector<BodyRun>& runs) {
  for (size_t k = 0; k < ids.size(); ++k) {
    BodyRun& r = runs[ids[k]];
    if (r.arrive_prim >= 0) continue;
    ++r.syncs;
    r.correction_sum += corrections[k];
    r.correction_max = std::max<double>(r.correction_max, corrections[k]);
    r.big_corrections += corrections[k] > BodyRun::kBigCorrection;
  }
}

// avoid.arm_clearance: the candidates' arms pulled in before the body is fitted
// (scene/arm_push.h).
void armPushHook(Synthesizer& synth, const SceneMap& map, const MarkerSet& markers,
                 const AvoidConfig& a) {
  if (!a.enabled || a.arm_clearance <= 0) return;
  ArmPushOptions push;
  push.clearance = static_cast<float>(a.arm_clearance);
  synth.setPredictionHook(
      [&map, arms = armChains(markers), push](at::Tensor& mk) { pushArms(map, arms, push, mk); });
}

// The latents of a batch: the policies' (rl/policy_latent.h; a policy that sees the floor
// gets the scene's walkability map), else z ~ N(0, s^2 I).
struct BatchLatents {
  GaussianLatent gauss;
  PolicyLatents policies;
  BatchLatents(const Policies& p, const SceneMap& map, uint64_t seed, double latent_std,
               double fast_share)
      : gauss(seed, latent_std),
        policies(p.main, p.fast, fast_share, seed, false, [&map](const GammaPolicyOptions& o) {
          return std::make_unique<WalkabilityMap>(map, o.map_cells(), o.map_extent(),
                                                  o.map_margin());
        }) {}
  LatentSource& source() {
    LatentSource* s = policies.source();
    return s ? *s : gauss;
  }
};

// How deep each body's first node is in the scene now (and, with avoid.pelvis_slack, how
// far its pelvis `cur` [3B] is off the navmesh): candidates may not go deeper.
ScenePenetration penetrationNow(const Synthesizer& synth, const SceneMap& map,
                                const std::vector<int64_t>& feet, const LimbCapsules& limbs,
                                const std::vector<float>& cur, const AvoidConfig& avoid) {
  const int64_t B = synth.numBodies();
  ScenePenetration now = scenePenetration(
      map, synth.seedBodyMarkers().index_select(0, at::arange(B, at::kLong) * synth.nodesPerBody()),
      feet, &limbs);
  if (avoid.pelvis_slack > 0) {
    now.pelvis_off.resize(B);
    for (int64_t k = 0; k < B; ++k)
      now.pelvis_off[k] = map.navmeshDistance(cur[3 * k], cur[3 * k + 1]);
  }
  return now;
}

// The scene terms the candidates are judged by: without `avoid`, only the
// pelvis-off-navmesh cost (no rejection).
AvoidConfig candidateAvoid(const AvoidConfig& a) {
  AvoidConfig avoid = a;
  if (!avoid.enabled) {
    avoid.penetration_slack = avoid.walkable_slack = 1e9;
    avoid.weight_clearance = 0;
  }
  return avoid;
}

std::unique_ptr<PathFollower> pathFollower(const Population& w, const std::vector<int>& ids,
                                           uint64_t batch_seed) {
  std::vector<NavPath> paths;
  for (int id : ids) paths.push_back(w.plans[id].path);
  return std::make_unique<PathFollower>(pathFollowOptions(w.c), w.nav, w.map, std::move(paths),
                                        batch_seed ^ 0xde70u);
}

}  // namespace

double simulateBatch(const Population& w, const Policies& policies, const std::vector<int>& ids,
                     uint64_t batch_seed, std::vector<SynthesizedSequence>& seqs,
                     std::vector<BodyRun>& runs, const std::function<void(int64_t)>& progress) {
  const PopulateConfig& c = w.c;
  InferenceModels& models = w.models;
  const NavMesh& nav = w.nav;
  const SceneMap& map = w.map;
  const std::vector<Plan>& plans = w.plans;
  const int64_t B = static_cast<int64_t>(ids.size());
  std::vector<float> floor;  // the start's floor height per body, then the current one
  const StartBodies sb = startBodiesOf(models, plans, ids, floor);
  const auto t0 = Clock::now();
  Synthesizer synth(models, c.synthesis, c.search, true);
  synth.start(sb);
  armPushHook(synth, map, models.markers(), c.avoid);
  BatchLatents latents(policies, map, batch_seed, c.synthesis.latent_std, c.fast_share);
  LatentSource& lat = latents.source();

  const AvoidConfig avoid = candidateAvoid(c.avoid);
  const std::vector<int64_t> feet = models.markers().footIndices();
  int first = 1;  // seed frames of the level being drawn
  auto hold = at::zeros({B}, at::kBool);
  at::Tensor settled = hold;  // [B] bodies at their goals that stay there this level
  StepHooks hooks;
  at::Tensor scene_rejected;  // [B] after each level: stood because of the scene
  hooks.scene_rejected = &scene_rejected;
  int64_t redraws = 0;  // bodies drawn again, all levels
  ScenePenetration now;
  const LimbCapsules limbs =
      limbCapsules(models.markers(), c.avoid.enabled ? c.avoid.limb_radius : 0);
  std::vector<float> track(3 * B);  // where the crowd's plan is at the primitive's end
  const bool tracking = c.crowd.enabled && c.crowd.weight_track > 0;
  std::vector<float> cur(3 * B), prev(3 * B), ends, starts;
  hooks.cost = [&](const at::Tensor& mk, const at::Tensor& jt, const std::vector<int64_t>& who) {
    auto cost = sceneCandidateCost({map, feet, avoid, &limbs, ends.data()}, mk, jt, first,
                                   c.avoid.enabled ? &now : nullptr, &who);
    if (tracking) cost += trackCost(jt, track.data(), who, c.crowd.weight_track);
    return cost;
  };
  GaussianLatent escape(batch_seed ^ 0x5eedull);
  if (c.avoid.enabled) {
    hooks.resample = c.avoid.resample;
    hooks.resample_latents = &escape;
    if (c.avoid.min_separation > 0 && B > 1 && c.interact)
      hooks.select = [&](at::Tensor& cost, const at::Tensor& jt) {
        auto nodes = synth.pelvis().narrow(1, 0, 2).reshape({B, -1, 2});
        return separationSelect(cost, jt, nodes, settled, first, c.search.keep,
                                c.avoid.min_separation, c.avoid.personal_space);
      };
  }
  auto readPelvis = [&](std::vector<float>& out) {
    auto pel = synth.pelvis().contiguous();
    const float* q = pel.data_ptr<float>();
    const int64_t npb = synth.nodesPerBody();
    for (int64_t k = 0; k < B; ++k) std::copy(q + 3 * k * npb, q + 3 * k * npb + 3, &out[3 * k]);
  };
  readPelvis(cur);
  for (int id : ids) {
    const auto& pts = plans[id].path.points;
    ends.insert(ends.end(), pts.end() - 3, pts.end());
    starts.insert(starts.end(), plans[id].start, plans[id].start + 3);
  }
  auto start_mk = synth.seedBodyMarkers().contiguous();  // [B,K,3]: one node per body yet
  // Who leads: the crowd (crowd.enabled), or each body's navmesh waypoints.
  std::unique_ptr<CrowdLead> lead;
  std::unique_ptr<PathFollower> follow;
  if (c.crowd.enabled)
    lead = std::make_unique<CrowdLead>(
        crowdLeadOptions(c), nav, map,
        CrowdBodies{starts, cur, start_mk.data_ptr<float>(), start_mk.size(1), ends, ids});
  else
    follow = pathFollower(w, ids, batch_seed);
  auto goal = at::zeros({B, 3}), fl = at::tensor(floor);
  const int64_t P = primitivesFor(c.max_seconds, c.synthesis.use_2frame);
  const double stop = c.stop_thresh > 0 ? std::min(c.stop_thresh, c.goal_thresh) : c.goal_thresh;
  bool* H = hold.data_ptr<bool>();
  std::vector<uint8_t> wait(B, 0), stood(B, 0);
  std::vector<int> stuck_run(B, 0);  // primitives in a row the scene stood each body
  std::vector<float> corrections;
  double last_dt = 0;
  for (int64_t d = 0; d < P; ++d) {
    first = static_cast<int>(synth.seedMarkers().size(1));
    readPelvis(cur);
    if (lead) lead->sync(cur, prev, last_dt, corrections);
    if (lead && d > 0) addCorrections(corrections, ids, runs);
    last_dt = static_cast<double>(kPrimitiveFrames - first) / Synthesizer::kFps;
    if (lead)
      lead->plan(cur, last_dt, H, stood, goal.data_ptr<float>(), wait, track.data());
    else
      follow->level(cur, fl.data_ptr<float>(), H, goal.data_ptr<float>());
    // (A body at its goal that gives way to another moves this level: crowd.give_way.)
    auto yielding = [&](int64_t k) { return lead && lead->yielding(static_cast<int>(k)); };
    settled = at::empty({B}, at::kBool);
    for (int64_t k = 0; k < B; ++k) settled.data_ptr<bool>()[k] = H[k] && !yielding(k);
    // (Bodies whose plan waits stand too.)
    hooks.hold = settled | at::from_blob(wait.data(), {B}, at::kByte).to(at::kBool);
    if (c.avoid.enabled) {
      now = penetrationNow(synth, map, feet, limbs, cur, c.avoid);
      growStuckSlack(now, stuck_run, c.avoid);
    }
    if (!c.avoid.redraw_stuck && scene_rejected.defined()) {
      hooks.no_redraw = scene_rejected.clone();
      for (int64_t k = 0; k < B; ++k) hooks.no_redraw.data_ptr<bool>()[k] &= stood[k] != 0;
    }
    const PrimitiveLevel& lv = populationStep(synth, lat, goal, fl, hooks, &redraws);
    auto held = lv.held.contiguous();
    prev = cur;
    readPelvis(cur);
    bool all = true;
    for (int64_t k = 0; k < B; ++k) {
      BodyRun& r = runs[ids[k]];
      if (H[k] && !yielding(k)) continue;
      const bool still = held.data_ptr<bool>()[k];
      stood[k] = still && !wait[k];
      if (r.arrive_prim < 0) (wait[k] ? r.waited : r.stood) += still;
      if (r.arrive_prim < 0 && still && !wait[k])
        r.stood_scene += scene_rejected.data_ptr<bool>()[k];
      stuck_run[k] = still && !wait[k] && scene_rejected.data_ptr<bool>()[k] ? stuck_run[k] + 1 : 0;
      if (follow) follow->stood(static_cast<int>(k), still);
      const float px = cur[3 * k], py = cur[3 * k + 1];
      float h;
      if (nav.heightAt(px, py, &h, 0.3f)) fl[k] = h;
      // (A body stepping aside for another comes back before it stands again.)
      // Reached within goal_thresh; it stands once within stop_thresh (at most that) and,
      // with stop_speed, once it moved slower than that over the primitive.
      const double dist = std::hypot(px - ends[3 * k], py - ends[3 * k + 1]);
      if ((!follow || !follow->detouring(static_cast<int>(k))) && dist < c.goal_thresh) {
        if (r.arrive_prim < 0) r.arrive_prim = d;
        const double speed = std::hypot(px - prev[3 * k], py - prev[3 * k + 1]) / last_dt;
        if (dist < stop && (c.stop_speed <= 0 || speed < c.stop_speed)) {
          H[k] = true;
          if (lead) lead->arrive(static_cast<int>(k));
        }
      }
      all = all && H[k];
    }
    progress((d + 1) * B);
    if (all) break;
  }
  auto out = synth.finish();
  for (int64_t k = 0; k < B; ++k) seqs[ids[k]] = std::move(out[k]);
  runs[ids[0]].redraws += redraws;
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

namespace {

// The scene's navmesh baked again for another agent radius.
std::unique_ptr<NavMesh> bakeForRadius(const PopulateConfig& c, const SceneMesh& scene,
                                       double radius) {
  NavmeshConfig bake = c.scene.bake;
  bake.agent_radius = radius;
  return std::make_unique<NavMesh>(NavMesh::bake(scene, bake));
}

}  // namespace

std::unique_ptr<NavMesh> planNavmesh(const PopulateConfig& c, const SceneMesh& scene) {
  if (!c.avoid.enabled || c.crowd.enabled || c.avoid.plan_radius <= c.scene.bake.agent_radius)
    return nullptr;
  try {
    return bakeForRadius(c, scene, c.avoid.plan_radius);
  } catch (const IoError&) {
    // The scene's own bake succeeded, so the wider one failed for want of floor (Recast
    // left no polygon): plan on the scene's navmesh.
    return nullptr;
  }
}

std::unique_ptr<NavMesh> measureNavmesh(const PopulateConfig& c, const SceneMesh& scene) {
  if (c.scene.measure_radius <= 0 || c.scene.measure_radius == c.scene.bake.agent_radius)
    return nullptr;
  return bakeForRadius(c, scene, c.scene.measure_radius);
}

}  // namespace populate_detail

namespace {

using namespace populate_detail;

NavMesh sceneNavmesh(const PopulateConfig& c, const SceneMesh& scene, double* bake_s) {
  *bake_s = 0;
  if (!c.scene.navmesh.empty() && fileExists(c.scene.navmesh)) {
    NavMesh n = NavMesh::load(c.scene.navmesh);
    if (n.bakedFor(c.scene.bake)) return n;  // else baked again below, and saved over it
  }
  NavMesh n = NavMesh::bake(scene, c.scene.bake);
  *bake_s = n.bakeSeconds();
  if (!c.scene.navmesh.empty()) n.save(c.scene.navmesh);
  return n;
}

// Every body from the rank that made it (its batch's owner) to all ranks.
void gatherBodies(const PopulateConfig& c, const std::vector<int>& active,
                  std::vector<SynthesizedSequence>& seqs, std::vector<BodyRun>& runs) {
  const int rank = dist::rank();
  for (size_t j = 0; j < active.size(); ++j) {
    const int owner = dist::ownerOf(j, c.batch);
    SynthesizedSequence& s = seqs[active[j]];
    BodyRun& r = runs[active[j]];
    const bool mine = owner == rank;
    std::vector<at::Tensor*> fields = {
        &s.betas,    &s.params,   &s.markers, &s.prim_markers, &s.prim_blended, &s.prim_params,
        &s.transf_R, &s.transf_t, &s.z,       &s.cost};
    for (at::Tensor* f : fields) *f = dist::shareFrom(mine ? *f : at::Tensor(), owner);
    // gender, arrival, primitives stood and waited, redraws, syncs, big corrections,
    // primitives stood because of the scene
    auto small = at::zeros({8}, at::kLong);
    auto corr = at::zeros({2}, at::kDouble);  // correction sum and largest
    if (mine) {
      small[0] = static_cast<int64_t>(s.gender);
      small[1] = r.arrive_prim;
      small[2] = r.stood;
      small[3] = r.redraws;
      small[4] = r.waited;
      small[5] = r.syncs;
      small[6] = r.big_corrections;
      small[7] = r.stood_scene;
      corr[0] = r.correction_sum;
      corr[1] = r.correction_max;
    }
    auto th = dist::shareFrom(
        mine ? at::tensor(std::vector<int64_t>(s.t_his.begin(), s.t_his.end()), at::kLong)
             : at::Tensor(),
        owner);
    small = dist::shareFrom(small, owner);
    corr = dist::shareFrom(corr, owner);
    s.gender = static_cast<Gender>(small[0].item<int64_t>());
    r.arrive_prim = small[1].item<int64_t>();
    r.stood = small[2].item<int64_t>();
    r.redraws = small[3].item<int64_t>();
    r.waited = small[4].item<int64_t>();
    r.syncs = small[5].item<int64_t>();
    r.big_corrections = small[6].item<int64_t>();
    r.stood_scene = small[7].item<int64_t>();
    r.correction_sum = corr[0].item<double>();
    r.correction_max = corr[1].item<double>();
    s.t_his.assign(th.data_ptr<int64_t>(), th.data_ptr<int64_t>() + th.numel());
  }
}

}  // namespace

PopulateResult runPopulate(const PopulateConfig& c, bool quiet) {
  torch::NoGradGuard ng;
  PopulateResult res;
  InferenceModels models = InferenceModels::load(c.models, c.body, c.markers, true);
  SceneMesh scene = loadSceneObj(c.scene.mesh, c.scene.y_up);
  NavMesh nav = sceneNavmesh(c, scene, &res.bake_seconds);
  auto tm = std::chrono::steady_clock::now();
  const SceneMap map = SceneMap::build(scene, nav, c.scene.bake, c.avoid.map_cell);
  res.map_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - tm).count();
  ensureDirectory(c.output_dir);
  const std::string yaml = toYaml(c);
  // Data parallel: every rank plans all bodies (cheap, seeded per body), synthesises the
  // batches b with b % world == rank (the same motion one process makes), then rank 0
  // gathers every body and writes all outputs.
  const int rank = dist::rank(), world = dist::world();
  const bool show = !quiet && rank == 0;
  if (rank == 0) writeFileAtomic(c.output_dir + "/config.yaml", yaml);

  // Plan, then simulate in batches; bodies without a path stay out.
  const std::unique_ptr<NavMesh> wide = planNavmesh(c, scene);
  const std::vector<Plan> plans = planBodies(c, models, nav, map, wide.get());
  std::vector<int> active;
  for (int i = 0; i < c.num_bodies; ++i)
    if (plans[i].path.status != PathStatus::NoPath) active.push_back(i);
  Policies policies;
  if (!c.policy.empty())
    policies.main = loadGammaPolicy(c.policy, models.numMarkers(), models.zDim());
  if (!c.fast_policy.empty())
    policies.fast = loadGammaPolicy(c.fast_policy, models.numMarkers(), models.zDim());
  const int64_t P = primitivesFor(c.max_seconds, c.synthesis.use_2frame);
  std::vector<SynthesizedSequence> seqs(c.num_bodies);
  std::vector<BodyRun> runs(c.num_bodies);
  Progress prog("populate", static_cast<int64_t>(active.size()) * P, "body-s");
  const Population pop{c, models, nav, map, plans};
  dist::forOwnedBatches(active.size(), c.batch, [&](int64_t bi, int64_t first, int64_t n) {
    const std::vector<int> ids(active.begin() + first, active.begin() + first + n);
    const int64_t done_units = first * P;
    res.wall_seconds += simulateBatch(
        pop, policies, ids, c.seed * 7919ull + bi + 1, seqs, runs, [&](int64_t units) {
          if (show) prog.update(done_units + units, (done_units + units) * 0.2);
        });
  });
  if (show) prog.finish();
  if (world > 1) {
    gatherBodies(c, active, seqs, runs);
    auto wall = at::full({1}, res.wall_seconds, at::kDouble);
    dist::allreduceMax(wall);
    res.wall_seconds = wall[0].item<double>();
    if (rank > 0) return res;  // rank 0 writes everything
  }
  writePopulation(pop, scene, seqs, runs, yaml, res);
  return res;
}

}  // namespace gm
