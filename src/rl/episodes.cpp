#include "rl/episodes.h"

#include <torch/torch.h>

#include <cmath>
#include <random>

#include "core/error.h"
#include "core/layout.h"
#include "infer/latent.h"
#include "infer/models.h"
#include "infer/realism.h"
#include "infer/start.h"
#include "rl/episode_world.h"
#include "rl/rewards.h"

namespace gm {

Episodes makeEpisodes(InferenceModels& models, const PolicyEnvConfig& env, uint64_t seed,
                      int64_t first, int64_t E, EpisodeWorld* world) {
  torch::NoGradGuard ng;
  Episodes ep;
  ep.episodes = E;
  ep.clones = env.clones;
  std::vector<Gender> genders;
  std::vector<float> betas, params, facing, goals, xy, floor;
  const EpisodePlacement where =
      world ? world->place(seed, first, E, env.clones) : EpisodePlacement{};
  const std::vector<Gender> have = randomGenders(models);
  const int nb = models.body(have[0]).options().num_betas;
  for (int64_t e = first; e < first + E; ++e) {
    std::mt19937_64 rng(seed * 2654435761ull + static_cast<uint64_t>(e) * 97 + 13);
    std::uniform_real_distribution<float> uni(-0.5f, 0.5f), ang(-M_PI, M_PI);
    const Gender g = have[rng() % have.size()];
    const RandomBody rb = sampleRandomBody(models, g, env.betas_std, rng);
    const std::vector<float>& b = rb.betas;
    const std::vector<float>& p = rb.params;
    // Goal uniform over the area (or over the configured distance band), not already
    // reached at the start.
    float gx = 0, gy = 0;
    for (int tries = 0; !world && tries < 10000; ++tries) {
      gx = static_cast<float>(env.area) * uni(rng);
      gy = static_cast<float>(env.area) * uni(rng);
      const double d = std::hypot(gx, gy);
      if (d > env.goal_thresh && d >= env.goal_min && (env.goal_max <= 0 || d <= env.goal_max))
        break;
    }
    float f = ang(rng), sx = 0, sy = 0, sz = 0, gz = 0;
    if (world) {
      const size_t i = static_cast<size_t>(e - first);
      sx = where.start[2 * i], sy = where.start[2 * i + 1], sz = where.floor[i];
      f = where.facing[i];
      gx = where.goal[3 * i], gy = where.goal[3 * i + 1], gz = where.goal[3 * i + 2];
    }
    for (int c = 0; c < env.clones; ++c) {
      genders.push_back(g);
      betas.insert(betas.end(), b.begin(), b.end());
      params.insert(params.end(), p.begin(), p.end());
      facing.push_back(f);
      xy.insert(xy.end(), {sx, sy});
      floor.push_back(sz);
      goals.insert(goals.end(), {gx, gy, gz});
    }
  }
  const int64_t n = static_cast<int64_t>(genders.size());
  ep.bodies.genders = genders;
  ep.bodies.betas = at::tensor(betas).reshape({n, nb});
  ep.bodies.params =
      placeBodies(models, genders, ep.bodies.betas, at::tensor(params).reshape({n, kBodyParams}),
                  at::tensor(xy).reshape({n, 2}), at::tensor(facing), at::tensor(floor));
  ep.goals = at::tensor(goals).reshape({n, 3});
  return ep;
}

RolloutOptions rolloutOptions(const PolicyEnvConfig& env, RolloutOptions::Stop stop,
                              const RewardConfig& reward) {
  RolloutOptions o;
  o.reward = reward;
  o.goal_thresh = env.goal_thresh;
  o.area = env.area;
  o.bonus_range = env.bonus_range;
  o.max_depth = env.max_depth;
  o.stop = stop;
  return o;
}

Rollout runEpisodes(Synthesizer& synth, LatentSource& latents, const Episodes& ep,
                    const RolloutOptions& o, PosePrior* prior) {
  torch::NoGradGuard ng;
  Rollout r;
  const int64_t B = synth.numBodies(), E = ep.episodes;
  const int64_t bodies_per_episode = B / E;
  at::Tensor alive, min_dist, reached, done_ep = at::zeros({E}, at::kBool);
  std::vector<at::Tensor> bonus_dist;  // min distance per node, reindexed each step
  GAMMA_CHECK(!o.world || synth.nodesPerBody() == 1,
              "episodes in rooms run without search (one node per body)");
  for (int d = 0; d < o.max_depth; ++d) {
    // In rooms the policy heads for each body's next waypoint; else for the goal.
    const at::Tensor heading = o.world ? o.world->heading(synth.pelvis()) : ep.goals;
    const PrimitiveLevel& lv = synth.step(latents, heading);
    const int64_t NB = lv.params.size(0), npb = NB / B;
    StepRewards sr =
        stepRewards(lv, heading.repeat_interleave(npb, 0), o.reward, prior, Synthesizer::kFps);
    if (o.world) {
      // Reaching is judged at the final goal; the collision term is DIMOS's.
      auto goal = ep.goals.repeat_interleave(npb, 0);
      auto last = lv.joints.select(1, lv.joints.size(1) - 1).select(1, 0);  // pelvis [NB,3]
      sr.dist = (last.narrow(1, 0, 2) - goal.narrow(1, 0, 2)).norm(2, 1);
      if (o.reward.weight_collision > 0) {
        auto feet = lv.blended.index_select(2, at::tensor(o.feet, at::kLong));
        sr.total = sr.total + o.reward.weight_collision * o.world->collision(feet);
      }
    }
    auto node_ep = at::arange(NB, at::kLong).div(npb * bodies_per_episode, "floor");
    if (d == 0) {
      alive = at::ones({NB}, at::kBool);
      min_dist = sr.dist;
      reached = at::full({NB}, -1, at::kLong);
    } else {
      alive = alive.index_select(0, lv.parent);
      min_dist = at::minimum(min_dist.index_select(0, lv.parent), sr.dist);
      reached = reached.index_select(0, lv.parent);
    }
    alive = alive & ~done_ep.index_select(0, node_ep);
    auto at_goal = sr.dist <= o.goal_thresh;
    reached = at::where((reached < 0) & at_goal & alive, at::full_like(reached, d + 1), reached);
    r.reward.push_back(sr.total);
    r.alive.push_back(alive.clone());
    r.contact.push_back(contactScore(lv.blended, 0.0, ContactOptions{}));
    r.t_his.push_back(lv.t_his);
    r.final_dist =
        d == 0 ? sr.dist : at::where(alive, sr.dist, r.final_dist.index_select(0, lv.parent));
    r.steps = d + 1;
    bonus_dist.push_back(min_dist);
    if (o.stop == RolloutOptions::Stop::CloneAtGoal) {
      alive = alive & ~at_goal;
      if (!alive.any().item<bool>()) break;
    } else if (o.stop == RolloutOptions::Stop::EpisodeAtGoal) {
      auto hit = at::zeros({E}, at::kLong).index_add_(0, node_ep, (at_goal & alive).to(at::kLong));
      done_ep = done_ep | (hit > 0);
      if (done_ep.all().item<bool>()) break;
    }
  }
  r.min_dist = min_dist;
  r.reached_step = reached;
  // Eq. 9: the bonus from each node's closest approach, added to every step. With
  // search the node identities change, so it uses the distance known at each step.
  const bool stable = synth.nodesPerBody() == 1;
  for (int64_t d = 0; d < r.steps; ++d) {
    auto md = stable ? min_dist : bonus_dist[d];
    r.reward[d] = r.reward[d] + o.reward.weight_goal * goalBonus(md, o.bonus_range, o.goal_thresh);
  }
  return r;
}

}  // namespace gm
