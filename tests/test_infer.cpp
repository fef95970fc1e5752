// Inference: recursive synthesis, search, canonical chain, exports, realism metrics.
// Small randomly initialised networks (fixed seeds) on the small synthetic body: these
// tests check the mechanics, which do not depend on training.
#include <ATen/ATen.h>
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "body/marker_set.h"
#include "core/canonical.h"
#include "core/error.h"
#include "core/fs.h"
#include "data/motion.h"
#include "infer/evaluate_realism.h"
#include "infer/export.h"
#include "infer/generate.h"
#include "infer/glb.h"
#include "infer/infer_config.h"
#include "infer/latent.h"
#include "infer/models.h"
#include "infer/realism.h"
#include "infer/start.h"
#include "infer/synthesizer.h"
#include "test_models.h"
#include "test_util.h"
#include "train/trainers.h"

namespace fs = std::filesystem;

namespace gm {
namespace {

std::vector<SynthesizedSequence> run(InferenceModels& m, int64_t n, int primitives, uint64_t seed,
                                     SearchConfig search = {}, SynthesisConfig syn = {}) {
  StartConfig sc;
  StartBodies sb = makeStartBodies(m, sc, seed, 0, n);
  Synthesizer s(m, syn, search);
  s.start(sb);
  GaussianLatent z(seed);
  for (int p = 0; p < primitives; ++p) s.step(z);
  return s.finish();
}

// The start pose's spread scales the pose-prior latent: 0 gives the prior's mean pose for any
// draw, and the draws taken from the generator do not depend on the spread (the same start
// and goal points follow in a population).
TEST(Infer, StartPoseSpreadScalesThePriorLatentAndTakesTheSameDraws) {
  InferenceModels m = test::loadTiny();
  std::mt19937_64 a(3), b(3), c(4), d(3);
  const RandomBody mean_a = sampleRandomBody(m, Gender::Male, 1.0, a, 0.0);
  const RandomBody mean_c = sampleRandomBody(m, Gender::Male, 1.0, c, 0.0);
  const RandomBody full = sampleRandomBody(m, Gender::Male, 1.0, b, 1.0);
  const RandomBody half = sampleRandomBody(m, Gender::Male, 1.0, d, 0.5);
  EXPECT_EQ(mean_a.params, mean_c.params);  // other draws, the same mean pose
  EXPECT_NE(mean_a.betas, mean_c.betas);
  EXPECT_NE(full.params, mean_a.params);
  EXPECT_EQ(full.betas, mean_a.betas);
  torch::NoGradGuard ng;
  const auto z0 = at::zeros({1, m.posePrior()->options.z_dim()});
  const auto pose0 = m.posePrior()->decode(z0)[0].contiguous();
  for (int k = 0; k < 63; ++k) EXPECT_FLOAT_EQ(mean_a.params[6 + k], pose0[k].item<float>());
  EXPECT_NE(half.params, full.params);
  const uint64_t na = a(), nb = b(), nd = d();  // the same number of draws
  EXPECT_EQ(na, nb);
  EXPECT_EQ(nb, nd);
}

TEST(Infer, SameSeedGivesTheSameMotion) {
  InferenceModels m = test::loadTiny();
  auto a = run(m, 3, 5, 11), b = run(m, 3, 5, 11), c = run(m, 3, 5, 12);
  ASSERT_EQ(a.size(), 3u);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(at::equal(a[i].params, b[i].params));
    EXPECT_TRUE(at::equal(a[i].z, b[i].z));
  }
  EXPECT_FALSE(at::allclose(a[0].z, c[0].z));
  // 10 frames, then 8 new frames per primitive with the 2-frame model.
  EXPECT_EQ(a[0].params.size(0), 10 + 4 * 8);
  EXPECT_EQ(primitivesFor(10.0, true), 1 + 49);  // 400 frames = 10 + 49 * 8 - 2
}

TEST(Infer, SeedFramesCarryOverExactlyAndBlendingSmoothsTheJump) {
  InferenceModels m = test::loadTiny();
  SynthesisConfig blend;
  blend.blend_params = true;  // the official smoothing (off by default)
  auto s = run(m, 2, 4, 5, {}, blend)[0];
  const int64_t P = s.prim_params.size(0);
  for (int64_t p = 1; p < P; ++p) {
    // The seed of primitive p is the last two frames of primitive p-1, unchanged.
    EXPECT_TRUE(at::allclose(s.prim_params[p].narrow(0, 0, 2), s.prim_params[p - 1].narrow(0, 8, 2),
                             1e-5, 1e-5));
    EXPECT_TRUE(at::allclose(s.prim_blended[p].narrow(0, 0, 2),
                             s.prim_blended[p - 1].narrow(0, 8, 2), 1e-5, 1e-5));
    // Blending, second half: the pose of the second new frame is the mean of its
    // neighbours' after the first was smoothed.
    auto pose = s.prim_params[p].narrow(1, 6, 87);
    EXPECT_TRUE(at::allclose(pose[3], (pose[2] + pose[4]) * 0.5, 1e-5, 1e-5));
  }
  // The stitched motion is the concatenation without the repeated seed frames, so the
  // boundary step equals the step inside the primitive: no frame is duplicated.
  EXPECT_TRUE(at::allclose(s.params.narrow(0, 10, 8), s.prim_params[1].narrow(0, 2, 8)));
  EXPECT_TRUE(at::allclose(s.params.narrow(0, 8, 2), s.prim_params[1].narrow(0, 0, 2), 1e-5, 1e-5));
  // Stated bound: the first-frame jump after blending is exactly half the raw jump over
  // two frames, |p1 - p0| = |p2_raw - p0| / 2. The first primitive has the same seed and
  // latents with and without blending, so the raw parameters are known there.
  SynthesisConfig raw;
  raw.blend_params = false;
  auto r = run(m, 2, 1, 5, {}, raw)[0];
  auto pb = s.prim_params[0].narrow(1, 6, 63), pr = r.prim_params[0].narrow(1, 6, 63);
  EXPECT_TRUE(at::allclose(pb[1] - pb[0], (pr[2] - pr[0]) * 0.5, 1e-5, 1e-5));
  EXPECT_LE((pb[1] - pb[0]).abs().max().item<double>(),
            0.5 * (pr[2] - pr[0]).abs().max().item<double>() + 1e-6);
}

TEST(Infer, FloorAnchorKeepsTheLowestMarkerAtItsStartHeight) {
  InferenceModels m = test::loadTiny();
  SynthesisConfig syn;
  syn.floor_anchor = true;
  StartBodies sb = makeStartBodies(m, StartConfig{}, 8, 0, 2);
  Synthesizer s(m, syn, SearchConfig{});
  s.start(sb);
  const auto start = s.seedMarkers().select(-1, 2).reshape({2, -1}).amin(1);
  GaussianLatent z(8);
  auto floor = at::full({2}, 0.3f);  // the floor rises by 0.3 m after the start
  for (int d = 0; d < 6; ++d) {
    const PrimitiveLevel& lv = s.step(z, {}, d == 0 ? at::zeros({2}) : floor);
    const int t = lv.t_his;
    auto low = lv.blended.narrow(1, t, 10 - t).select(-1, 2).reshape({2, -1}).amin(1);
    EXPECT_TRUE(at::allclose(low, start + (d == 0 ? 0.f : 0.3f), 1e-5, 1e-5)) << "level " << d;
    EXPECT_TRUE(at::isfinite(lv.params).all().item<bool>());
  }
  // The parameters move with the markers: against the same first primitive without the
  // anchor, translation z and every marker z of the new frames differ by one shift.
  Synthesizer a(m, syn, SearchConfig{}), b(m, SynthesisConfig{}, SearchConfig{});
  a.start(sb);
  b.start(sb);
  GaussianLatent za(9), zb(9);
  const PrimitiveLevel& la = a.step(za);
  const PrimitiveLevel& lb = b.step(zb);
  auto dm = (la.blended - lb.blended).narrow(1, 1, 9).select(-1, 2);  // [2,9,K]
  auto dp = (la.params - lb.params).narrow(1, 1, 9).select(-1, 2);    // [2,9]
  EXPECT_GT(dp.abs().max().item<double>(), 1e-4);                     // it did shift
  EXPECT_TRUE(at::allclose(dm, dp.unsqueeze(-1).expand_as(dm), 1e-5, 1e-5));
  EXPECT_TRUE(at::allclose((la.params - lb.params).narrow(2, 3, 90), at::zeros({2, 10, 90})));
}

// A moving start (two seed frames, start.source dataset_moving): placeBodies moves both
// frames rigidly by the first one's placement, and the synthesizer continues them with the
// 2-frame model from the first primitive on, keeping both seed frames exactly.
TEST(Infer, MovingStartPlacesBothFramesRigidlyAndSeedsTheTwoFrameModel) {
  InferenceModels m = test::loadTiny();
  StartBodies still = makeStartBodies(m, StartConfig{}, 6, 0, 2);
  auto two = still.params.unsqueeze(1).repeat({1, 2, 1}).contiguous();  // [2,2,93]
  two.select(1, 1).select(1, 0).add_(0.05f);  // frame 1: 5 cm along x (2 m/s at 40 fps)
  two.select(1, 1).select(1, 1).add_(0.02f);
  const auto xy = at::tensor({3.0f, -1.0f, 0.5f, 2.0f}).reshape({2, 2});
  const auto facing = at::tensor({0.7f, -2.0f});
  auto placed = placeBodies(m, still.genders, still.betas, two, xy, facing, at::zeros({2}));
  ASSERT_EQ(placed.sizes(), two.sizes());
  // Frame 0 placed as a static start would be; the step between the frames keeps its length
  // and stays horizontal.
  auto first = placeBodies(m, still.genders, still.betas, two.select(1, 0).contiguous(), xy, facing,
                           at::zeros({2}));
  EXPECT_TRUE(at::allclose(placed.select(1, 0), first, 1e-5, 1e-5));
  auto step = placed.select(1, 1).narrow(1, 0, 3) - placed.select(1, 0).narrow(1, 0, 3);
  const double len = std::sqrt(0.05 * 0.05 + 0.02 * 0.02);
  for (int b = 0; b < 2; ++b) {
    EXPECT_NEAR(step[b].norm().item<double>(), len, 1e-5) << b;
    EXPECT_NEAR(step[b][2].item<double>(), 0.0, 1e-5) << b;
  }
  StartBodies moving{still.genders, still.betas, placed};
  Synthesizer s(m, SynthesisConfig{}, SearchConfig{});
  s.start(moving);
  GaussianLatent z(6);
  EXPECT_EQ(s.step(z).t_his, 2);
  s.step(z);
  auto seq = s.finish();
  ASSERT_EQ(seq.size(), 2u);
  for (int b = 0; b < 2; ++b) {
    EXPECT_EQ(seq[b].t_his, (std::vector<int>{2, 2}));
    EXPECT_EQ(seq[b].params.size(0), 10 + 8);
    EXPECT_TRUE(at::allclose(seq[b].params.narrow(0, 0, 2), placed[b], 1e-5, 1e-5)) << b;
  }
  // The 1-frame-only synthesis cannot continue two frames: a clear error.
  SynthesisConfig one;
  one.use_2frame = false;
  Synthesizer o(m, one, SearchConfig{});
  EXPECT_THROW(o.start(moving), CheckError);
}

// synthesis.latent_std scales the same draws: N(0, std^2 I) from the same seed.
TEST(Infer, LatentStdScalesTheSameDraws) {
  LatentRequest r;
  r.seed = at::zeros({64, 2, 3});
  r.z_dim = 128;
  GaussianLatent a(5), b(5, 1.5);
  auto za = a.sample(r), zb = b.sample(r);
  ASSERT_EQ(zb.sizes(), (std::vector<int64_t>{64, 128}));
  EXPECT_TRUE(at::allclose(zb, za * 1.5, 1e-6, 1e-6));
  EXPECT_NEAR(zb.std().item<double>(), 1.5, 0.05);
}

// MixedLatent: in every run of `repeat` children the last round(share * repeat) rows are
// the second source's draws, the others the first's, and both sources advance every call.
TEST(Infer, MixedLatentTakesTheLastChildrenOfEachRunFromTheSecondSource) {
  LatentRequest r;
  r.seed = at::zeros({24, 2, 3});  // 3 nodes x 8 children
  r.z_dim = 16;
  r.repeat = 8;
  for (double share : {0.0, 0.25, 0.5, 1.0}) {
    GaussianLatent a(1), b(2), ra(1), rb(2);
    MixedLatent mix(a, b, share);
    for (int call = 0; call < 2; ++call) {
      auto z = mix.sample(r), za = ra.sample(r), zb = rb.sample(r);
      const int64_t nb = std::lround(share * 8);
      for (int64_t i = 0; i < 24; ++i) {
        const bool from_b = i % 8 >= 8 - nb;
        EXPECT_TRUE(at::equal(z[i], from_b ? zb[i] : za[i]))
            << "share " << share << " call " << call << " row " << i;
      }
    }
  }
}

TEST(Infer, CanonicalChainMatchesDirectWorldFrames) {
  InferenceModels m = test::loadTiny();
  auto seqs = run(m, 2, 5, 9);
  for (const auto& s : seqs) {
    const BodyModel& bm = m.body(s.gender);
    for (int64_t p = 0; p < s.prim_params.size(0); ++p) {
      // Frame of primitive p: the canonical frame of the world joints at its first frame.
      auto joints = bm.forward({s.betas.reshape({1, -1}), {}},
                               BodyPose::fromParams93(s.prim_params[p].narrow(0, 0, 1)))
                        .joints;
      RigidTransform f = canonicalFrame(joints);
      EXPECT_TRUE(at::allclose(f.R[0], s.transf_R[p], 1e-4, 1e-4)) << "primitive " << p;
      EXPECT_TRUE(at::allclose(f.t[0][0], s.transf_t[p], 1e-4, 1e-4)) << "primitive " << p;
    }
    EXPECT_TRUE(at::isfinite(s.markers).all().item<bool>());
  }
}

TEST(Infer, SearchKeepsExactlyTheMinimumCostChildren) {
  InferenceModels m = test::loadTiny();
  StartBodies sb = makeStartBodies(m, StartConfig{}, 4, 0, 3);
  SearchConfig sc;
  sc.children = 6;
  sc.keep = 2;
  Synthesizer s(m, SynthesisConfig{}, sc);
  s.start(sb);
  GaussianLatent z(4);
  auto goal = at::tensor({3.f, 0.f, 0.f, 0.f, 3.f, 0.f, -3.f, -3.f, 0.f}).reshape({3, 3});
  for (int d = 0; d < 4; ++d) {
    const PrimitiveLevel& lv = s.step(z, goal);
    const int64_t m_per_body = lv.candidates_cost.size(1);
    EXPECT_EQ(m_per_body, d == 0 ? 6 : 12);
    auto sorted = std::get<0>(lv.candidates_cost.sort(1));
    EXPECT_TRUE(at::allclose(lv.cost.reshape({3, 2}), sorted.narrow(1, 0, 2)));
    EXPECT_EQ(lv.parent.size(0), 6);
    if (d > 0) {
      // Parents of body b's nodes are body b's nodes of the previous level.
      auto parent_body = lv.parent.div(2, "floor");
      EXPECT_TRUE(at::equal(parent_body, at::arange(3, at::kLong).repeat_interleave(2)));
    }
  }
  auto seqs = s.finish();
  ASSERT_EQ(seqs.size(), 3u);
  // The traced path ends at the best leaf.
  EXPECT_NEAR(seqs[1].cost[-1].item<double>(), s.levels().back().cost[2].item<double>(), 1e-7);
  // Greedy K = 1 with 8 children picks the argmin.
  SearchConfig g;
  g.children = 8;
  Synthesizer s1(m, SynthesisConfig{}, g);
  s1.start(sb);
  const PrimitiveLevel& lv = s1.step(z, goal);
  EXPECT_TRUE(at::allclose(lv.cost, std::get<0>(lv.candidates_cost.min(1))));
}

// Each level's candidate costs [B,m], blends and parents, `depth` levels from the same
// latents (children 4, keep 2), with each worker count in `workers`.
std::vector<std::vector<at::Tensor>> levelsWithWorkers(InferenceModels& m, const StartBodies& sb,
                                                       const at::Tensor& goal,
                                                       const std::vector<int>& workers, int depth,
                                                       uint64_t seed) {
  SearchConfig sc;
  sc.children = 4;
  sc.keep = 2;
  std::vector<std::vector<at::Tensor>> levels;
  for (int w : workers) {
    SynthesisConfig syn;
    syn.workers = w;
    Synthesizer s(m, syn, sc);
    s.start(sb);
    GaussianLatent z(seed);
    std::vector<at::Tensor> out;
    for (int d = 0; d < depth; ++d) {
      const PrimitiveLevel& lv = s.step(z, goal);
      out.push_back(lv.candidates_cost.clone());
      out.push_back(lv.blended.clone());
      out.push_back(lv.parent.clone().to(at::kFloat));
    }
    levels.push_back(out);
  }
  return levels;
}

// Every worker count's levels are one thread's (the first), up to float rounding.
void expectTheLevelsOfOneThread(const std::vector<std::vector<at::Tensor>>& levels) {
  for (size_t w = 1; w < levels.size(); ++w)
    for (size_t i = 0; i < levels[0].size(); ++i)
      EXPECT_TRUE(at::allclose(levels[w][i], levels[0][i], 1e-4, 1e-4)) << w << " " << i;
}

// Workers split a level's candidates by body: the same latents give the same candidates
// and the same choices as one thread (up to float rounding in the products), including
// bodies of both genders in one share (bodies 2-4 of 5, with 2 workers) and shares of one
// body (4 workers).
TEST(Infer, WorkersGiveTheCandidatesOfOneThread) {
  InferenceModels m = test::loadTiny();
  StartBodies sb = makeStartBodies(m, StartConfig{}, 5, 0, 5);
  ASSERT_NE(std::count(sb.genders.begin() + 2, sb.genders.end(), Gender::Male), 0);
  ASSERT_NE(std::count(sb.genders.begin() + 2, sb.genders.end(), Gender::Female), 0);
  auto goal =
      at::tensor({3.f, 0.f, 0.f, 0.f, 3.f, 0.f, -3.f, -3.f, 0.f, 1.f, 1.f, 0.f, 2.f, -2.f, 0.f})
          .reshape({5, 3});
  expectTheLevelsOfOneThread(levelsWithWorkers(m, sb, goal, {1, 2, 4}, 2, 6));
}

// Fewer bodies than workers (the last one walking while the others stand): a body's nodes
// are split over the workers, whole nodes each (2 kept nodes over 2 or 3 workers), with the
// candidates and choices of one thread.
TEST(Infer, WorkersSplitALoneBodysNodes) {
  InferenceModels m = test::loadTiny();
  StartBodies sb = makeStartBodies(m, StartConfig{}, 1, 0, 1);
  auto goal = at::tensor({2.f, 1.f, 0.f}).reshape({1, 3});
  const auto levels = levelsWithWorkers(m, sb, goal, {1, 2, 3}, 3, 7);
  for (int d = 0; d < 3; ++d)
    ASSERT_EQ(levels[0][3 * d].size(1), d == 0 ? 4 : 8);  // 1 node, then 2
  expectTheLevelsOfOneThread(levels);
}

TEST(Infer, SearchCostTermsOnHandMadeMarkers) {
  // Two candidates of 10 frames, 2 markers. A: standing still 0.02 m above the floor;
  // B: 0.25 m above it, every marker moving at 0.5 m/s.
  auto mk = at::zeros({2, 10, 2, 3});
  mk[0].select(-1, 2).fill_(0.02);
  for (int f = 0; f < 10; ++f) {
    mk[1][f].select(-1, 2).fill_(0.25);
    mk[1][f].select(-1, 0).fill_(0.5 * f / 40.0);
  }
  SearchConfig c;
  auto pelvis = at::tensor({0.f, 0.f, 1.f, 0.f, 0.f, 1.f}).reshape({2, 3});
  auto facing = at::tensor({1.f, 0.f, 0.f, 0.f, 1.f, 0.f}).reshape({2, 3});
  auto goal = at::tensor({2.f, 0.f, 0.f, 2.f, 0.f, 0.f}).reshape({2, 3});
  auto t = searchCost(mk, at::zeros({2}), pelvis, facing, goal, c, 40);
  EXPECT_NEAR(t.floor[0].item<double>(), 0.0, 1e-7);
  EXPECT_NEAR(t.floor[1].item<double>(), 0.20, 1e-6);
  EXPECT_NEAR(t.skate[0].item<double>(), 0.0, 1e-7);
  EXPECT_NEAR(t.skate[1].item<double>(), 0.5 - 0.075, 1e-5);
  EXPECT_NEAR(t.goal[0].item<double>(), 2.0, 1e-6);
  EXPECT_NEAR(t.facing[0].item<double>(), 0.0, 1e-6);  // facing the goal
  EXPECT_NEAR(t.facing[1].item<double>(), 1.0, 1e-6);  // perpendicular
  EXPECT_NEAR(t.total[1].item<double>(), 0.2 + 0.425 + 0.05 * 2 + 0.1 * 1, 1e-5);
}

TEST(Infer, GoalNearPullsHarderWithinItsRange) {
  // Two still candidates facing away from their goals (1 - cos = 2), 0.1 m and 2 m from
  // them. goal_near 0.3 m at 5 / m: 0.1 m costs all of it, 2 m only its first 0.3 m.
  auto mk = at::zeros({2, 10, 2, 3});
  mk.select(-1, 2).fill_(0.02);
  SearchConfig c;
  auto pelvis = at::tensor({0.f, 0.f, 1.f, 0.f, 0.f, 1.f}).reshape({2, 3});
  auto facing = at::tensor({-1.f, 0.f, 0.f, -1.f, 0.f, 0.f}).reshape({2, 3});
  auto goal = at::tensor({0.1f, 0.f, 0.f, 2.f, 0.f, 0.f}).reshape({2, 3});
  auto t = searchCost(mk, at::zeros({2}), pelvis, facing, goal, c, 40);  // the official cost
  EXPECT_NEAR(t.facing[0].item<double>(), 2.0, 1e-6);
  EXPECT_NEAR(t.total[0].item<double>(), 0.05 * 0.1 + 0.1 * 2, 1e-6);
  c.goal_near = 0.3;
  c.weight_goal_near = 5;
  t = searchCost(mk, at::zeros({2}), pelvis, facing, goal, c, 40);
  EXPECT_NEAR(t.total[0].item<double>(), 0.05 * 0.1 + 0.1 * 2 + 5 * 0.1, 1e-6);
  EXPECT_NEAR(t.total[1].item<double>(), 0.05 * 2 + 0.1 * 2 + 5 * 0.3, 1e-6);
  EXPECT_NEAR(t.goal[1].item<double>(), 2.0, 1e-6);  // the term itself is unchanged
}

TEST(Infer, FootSkateCostCountsFramesWithAFootOnTheFloor) {
  // contact_markers: feet (markers given are the foot markers). Three candidates of 10
  // frames, 2 markers, all moving in x unless said otherwise. A: marker 0 planted, marker 1
  // sliding at 0.5 m/s, both 0.02 m up -> 0 (a planted foot). B: both 0.02 m up, sliding
  // at 0.3 m/s -> 0.3 - 0.075 in every frame. C: both 0.3 m up (no foot within the 0.05 m
  // slack), moving at 0.3 m/s -> 0, where the official term charges 0.225.
  auto mk = at::zeros({3, 10, 2, 3});
  mk.select(-1, 2).fill_(0.02);
  mk[2].select(-1, 2).fill_(0.3);
  for (int f = 0; f < 10; ++f) {
    mk[0][f][1][0] = 0.5 * f / 40.0;
    mk[1][f].select(-1, 0).fill_(0.3 * f / 40.0);
    mk[2][f].select(-1, 0).fill_(0.3 * f / 40.0);
  }
  SearchConfig c;
  c.contact_markers = "feet";
  auto pelvis = at::zeros({3, 3}), facing = at::zeros({3, 3});
  auto t = searchCost(mk, at::zeros({3}), pelvis, facing, at::Tensor(), c, 40);
  EXPECT_NEAR(t.skate[0].item<double>(), 0.0, 1e-6);
  EXPECT_NEAR(t.skate[1].item<double>(), 0.3 - 0.075, 1e-5);
  EXPECT_NEAR(t.skate[2].item<double>(), 0.0, 1e-6);
  c.contact_markers = "all";
  auto o = searchCost(mk, at::zeros({3}), pelvis, facing, at::Tensor(), c, 40);
  EXPECT_NEAR(o.skate[2].item<double>(), 0.3 - 0.075, 1e-5);
  EXPECT_NEAR(o.skate[1].item<double>(), 0.3 - 0.075, 1e-5);
}

TEST(Realism, ContactScoreOnHandMadeInputs) {
  ContactOptions o;
  auto w = at::zeros({3, 10, 4, 3});
  w[0].select(-1, 2).fill_(0.03);  // on the floor, still: 1
  w[1].select(-1, 2).fill_(0.15);  // hovering 0.1 m above the slack: exp(-0.1)
  for (int f = 0; f < 10; ++f) {   // sliding at 0.175 m/s: exp(-0.1)
    w[2][f].select(-1, 1).fill_(0.175 * f / 40.0);
  }
  auto s = contactScore(w, 0.0, o);
  EXPECT_NEAR(s[0].item<double>(), 1.0, 1e-6);
  EXPECT_NEAR(s[1].item<double>(), std::exp(-0.1), 1e-5);
  EXPECT_NEAR(s[2].item<double>(), std::exp(-0.1), 1e-5);
  // The floor height is subtracted; |z| so that sinking is penalised too.
  EXPECT_NEAR(contactScore(w.narrow(0, 1, 1) + at::tensor({0.f, 0.f, 1.f}), 1.0, o).item<double>(),
              std::exp(-0.1), 1e-5);
  // Partly sunk (paper: height of the lowest marker): one marker 0.15 m below the floor,
  // another resting on it. min|z| would be 0 and score 1; |min z| = 0.15 gives exp(-0.1).
  auto sunk = w.narrow(0, 0, 1).clone();
  sunk.select(2, 0).select(-1, 2).fill_(-0.15);
  sunk.select(2, 1).select(-1, 2).fill_(0.0);
  EXPECT_NEAR(contactScore(sunk, 0.0, o).item<double>(), std::exp(-0.1), 1e-5);
  EXPECT_LT(contactScore(sunk, 0.0, o).item<double>(), 0.95);
  // Skating: a foot in contact sliding at 0.2 m/s for the whole motion.
  auto feet = at::zeros({20, 6, 3});
  for (int f = 0; f < 20; ++f) feet[f].select(-1, 0).fill_(0.2 * f / 40.0);
  EXPECT_NEAR(footSkatingRatio(feet, 0.0, o), 1.0, 1e-9);
  EXPECT_NEAR(footSkatingRatio(at::zeros({20, 6, 3}), 0.0, o), 0.0, 1e-9);
  // Jerk of x = t^3 (m, t in s) is 6 m/s^3.
  auto m = at::zeros({12, 1, 3}, at::kDouble);
  for (int f = 0; f < 12; ++f) m[f][0][0] = std::pow(f / 40.0, 3);
  EXPECT_NEAR(meanJerk(m, 40), 6.0, 1e-6);
  // Pelvis speed per 10-frame window: 1.2 m/s along x then 0.5 m/s along y; the 5 frames
  // left over do not make a window; vertical motion does not count.
  auto params = at::zeros({25, 93}, at::kDouble);
  for (int f = 0; f < 25; ++f) {
    params[f][0] = f < 10 ? 1.2 * f / 40.0 : 1.2 * 9 / 40.0;
    params[f][1] = f < 10 ? 0.0 : 0.5 * (f - 10) / 40.0;
    params[f][2] = 0.3 * f / 40.0;
  }
  const auto sp = windowPelvisSpeeds(params, 40);
  ASSERT_EQ(sp.size(), 2u);
  EXPECT_NEAR(sp[0], 1.2, 1e-9);
  EXPECT_NEAR(sp[1], 0.5, 1e-9);
  // Run persistence at 1.8 m/s: of the fast windows with a successor (2.0, 2.1, 2.5, 2.6),
  // three are followed by a fast one; the last window has none to count.
  RunPersistence runs;
  countRunPersistence({2.0, 2.1, 1.0, 2.5, 2.6, 2.7}, 1.8, runs);
  EXPECT_EQ(runs.fast, 4);
  EXPECT_EQ(runs.kept, 3);
  EXPECT_DOUBLE_EQ(runs.share(), 0.75);
  countRunPersistence({1.0, 0.5}, 1.8, runs);  // adds nothing
  EXPECT_EQ(runs.fast, 4);
  EXPECT_TRUE(std::isnan(RunPersistence{}.share()));
  Quartiles q = quartiles({4, 1, 3, 2, 5});
  EXPECT_DOUBLE_EQ(q.p10, 1.4);
  EXPECT_DOUBLE_EQ(q.p90, 4.6);
  EXPECT_DOUBLE_EQ(q.median, 3);
  EXPECT_DOUBLE_EQ(q.q1, 2);
  EXPECT_DOUBLE_EQ(q.q3, 4);
}

// gamma evaluate realism end to end on the tiny models: every output, and the speed
// distribution counts one value per 10-frame window of every sequence.
TEST(Realism, EvaluateWritesContactSkatingAndSpeedRows) {
  EvaluateRealismConfig c;
  c.body = test::smallBody();
  c.markers = c.body.model_dir + "/markers_ssm2_67.json";
  c.models = test::tinyModels();
  c.variants = {RealismVariant{"tiny", "", "", SynthesisConfig{}, SearchConfig{}}};
  c.num_sequences = 3;
  c.duration = 1.0;
  c.batch = 3;
  c.output_dir = test::scratchDir("realism_eval");
  RealismResult r = runEvaluateRealism(c, true);
  ASSERT_EQ(r.rows.size(), 1u);
  const RealismRow& row = r.rows[0];
  EXPECT_GT(row.contact.count, 0);
  EXPECT_EQ(row.pelvis_speed.count, row.contact.count);  // the same 10-frame windows
  EXPECT_GE(row.pelvis_speed.p10, 0);
  EXPECT_LE(row.pelvis_speed.p10, row.pelvis_speed.median);
  EXPECT_LE(row.pelvis_speed.median, row.pelvis_speed.p90);
  for (const char* f : {"/summary.csv", "/summary.json", "/contact_boxplot.png",
                        "/speed_boxplot.png", "/contact_scores.csv"})
    EXPECT_TRUE(fs::exists(c.output_dir + f)) << f;
  std::ifstream in(r.csv);
  std::string header;
  std::getline(in, header);
  EXPECT_NE(header.find("speed_median"), std::string::npos) << header;
}

TEST(Infer, ExportedNpzReadsBackToTheSameMarkers) {
  InferenceModels m = test::loadTiny();
  auto s = run(m, 1, 3, 21)[0];
  const BodyModel& bm = m.body(s.gender);
  const std::string dir = test::scratchDir("infer_export");
  writeAmassSmplx(dir + "/a.npz", toMotionSequence(s, bm, "a"));
  AmassRead r = readAmass(dir + "/a.npz");
  ASSERT_EQ(r.status, AmassStatus::Ok) << r.message;
  EXPECT_EQ(r.seq.frames, s.params.size(0));
  EXPECT_DOUBLE_EQ(r.seq.fps, 40);
  EXPECT_EQ(r.seq.gender, s.gender);
  // Markers of the read-back body equal those of the synthesized one (body markers;
  // hands are exported in full axis-angle, checked below through numpy).
  const auto& ms = m.markers();
  auto p = at::zeros({r.seq.frames, 93});
  p.narrow(1, 0, 3).copy_(at::tensor(r.seq.transl).reshape({-1, 3}));
  p.narrow(1, 3, 3).copy_(at::tensor(r.seq.root_orient).reshape({-1, 3}));
  p.narrow(1, 6, 63).copy_(at::tensor(r.seq.pose_body).reshape({-1, 63}));
  p.narrow(1, 69, 24).copy_(s.params.narrow(1, 69, 24));
  ShapeCache cache = bm.prepare({at::tensor(r.seq.betas).reshape({1, -1}), {}}, ms.vertex_ids);
  auto a = bm.forwardSelected(cache, BodyPose::fromParams93(p)).vertices;
  ShapeCache c0 = bm.prepare({s.betas.reshape({1, -1}), {}}, ms.vertex_ids);
  auto b = bm.forwardSelected(c0, BodyPose::fromParams93(s.params)).vertices;
  EXPECT_LT((a - b).abs().max().item<double>(), 1e-4);
  const std::string py = test::numpyPython();
  if (!py.empty()) {
    auto full = bm.fullPose(BodyPose::fromParams93(s.params), s.params.size(0));
    std::ofstream(dir + "/h.txt") << full[5][25][0].item<double>() << " "
                                  << full[5][54][2].item<double>();
    std::string out;
    const int rc =
        test::runCommand(py + " -c \"import numpy as np; d=np.load('" + dir + "/a.npz'); e=open('" +
                             dir + "/h.txt').read().split(); assert d['poses'].shape==(" +
                             std::to_string(s.params.size(0)) +
                             ",165); assert abs(d['poses'][5,75]-float(e[0]))<1e-5; "
                             "assert abs(d['poses'][5,164]-float(e[1]))<1e-5; assert "
                             "str(d['surface_model_type'])=='smplx'\"",
                         &out);
    EXPECT_EQ(rc, 0) << out;
  }
}

TEST(Infer, GlbHoldsASkinnedAnimatedBody) {
  InferenceModels m = test::loadTiny();
  auto s = run(m, 1, 2, 2)[0];
  const std::string path = test::scratchDir("infer_glb") + "/a.glb";
  GlbMesh floor;
  floor.vertices = {-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0};
  floor.faces = {0, 1, 2, 0, 2, 3};
  floor.name = "floor";
  writeGlb(path, {GlbBody{&m.body(s.gender), s.betas, s.params, "body"}}, {floor}, 40);
  GlbSummary g = readGlbSummary(path);
  EXPECT_EQ(g.skins, 1);
  EXPECT_EQ(g.meshes, 2);
  EXPECT_EQ(g.animations, 1);
  ASSERT_EQ(g.joints_per_skin.size(), 1u);
  EXPECT_EQ(g.joints_per_skin[0], 55);
  EXPECT_EQ(g.vertices_per_mesh[1], m.body(s.gender).numVertices());
  EXPECT_NEAR(g.duration, (s.params.size(0) - 1) / 40.0, 1e-6);
  // Vertices skinned to fewer than four joints leave slots without weight: they name joint
  // 0, as glTF wants (the Khronos validator's ACCESSOR_JOINTS_USED_ZERO_WEIGHT).
  EXPECT_GT(g.empty_slots, 0);
  EXPECT_EQ(g.empty_slots_with_joint, 0);
}

// The GLB, read back and skinned as a glTF viewer does (its own rest mesh, weights, inverse
// bind matrices, node tree and animation channels), gives the body model's vertices for the
// same frame (the world turned to Y-up: (x, y, z) -> (x, z, -y)).
TEST(Infer, GlbPosedFromTheFileMatchesTheBodyModel) {
  InferenceModels m = test::loadTiny();
  auto s = run(m, 1, 2, 2)[0];
  const BodyModel& bm = m.body(s.gender);
  const std::string path = test::scratchDir("infer_glb_pose") + "/a.glb";
  writeGlb(path, {GlbBody{&bm, s.betas, s.params, "body"}}, {}, 40);
  // Four influences per vertex are what glTF's JOINTS_0 holds: the synthetic body has no more.
  ASSERT_LE((bm.skinningWeights() > 0).sum(1).max().item<int64_t>(), 4);
  const int64_t T = s.params.size(0);
  auto ref = bm.forward({s.betas.reshape({1, -1}).expand({T, -1}).contiguous(), {}},
                        BodyPose::fromParams93(s.params))
                 .vertices;  // [T,V,3]
  for (int64_t t : {int64_t{0}, T / 2, T - 1}) {
    const auto v = poseGlbMesh(path, "body", t / 40.0);
    ASSERT_EQ(static_cast<int64_t>(v.size()), 3 * bm.numVertices());
    auto r = ref[t].to(at::kFloat).contiguous();
    auto acc = r.accessor<float, 2>();
    double worst = 0;
    for (int64_t i = 0; i < bm.numVertices(); ++i) {
      const double x = acc[i][0], y = acc[i][1], z = acc[i][2];
      worst = std::max(
          {worst, std::abs(v[3 * i] - x), std::abs(v[3 * i + 1] - z), std::abs(v[3 * i + 2] + y)});
    }
    EXPECT_LT(worst, 1e-4) << "frame " << t;
  }
  // Between two keys the file's tracks interpolate: for two frames a small step apart, the
  // pose halfway is the mean of the two poses up to second order.
  auto two = s.params.narrow(0, 0, 2).clone();
  two[1] = two[0] + 0.01 * at::linspace(-1, 1, two.size(1), two.options());
  const std::string path2 = path.substr(0, path.size() - 5) + "two.glb";
  writeGlb(path2, {GlbBody{&bm, s.betas, two, "body"}}, {}, 40);
  const auto a = poseGlbMesh(path2, "body", 0.0), b = poseGlbMesh(path2, "body", 1 / 40.0),
             h = poseGlbMesh(path2, "body", 0.5 / 40.0);
  double off = 0, step = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    off = std::max(off, static_cast<double>(std::abs(h[i] - 0.5f * (a[i] + b[i]))));
    step = std::max(step, static_cast<double>(std::abs(a[i] - b[i])));
  }
  EXPECT_GT(step, 5e-3);
  EXPECT_LT(off, 0.05 * step);
  EXPECT_THROW(poseGlbMesh(path2, "nobody", 0), CheckError);
}

TEST(Infer, GenerateWritesEveryOutputAndRecordsItsConfig) {
  const std::string dir = test::scratchDir("infer_generate");
  std::ofstream(dir + "/g.yaml") << "body: {model_dir: " << test::smallBodyDir() << "}\n"
                                 << "models:\n  predictor_1f: " << test::tinyModels().predictor_1f
                                 << "\n  predictor_2f: " << test::tinyModels().predictor_2f
                                 << "\n  regressor_male: " << test::tinyModels().regressor_male
                                 << "\n  regressor_female: " << test::tinyModels().regressor_female
                                 << "\n  pose_prior: " << test::tinyModels().pose_prior
                                 << "\nnum_sequences: 3\nduration: 1.0\nbatch: 2\n"
                                    "search: {children: 4}\noutput_dir: out\n";
  GenerateResult g = runGenerate(loadGenerateConfig(dir + "/g.yaml"), true);
  ASSERT_EQ(g.run.sequences.size(), 3u);
  for (const char* f :
       {"seq_0000.npz", "seq_0002.glb", "seq_0001_primitives.h5", "summary.json", "config.yaml"})
    EXPECT_TRUE(fs::exists(dir + "/out/" + f)) << f;
  EXPECT_GE(g.run.sequences[0].params.size(0), 40);  // at least 1 s at 40 fps
  const test::GltfValidation v = test::gltfValidate(dir + "/out/seq_0002.glb");
  ASSERT_TRUE(v.ok) << v.report;
  EXPECT_EQ(v.errors, 0) << v.report;
  EXPECT_EQ(v.warnings, 0) << v.report;
  const std::string yaml = readTextFile(dir + "/out/config.yaml");
  EXPECT_NE(yaml.find("children: 4"), std::string::npos);
}

TEST(Infer, BadModelsConfigIsAClearError) {
  ModelsConfig mc = test::tinyModels();
  mc.regressor_male = mc.predictor_1f;  // wrong kind
  try {
    InferenceModels::load(mc, test::smallBody(), test::smallBodyDir() + "/markers_ssm2_67.json",
                          true);
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("expected a regressor"), std::string::npos) << e.what();
  }
  mc = test::tinyModels();
  std::swap(mc.regressor_male, mc.regressor_female);  // female weights as male
  EXPECT_THROW(InferenceModels::load(mc, test::smallBody(),
                                     test::smallBodyDir() + "/markers_ssm2_67.json", true),
               ConfigError);
  const std::string dir = test::scratchDir("infer_badcfg");
  std::ofstream(dir + "/g.yaml") << "body: {model_dir: x}\nsearch: {children: 0}\noutput_dir: o\n";
  try {
    loadGenerateConfig(dir + "/g.yaml");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("search.children"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace gm
