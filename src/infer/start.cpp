#include "infer/start.h"

#include <torch/torch.h>

#include <cmath>
#include <random>

#include "core/error.h"
#include "core/layout.h"
#include "data/dataset.h"
#include "infer/models.h"

namespace gm {

namespace {

Gender pickGender(InferenceModels& models, const std::string& want, std::mt19937_64& rng) {
  if (want != "random") {
    Gender g = parseGender(want);
    models.regressor(g);  // clear error if missing
    return g;
  }
  const std::vector<Gender> have = randomGenders(models);
  return have[rng() % have.size()];
}

}  // namespace

std::vector<Gender> randomGenders(const InferenceModels& models) {
  std::vector<Gender> have;
  for (Gender g : {Gender::Male, Gender::Female})
    if (models.hasGender(g)) have.push_back(g);
  if (have.empty()) have.push_back(Gender::Neutral);
  return have;
}

RandomBody sampleRandomBody(InferenceModels& models, Gender gender, double betas_std,
                            std::mt19937_64& rng, double pose_std) {
  torch::NoGradGuard ng;
  std::normal_distribution<float> normal;
  RandomBody r;
  r.gender = gender;
  r.betas.resize(models.body(gender).options().num_betas);
  for (auto& x : r.betas) x = static_cast<float>(betas_std) * normal(rng);
  std::vector<float> z(models.posePrior()->options.z_dim());
  for (auto& x : z) x = static_cast<float>(pose_std) * normal(rng);
  auto pose = models.posePrior()->decode(at::tensor(z).reshape({1, -1}))[0].contiguous();
  r.params.assign(kBodyParams, 0.f);
  std::copy(pose.data_ptr<float>(), pose.data_ptr<float>() + 63, r.params.begin() + 6);
  r.params[3] = static_cast<float>(M_PI / 2);  // upright: Y-up model in the Z-up world
  return r;
}

StartBodies makeStartBodies(InferenceModels& models, const StartConfig& c, uint64_t seed,
                            int64_t first, int64_t n) {
  torch::NoGradGuard ng;
  StartBodies s;
  std::vector<float> betas, params, xy, facing;
  const int nb = models
                     .body(models.hasGender(Gender::Male)     ? Gender::Male
                           : models.hasGender(Gender::Female) ? Gender::Female
                                                              : Gender::Neutral)
                     .options()
                     .num_betas;
  std::unique_ptr<PrimitiveDataset> data;
  const bool moving = c.source == "dataset_moving";
  const int64_t T = moving ? 2 : 1;  // seed frames per body
  if (c.source == "dataset" || moving) data = std::make_unique<PrimitiveDataset>(c.dataset);
  const int64_t cols = std::max<int64_t>(1, static_cast<int64_t>(std::ceil(std::sqrt(first + n))));
  for (int64_t i = first; i < first + n; ++i) {
    std::mt19937_64 rng(seed * 1000003ull + static_cast<uint64_t>(i));
    std::uniform_real_distribution<float> uni(-M_PI, M_PI);
    std::vector<float> p(T * kBodyParams, 0.f), b(nb, 0.f);
    Gender g;
    if (data) {
      // A static pose: the first frame of a random held-out primitive whose gender we
      // have a regressor for (moving: its first two frames, pose and velocity).
      PrimitiveBatch pb;
      for (int tries = 0;; ++tries) {
        if (tries > 1000 || data->size() == 0)
          throw ConfigError(c.dataset +
                            ": key 'start.dataset': no primitive of a gender the "
                            "models have a regressor for");
        pb = data->get({static_cast<int64_t>(rng() % data->size())});
        const int code = static_cast<int>(pb.gender[0].item<int64_t>());
        g = code == 0 ? Gender::Male : code == 1 ? Gender::Female : Gender::Neutral;
        if (models.hasGender(g) && (c.gender == "random" || parseGender(c.gender) == g)) break;
      }
      GAMMA_CHECK(pb.params.size(1) >= T, c.dataset, ": primitives of ", pb.params.size(1),
                  " frames, a moving start needs ", T);
      auto pp = pb.params[0].narrow(0, 0, T).to(at::kFloat).contiguous();
      std::copy(pp.data_ptr<float>(), pp.data_ptr<float>() + T * kBodyParams, p.begin());
      auto bb = pb.betas[0].contiguous();
      for (int k = 0; k < nb && k < bb.numel(); ++k) b[k] = bb.data_ptr<float>()[k];
    } else {
      g = pickGender(models, c.gender, rng);
      RandomBody rb = sampleRandomBody(models, g, c.betas_std, rng);
      std::copy(rb.betas.begin(), rb.betas.end(), b.begin());
      p = rb.params;
    }
    s.genders.push_back(g);
    betas.insert(betas.end(), b.begin(), b.end());
    params.insert(params.end(), p.begin(), p.end());
    xy.push_back(static_cast<float>(c.spacing * (i % cols)));
    xy.push_back(static_cast<float>(c.spacing * (i / cols)));
    facing.push_back(uni(rng));
  }
  s.betas = at::tensor(betas).reshape({n, nb});
  auto raw = moving ? at::tensor(params).reshape({n, T, kBodyParams})
                    : at::tensor(params).reshape({n, kBodyParams});
  s.params = placeBodies(models, s.genders, s.betas, raw, at::tensor(xy).reshape({n, 2}),
                         at::tensor(facing), at::zeros({n}));
  return s;
}

}  // namespace gm
