#include "infer/synthesizer.h"

#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <exception>
#include <numeric>
#include <thread>

#include "core/error.h"
#include "core/layout.h"
#include "core/runtime.h"
#include "infer/latent.h"
#include "infer/models.h"

namespace gm {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The candidate rows of `bodies` when every body has m: [bodies.size() * m], body-major.
at::Tensor candidateRows(const std::vector<int64_t>& bodies, int64_t m) {
  return (at::tensor(bodies, at::kLong).unsqueeze(1) * m + at::arange(m, at::kLong)).reshape({-1});
}

// Hip-frame forward (y) axis from joints [N,3,3] (pelvis, left hip, right hip).
at::Tensor facingOf(const at::Tensor& j) {
  return canonicalFrame(j).R.select(2, 1);  // [N,3]
}

}  // namespace

SearchCostTerms searchCost(const at::Tensor& markers, const at::Tensor& floor,
                           const at::Tensor& pelvis_last, const at::Tensor& facing_last,
                           const at::Tensor& goal, const SearchConfig& c, double fps) {
  SearchCostTerms t;
  const int64_t N = markers.size(0), L = markers.size(1);
  auto z = markers.select(-1, 2).reshape({N, -1}) - floor.unsqueeze(1);
  t.floor = (z.amin(1).abs() - c.floor_slack).clamp_min(0);
  // Central differences, h = 1/fps: speed of frame f from f-1 and f+1.
  auto v = (markers.narrow(1, 2, L - 2) - markers.narrow(1, 0, L - 2)).norm(2, -1) * (fps / 2);
  if (c.contact_markers == "feet") {
    // Per frame: the slowest foot marker within floor_slack of the floor, as the skating
    // ratio counts (a frame with no such marker costs nothing).
    auto near = z.reshape({N, L, -1}).narrow(1, 1, L - 2).abs() < c.floor_slack;  // [N,L-2,K]
    auto vmin = v.masked_fill(~near, 1e9).amin(2);                                // [N,L-2]
    auto any = near.any(2);
    auto excess = (vmin - c.speed_slack).clamp_min(0).masked_fill(~any, 0);
    t.skate = excess.sum(1) / any.sum(1).clamp_min(1);
  } else {
    t.skate = (v.reshape({N, -1}).amin(1) - c.speed_slack).clamp_min(0);
  }
  t.total = c.weight_floor * t.floor + c.weight_skate * t.skate;
  if (goal.defined()) {
    auto d = (goal - pelvis_last).narrow(1, 0, 2);
    auto dist = d.norm(2, 1);
    auto dir = d / dist.unsqueeze(1).clamp_min(1e-6);
    auto cosf = (facing_last.narrow(1, 0, 2) * dir).sum(1);
    t.goal = dist;
    t.facing = 1 - cosf;
    t.total = t.total + c.weight_goal * t.goal + c.weight_facing * t.facing;
    if (c.weight_goal_near > 0 && c.goal_near > 0)
      t.total = t.total + c.weight_goal_near * dist.clamp_max(c.goal_near);
  } else {
    t.goal = at::zeros({N}, markers.options());
    t.facing = at::zeros({N}, markers.options());
  }
  return t;
}

void blendFirstFrameJump(at::Tensor& p, int t) {
  if (p.size(1) < t + 3) return;
  auto pose = p.narrow(2, 6, p.size(2) - 6);
  pose.select(1, t).copy_((pose.select(1, t - 1) + pose.select(1, t + 1)) * 0.5);
  pose.select(1, t + 1).copy_((pose.select(1, t) + pose.select(1, t + 2)) * 0.5);
}

Synthesizer::Synthesizer(InferenceModels& models, const SynthesisConfig& synthesis,
                         const SearchConfig& search, bool record_markers)
    : models_(models), syn_(synthesis), search_(search), record_markers_(record_markers) {
  marker_ids_ = models_.markers().vertex_ids;
  feet_idx_ = at::tensor(models_.markers().footIndices(), at::kLong);
  // Workers multiply side by side; OpenBLAS's own pool would make them take turns.
  if (syn_.workers > 1) setBlasThreads(1);
}

void Synthesizer::start(const StartBodies& s) {
  torch::NoGradGuard ng;
  const int64_t B = static_cast<int64_t>(s.genders.size());
  const bool frames = s.params.dim() == 3;
  const int64_t T = frames ? s.params.size(1) : 1;
  GAMMA_CHECK(B > 0 && s.betas.size(0) == B && s.params.size(0) == B &&
                  s.params.size(-1) == kBodyParams && (T == 1 || T == 2),
              "Synthesizer::start: expected B genders, betas [B,nb] and params [B,93] or "
              "[B,T,93] with T 1 or 2");
  GAMMA_CHECK(T == 1 || syn_.use_2frame,
              "Synthesizer::start: a 2-frame (moving) start needs synthesis.use_2frame");
  genders_ = s.genders;
  betas_ = s.betas.to(at::kFloat).contiguous();
  groups_.clear();
  levels_.clear();
  timing_ = {};
  pelvis_offset_ = at::zeros({B, 3});
  for (Gender g : {Gender::Male, Gender::Female, Gender::Neutral}) {
    GenderGroup grp;
    grp.gender = g;
    for (int64_t b = 0; b < B; ++b)
      if (genders_[b] == g) grp.bodies.push_back(b);
    if (grp.bodies.empty()) continue;
    models_.regressor(g);  // a clear error now if this gender has no regressor
    auto idx = at::tensor(grp.bodies, at::kLong);
    grp.betas = betas_.index_select(0, idx);
    const BodyModel& bm = models_.body(g);
    grp.cache = bm.prepare({grp.betas, {}}, marker_ids_);
    grp.pelvis_offset = bm.pelvisOffset({grp.betas, {}});
    pelvis_offset_.index_copy_(0, idx, grp.pelvis_offset);
    groups_.push_back(std::move(grp));
  }
  // The start: one static seed frame per body, or two (a moving start: the 2-frame model
  // continues their motion from the first primitive on).
  auto params = s.params.to(at::kFloat).reshape({B, T, kBodyParams}).contiguous();
  at::Tensor markers, joints;
  forwardKinematics(params, 1, markers, joints);
  seed_markers_ = markers;  // [B,T,K,3]
  seed_params_ = params;
  seed_joints_ = joints;
  anchor_ = markers.narrow(1, 0, 1).select(-1, 2).reshape({B, -1}).amin(1);
  nodes_per_body_ = 1;
  t_his_ = static_cast<int>(T);
}

at::Tensor Synthesizer::nodeBodyIndex(int64_t per_body) const {
  return at::arange(numBodies(), at::kLong).repeat_interleave(per_body);
}

Synthesizer::GroupRows Synthesizer::groupRows(const GenderGroup& g, int64_t m,
                                              const std::vector<int64_t>* bodies) const {
  GroupRows r;
  std::vector<int64_t> pos, local;
  for (size_t j = 0; j < g.bodies.size(); ++j) {
    if (!bodies) {
      pos.push_back(g.bodies[j]);
      continue;
    }
    auto it = std::lower_bound(bodies->begin(), bodies->end(), g.bodies[j]);
    if (it == bodies->end() || *it != g.bodies[j]) continue;
    pos.push_back(it - bodies->begin());
    local.push_back(static_cast<int64_t>(j));
  }
  if (pos.empty()) return r;
  r.rows = candidateRows(pos, m);
  if (bodies) r.local = at::tensor(local, at::kLong);
  return r;
}

void Synthesizer::forwardKinematics(const at::Tensor& params, int64_t m, at::Tensor& markers,
                                    at::Tensor& joints, const std::vector<int64_t>* bodies) const {
  const int64_t N = params.size(0), L = params.size(1), K = marker_ids_.size();
  markers = at::empty({N, L, K, 3});
  joints = at::empty({N, L, 3, 3});
  for (const auto& g : groups_) {
    const GroupRows gr = groupRows(g, m, bodies);
    if (!gr.rows.defined()) continue;
    const auto& rows = gr.rows;
    ShapeCache cache = g.cache;
    if (gr.local.defined()) {
      cache.joints_rest = cache.joints_rest.index_select(0, gr.local);
      cache.verts_rest = cache.verts_rest.index_select(0, gr.local);
    }
    auto p = params.index_select(0, rows).reshape({-1, kBodyParams});
    BodyOutput o = models_.body(g.gender).forwardSelected(cache, BodyPose::fromParams93(p));
    const int64_t n = rows.size(0);
    markers.index_copy_(0, rows, o.vertices.reshape({n, L, K, 3}));
    joints.index_copy_(0, rows, o.joints.narrow(1, 0, 3).reshape({n, L, 3, 3}));
  }
}

at::Tensor Synthesizer::regress(const at::Tensor& y, int64_t m,
                                const std::vector<int64_t>* bodies) const {
  const int64_t N = y.size(0), P = y.size(1);
  auto out = at::empty({N, P, kBodyParams});
  for (const auto& g : groups_) {
    const GroupRows gr = groupRows(g, m, bodies);
    if (!gr.rows.defined()) continue;
    auto x = y.index_select(0, gr.rows).reshape({-1, y.size(2)});
    const auto& gb = gr.local.defined() ? g.betas.index_select(0, gr.local) : g.betas;
    auto p = models_.regressor(g.gender)->forward(x, gb.repeat_interleave(m * P, 0));
    out.index_copy_(0, gr.rows, p.reshape({-1, P, kBodyParams}));
  }
  return out;
}

at::Tensor Synthesizer::seedBodyMarkers() const {
  torch::NoGradGuard ng;
  auto p = seed_params_.select(1, seed_params_.size(1) - 1).unsqueeze(1).contiguous();
  at::Tensor markers, joints;
  forwardKinematics(p, nodes_per_body_, markers, joints);
  return markers.select(1, 0);
}

at::Tensor Synthesizer::pelvis() const {
  return seed_joints_.select(1, -1).select(1, 0);
}

void Synthesizer::stand(Level& lv) const {
  const RigidTransform& cf = lv.rows.cf;
  const at::Tensor &x = lv.rows.x, &seed_par_local = lv.rows.seed_par_local;
  const int64_t N = x.size(0), K = marker_ids_.size(), L = kPrimitiveFrames,
                C = N / seed_joints_.size(0);
  const int t = t_his_, P = static_cast<int>(L) - t;
  auto repeatLast = [&](const at::Tensor& seed) {  // [N,t,...] -> [N,L,...]
    std::vector<int64_t> shape(seed.sizes().begin(), seed.sizes().end());
    shape[1] = P;
    return at::cat({seed, seed.narrow(1, t - 1, 1).expand(shape)}, 1);
  };
  Candidates c;
  c.z = at::zeros({N, models_.zDim()});
  c.params = repeatLast(seed_par_local);
  c.pred = repeatLast(x.reshape({N, t, K, 3}));
  c.blended = cf.toWorld(c.pred.reshape({N, L * K, 3})).reshape({N, L, K, 3});
  c.joints = repeatLast(seed_joints_.repeat_interleave(C, 0));
  c.cost = at::zeros({N});
  lv.c = std::move(c);
}

Synthesizer::Candidates Synthesizer::decodeRows(const std::vector<int64_t>& bodies,
                                                const RowInputs& in, bool body_markers,
                                                int64_t per_body, Timing& timing) const {
  torch::NoGradGuard ng;  // (thread-local: workers run this too)
  const int64_t K = marker_ids_.size(), L = kPrimitiveFrames, N = in.x.size(0);
  const int64_t m = N / static_cast<int64_t>(bodies.size());
  const int t = t_his_, P = static_cast<int>(L) - t;
  Candidates c;
  c.z = in.z;
  auto t0 = Clock::now();
  auto& predictor = models_.predictor(t);
  // One seed per node (its children's rows are equal), decoded with each child's z.
  const int64_t C = search_.children;
  const at::Tensor x_node = firstOfRuns(in.x, C);
  at::Tensor goal_features;  // the g-CVAE baseline reads the Eq. 3 goal features too
  if (predictor->options.goal_dim() > 0) {
    GAMMA_CHECK(in.goal_local.defined(),
                "a goal-conditioned predictor (g-CVAE) needs a goal: use it in evaluate control "
                "or populate, not in random generation");
    goal_features = goalFeatures(x_node, firstOfRuns(in.goal_local, C));
  }
  auto y = predictor->decode(x_node, in.z, goal_features);  // [N,P,K*3]
  if (predict_hook_) {
    auto w = in.cf.toWorld(y.reshape({N, P * K, 3})).reshape({N, P, K, 3}).contiguous();
    predict_hook_(w);
    y = in.cf.toLocal(w.reshape({N, P * K, 3})).reshape({N, P, K * 3});
  }
  timing.predictor += since(t0);

  t0 = Clock::now();
  c.params = at::cat({in.seed_par_local, regress(y, m, &bodies)}, 1);
  if (syn_.blend_params) blendFirstFrameJump(c.params, t);
  timing.regressor += since(t0);

  t0 = Clock::now();
  at::Tensor proj, joints;
  forwardKinematics(c.params, m, proj, joints, &bodies);
  timing.body += since(t0);

  t0 = Clock::now();
  c.pred = at::cat({in.x.reshape({N, t, K, 3}), y.reshape({N, P, K, 3})}, 1);
  auto blended = c.pred.clone();
  const double f = syn_.reproj_factor;
  blended.narrow(1, t, P).mul_(1 - f).add_(proj.narrow(1, t, P), f);
  c.blended = in.cf.toWorld(blended.reshape({N, L * K, 3})).reshape({N, L, K, 3});
  // The scene hooks judge the body the output will show: the markers of the regressed
  // parameters, not the blend that seeds the next primitive.
  if (body_markers) c.body = in.cf.toWorld(proj.reshape({N, L * K, 3})).reshape({N, L, K, 3});
  c.joints = in.cf.toWorld(joints.reshape({N, L * 3, 3})).reshape({N, L, 3, 3});
  timing.blend += since(t0);

  t0 = Clock::now();
  if (per_body > search_.keep || in.goal_c.defined() || body_markers) {
    auto jl = c.joints.select(1, L - 1);
    const auto& cm =
        search_.contact_markers == "feet" ? c.blended.index_select(2, feet_idx_) : c.blended;
    c.cost =
        searchCost(cm, in.floor_c, jl.select(1, 0), facingOf(jl), in.goal_c, search_, kFps).total;
  } else {
    c.cost = at::zeros({N});
  }
  timing.search += since(t0);
  return c;
}

Synthesizer::Candidates Synthesizer::decodeSplit(const std::vector<int64_t>& bodies,
                                                 const RowInputs& in, bool body_markers) {
  const int64_t nb = static_cast<int64_t>(bodies.size());
  const int64_t m = in.x.size(0) / std::max<int64_t>(nb, 1);
  // Fewer bodies than workers: each body's rows in `parts` equal shares of whole nodes (a
  // node's children share its seed), one share per worker.
  const int64_t nodes = m / search_.children;
  int64_t parts = 1;
  for (int64_t p = std::min<int64_t>(syn_.workers / std::max<int64_t>(nb, 1), nodes); p > 1; --p)
    if (nodes % p == 0) {
      parts = p;
      break;
    }
  const int64_t W = parts > 1 ? nb * parts : std::min<int64_t>(syn_.workers, nb);
  if (W < 2) return decodeRows(bodies, in, body_markers, m, timing_);
  // Contiguous shares of the rows (body-major), the first on this thread.
  std::vector<std::vector<int64_t>> share(W);
  std::vector<Candidates> out(W);
  std::vector<Timing> times(W);
  for (int64_t w = 0; w < W; ++w) {
    if (parts > 1)
      share[w] = {bodies[w / parts]};
    else
      share[w].assign(bodies.begin() + nb * w / W, bodies.begin() + nb * (w + 1) / W);
  }
  auto rowsOf = [&](int64_t w) {
    const int64_t from = parts > 1 ? w * (m / parts) : (nb * w / W) * m,
                  len = static_cast<int64_t>(share[w].size()) * (m / parts);
    return in.slice(from, len);
  };
  const int intra = at::get_num_threads();
  std::vector<std::thread> pool;
  std::vector<std::exception_ptr> failed(W);
  for (int64_t w = 1; w < W; ++w)
    pool.emplace_back([&, w] {
      try {
        at::set_num_threads(intra);  // a new thread starts with OpenMP's default
        out[w] = decodeRows(share[w], rowsOf(w), body_markers, m, times[w]);
      } catch (...) {
        failed[w] = std::current_exception();
      }
    });
  try {
    out[0] = decodeRows(share[0], rowsOf(0), body_markers, m, times[0]);
  } catch (...) {
    failed[0] = std::current_exception();
  }
  for (auto& th : pool) th.join();
  for (auto& e : failed)
    if (e) std::rethrow_exception(e);
  timing_ += times[0];  // this thread's share: the others ran beside it
  Candidates c;
  for (auto f : Candidates::kFields) {
    if (!(out[0].*f).defined()) continue;
    std::vector<at::Tensor> parts;
    for (const auto& o : out) parts.push_back(o.*f);
    c.*f = at::cat(parts);
  }
  return c;
}

Synthesizer::RowInputs Synthesizer::RowInputs::slice(int64_t from, int64_t len) const {
  auto cut = [&](const at::Tensor& a) { return a.defined() ? a.narrow(0, from, len) : a; };
  return {{cut(cf.R), cut(cf.t)}, cut(x),      cut(z), cut(seed_par_local), cut(goal_c),
          cut(goal_local),        cut(floor_c)};
}

Synthesizer::RowInputs Synthesizer::RowInputs::select(const at::Tensor& rows) const {
  auto pick = [&](const at::Tensor& a) { return a.defined() ? a.index_select(0, rows) : a; };
  return {{pick(cf.R), pick(cf.t)}, pick(x),      pick(z), pick(seed_par_local), pick(goal_c),
          pick(goal_local),         pick(floor_c)};
}

Synthesizer::Candidates Synthesizer::expand(LatentSource& latents, const Level& lv,
                                            const CostHook& extra,
                                            const std::vector<int64_t>* bodies) {
  // The rows of `bodies` only.
  RowInputs in = bodies ? lv.rows.select(candidateRows(*bodies, lv.per_body)) : lv.rows;
  auto t0 = Clock::now();
  LatentRequest req;
  req.t_his = t_his_;
  req.depth = depth();
  req.seed = in.x;
  req.z_dim = models_.zDim();
  req.goal = in.goal_local;
  req.frame_R = in.cf.R;
  req.frame_t = in.cf.t;
  req.repeat = search_.children;  // the children of a node share its seed and goal
  in.z = latents.sample(req);
  timing_.blend += since(t0);

  std::vector<int64_t> all;  // the hook is told whose rows these are
  if (!bodies) {
    all.resize(numBodies());
    std::iota(all.begin(), all.end(), 0);
  }
  const std::vector<int64_t>& who = bodies ? *bodies : all;
  Candidates c = decodeSplit(who, in, static_cast<bool>(extra));
  if (extra) {
    t0 = Clock::now();
    c.cost = c.cost + extra(c.body, c.joints, who);
    c.body = at::Tensor();
    timing_.search += since(t0);
  }
  return c;
}

Synthesizer::Level Synthesizer::prepare(const at::Tensor& goal, const at::Tensor& floor) {
  torch::NoGradGuard ng;
  GAMMA_CHECK(seed_markers_.defined(), "Synthesizer: a level before start()");
  // Without recording, a level's markers live until the next step (rewards read them).
  if (!record_markers_ && !levels_.empty()) {
    levels_.back().blended = at::Tensor();
    levels_.back().joints = at::Tensor();
  }
  const int64_t npb = nodes_per_body_, NB = numBodies() * npb;
  const int64_t C = search_.children, K = marker_ids_.size();
  const int t = t_his_;
  auto t0 = Clock::now();
  Level lv;
  lv.per_body = npb * C;
  lv.floor = floor;
  // Canonical frame of every node from its first seed frame (official: frame 8 of the
  // previous primitive), and the seed in it.
  RigidTransform frame = canonicalFrame(seed_joints_.select(1, 0));
  auto seed_local = frame.toLocal(seed_markers_.reshape({NB, t * K, 3}));
  auto node_body = nodeBodyIndex(npb);
  auto seed_par_local =
      reexpressParams(seed_params_, frame, pelvis_offset_.index_select(0, node_body));
  // Candidates: C children of each node, body-major.
  RowInputs& r = lv.rows;
  r.cf = {frame.R.repeat_interleave(C, 0), frame.t.repeat_interleave(C, 0)};
  r.x = seed_local.reshape({NB, t, K * 3}).repeat_interleave(C, 0);
  if (goal.defined()) {
    r.goal_c = goal.to(at::kFloat).index_select(0, node_body).repeat_interleave(C, 0);
    r.goal_local = r.cf.toLocal(r.goal_c.unsqueeze(1)).squeeze(1);
  }
  r.floor_c = floor.defined()
                  ? floor.to(at::kFloat).index_select(0, node_body).repeat_interleave(C, 0)
                  : at::zeros({NB * C});
  r.seed_par_local = seed_par_local.repeat_interleave(C, 0);
  timing_.blend += since(t0);
  return lv;
}

void Synthesizer::decode(Level& lv, LatentSource& latents, const std::vector<int64_t>* bodies,
                         const CostHook& extra) {
  torch::NoGradGuard ng;
  Candidates c = expand(latents, lv, extra, bodies);
  if (!bodies) {
    lv.c = std::move(c);
    return;
  }
  const at::Tensor rows = candidateRows(*bodies, lv.per_body);
  for (auto f : Candidates::kFields)
    if ((c.*f).defined()) (lv.c.*f).index_copy_(0, rows, c.*f);
}

int64_t Synthesizer::keepPerBody(const Level& lv) const {
  return std::min<int64_t>(search_.keep, lv.per_body);
}

at::Tensor Synthesizer::cheapest(const Level& lv) const {
  const int64_t B = numBodies(), m = lv.per_body, keep = keepPerBody(lv);
  if (m <= keep) return at::arange(B * m, at::kLong);
  auto best = std::get<1>(lv.c.cost.reshape({B, m}).topk(keep, 1, /*largest=*/false, true));
  return (best + at::arange(B, at::kLong).unsqueeze(1) * m).reshape({-1});
}

const PrimitiveLevel& Synthesizer::step(LatentSource& latents, const at::Tensor& goal,
                                        const at::Tensor& floor) {
  torch::NoGradGuard ng;
  Level lv = prepare(goal, floor);
  decode(lv, latents, nullptr);
  const auto t0 = Clock::now();
  const at::Tensor sel = cheapest(lv);
  lv.search_seconds += since(t0);
  return commit(lv, sel);
}

const PrimitiveLevel& Synthesizer::commit(Level& level, const at::Tensor& sel,
                                          const at::Tensor& standing_in) {
  torch::NoGradGuard ng;
  timing_.search += level.search_seconds;
  const int64_t B = numBodies(), C = search_.children, K = marker_ids_.size();
  const int64_t L = kPrimitiveFrames, m = level.per_body, keep = keepPerBody(level);
  const int t = t_his_, P = static_cast<int>(L) - t;
  const RigidTransform& cf = level.rows.cf;
  const at::Tensor& floor = level.floor;
  const Candidates& c = level.c;
  const auto& params = c.params;
  const auto& blended_w = c.blended;
  const auto& joints_w = c.joints;
  const auto& pred = c.pred;
  const auto& z = c.z;
  const auto& cost = c.cost;
  const at::Tensor standing =
      standing_in.defined() ? standing_in.to(at::kBool) : at::zeros({B}, at::kBool);

  auto t0 = Clock::now();
  PrimitiveLevel lv;
  lv.t_his = t;
  auto sel_frame = RigidTransform{cf.R.index_select(0, sel), cf.t.index_select(0, sel)};
  auto sel_body = sel.div(m, "floor");
  auto par_w = reexpressParams(params.index_select(0, sel), sel_frame.inverse(),
                               pelvis_offset_.index_select(0, sel_body));
  lv.params = par_w;
  lv.blended = blended_w.index_select(0, sel);
  if (record_markers_) {
    // (Only the kept rows: transforming all N candidates first cost a sixth of a lone
    // walking body's primitive.)
    const int64_t S = sel.size(0);
    lv.markers =
        sel_frame.toWorld(pred.index_select(0, sel).reshape({S, L * K, 3})).reshape({S, L, K, 3});
  }
  lv.transf_R = sel_frame.R;
  lv.transf_t = sel_frame.t.squeeze(1);
  lv.z = z.index_select(0, sel);
  lv.cost = cost.index_select(0, sel);
  if (m > keep) lv.candidates_cost = cost.reshape({B, m});
  lv.parent = depth() == 0 ? at::full({sel.size(0)}, -1, at::kLong) : sel.div(C, "floor");

  if (syn_.floor_anchor) {
    // Shift the new frames of every kept node so that their lowest marker keeps the start
    // height above the floor under the body.
    if (depth() == 0) start_floor_ = floor.defined() ? floor.to(at::kFloat) : at::zeros({B});
    auto fl = floor.defined() ? floor.to(at::kFloat) : at::zeros({B});
    auto target = (fl + anchor_ - start_floor_).index_select(0, sel_body);
    auto dz = (target - lv.blended.narrow(1, t, P).select(-1, 2).reshape({sel.size(0), -1}).amin(1))
                  .view({-1, 1});
    par_w.narrow(1, t, P).select(2, 2).add_(dz);
    lv.blended.narrow(1, t, P).select(-1, 2).add_(dz.view({-1, 1, 1}));
    if (lv.markers.defined()) lv.markers.narrow(1, t, P).select(-1, 2).add_(dz.view({-1, 1, 1}));
    lv.joints = joints_w.index_select(0, sel);
    lv.joints.narrow(1, t, P).select(-1, 2).add_(dz.view({-1, 1, 1}));
  }
  lv.held = standing;
  if (standing_in.defined() && standing.any().item<bool>()) {
    // Standing bodies: every new frame repeats the node's last seed frame.
    auto rows = standing.repeat_interleave(keep).nonzero().squeeze(1);
    auto parent = sel.index_select(0, rows).div(C, "floor");
    auto hold = [&](at::Tensor& dst, const at::Tensor& seed) {
      if (!dst.defined()) return;
      auto last = seed.index_select(0, parent).select(1, t - 1).unsqueeze(1);
      std::vector<int64_t> shape(last.sizes().begin(), last.sizes().end());
      shape[1] = P;
      dst.narrow(1, t, P).index_copy_(0, rows, last.expand(shape).contiguous());
    };
    if (!lv.joints.defined()) lv.joints = joints_w.index_select(0, sel);
    hold(par_w, seed_params_);
    hold(lv.blended, seed_markers_);
    hold(lv.markers, seed_markers_);
    hold(lv.joints, seed_joints_);
    lv.cost.index_fill_(0, rows, 0.f);
  }
  // The next seed: the last t' frames of the kept children.
  const int tn = syn_.use_2frame ? 2 : 1;
  seed_markers_ = lv.blended.narrow(1, L - tn, tn).contiguous();
  seed_params_ = par_w.narrow(1, L - tn, tn).contiguous();
  if (!lv.joints.defined()) lv.joints = joints_w.index_select(0, sel);
  seed_joints_ = lv.joints.narrow(1, L - tn, tn).contiguous();
  nodes_per_body_ = keep;
  t_his_ = tn;
  levels_.push_back(std::move(lv));
  timing_.blend += since(t0);
  return levels_.back();
}

std::vector<SynthesizedSequence> Synthesizer::finish() const {
  std::vector<SynthesizedSequence> out(numBodies());
  if (levels_.empty()) return out;
  const int64_t B = numBodies(), D = depth();
  // Backtrack: the best leaf of body b is node b * npb (top-k sorts ascending).
  std::vector<std::vector<int64_t>> path(B, std::vector<int64_t>(D));
  std::vector<const int64_t*> parent(D);
  std::vector<at::Tensor> keep_alive(D);
  for (int64_t d = 0; d < D; ++d) {
    keep_alive[d] = levels_[d].parent.contiguous();
    parent[d] = keep_alive[d].data_ptr<int64_t>();
  }
  for (int64_t b = 0; b < B; ++b) {
    int64_t node = b * levels_.back().parent.size(0) / B;
    for (int64_t d = D - 1; d >= 0; --d) {
      path[b][d] = node;
      if (d > 0) node = parent[d][node];
    }
  }
  for (int64_t b = 0; b < B; ++b) {
    SynthesizedSequence& s = out[b];
    s.gender = genders_[b];
    s.betas = betas_[b].clone();
    std::vector<at::Tensor> pm, pb, pp, R, T, Z, Cst, stitched_p, stitched_m;
    for (int64_t d = 0; d < D; ++d) {
      const PrimitiveLevel& lv = levels_[d];
      const int64_t n = path[b][d];
      const int64_t from = d == 0 ? 0 : lv.t_his;
      s.t_his.push_back(lv.t_his);
      pp.push_back(lv.params[n]);
      stitched_p.push_back(lv.params[n].narrow(0, from, kPrimitiveFrames - from));
      if (lv.markers.defined()) pm.push_back(lv.markers[n]);
      if (lv.blended.defined()) {
        pb.push_back(lv.blended[n]);
        stitched_m.push_back(lv.blended[n].narrow(0, from, kPrimitiveFrames - from));
      }
      R.push_back(lv.transf_R[n]);
      T.push_back(lv.transf_t[n]);
      Z.push_back(lv.z[n]);
      Cst.push_back(lv.cost[n]);
    }
    if (static_cast<int64_t>(pb.size()) != D) pb.clear(), stitched_m.clear();
    if (static_cast<int64_t>(pm.size()) != D) pm.clear();
    s.params = at::cat(stitched_p, 0);
    s.prim_params = at::stack(pp);
    if (!pm.empty()) s.prim_markers = at::stack(pm);
    if (!pb.empty()) {
      s.prim_blended = at::stack(pb);
      s.markers = at::cat(stitched_m, 0);
    }
    s.transf_R = at::stack(R);
    s.transf_t = at::stack(T);
    s.z = at::stack(Z);
    s.cost = at::stack(Cst);
  }
  return out;
}

at::Tensor placeBodies(InferenceModels& models, const std::vector<Gender>& genders,
                       const at::Tensor& betas, const at::Tensor& params, const at::Tensor& xy,
                       const at::Tensor& facing, const at::Tensor& floor) {
  torch::NoGradGuard ng;
  const int64_t B = params.size(0);
  // [B,93] or [B,T,93]: the frames of a body move together, placed by their first frame.
  const bool frames = params.dim() == 3;
  auto out = params.to(at::kFloat).clone();
  for (Gender g : {Gender::Male, Gender::Female, Gender::Neutral}) {
    std::vector<int64_t> ids;
    for (int64_t b = 0; b < B; ++b)
      if (genders[b] == g) ids.push_back(b);
    if (ids.empty()) continue;
    auto idx = at::tensor(ids, at::kLong);
    const BodyModel& bm = models.body(g);
    BodyShape shape{betas.index_select(0, idx).to(at::kFloat), {}};
    auto p = out.index_select(0, idx);
    auto first = frames ? p.select(1, 0).contiguous() : p;
    auto offset = bm.pelvisOffset(shape);
    auto joints = bm.forward(shape, BodyPose::fromParams93(first)).joints;
    RigidTransform F = canonicalFrame(joints);
    // Target frame G: pelvis over xy at the same height, forward along `facing`.
    auto a = facing.index_select(0, idx).to(at::kFloat);
    auto zero = at::zeros_like(a), one = at::ones_like(a);
    // Columns x = (sin a, -cos a, 0), y = (cos a, sin a, 0) (forward), z = up.
    auto Rg = at::stack({at::stack({a.sin(), -a.cos(), zero}, 1),
                         at::stack({a.cos(), a.sin(), zero}, 1), at::stack({zero, zero, one}, 1)},
                        2);
    auto tg = at::cat({xy.index_select(0, idx).to(at::kFloat), F.t.select(1, 0).narrow(1, 2, 1)}, 1)
                  .unsqueeze(1);
    RigidTransform G{Rg, tg};
    // New world = G o F^-1 (old); the new world frame in old coordinates is F o G^-1.
    p = reexpressParams(p, F.compose(G.inverse()), offset);
    // Lowest mesh vertex (of the first frame) onto the floor.
    first = frames ? p.select(1, 0).contiguous() : p;
    auto v = bm.forward(shape, BodyPose::fromParams93(first)).vertices;
    auto lift = floor.index_select(0, idx).to(at::kFloat) - v.select(2, 2).amin(1);
    p.select(-1, 2).add_(frames ? lift.unsqueeze(1) : lift);
    out.index_copy_(0, idx, p);
  }
  return out;
}

}  // namespace gm
