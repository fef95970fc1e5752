// The marker-predictor trainer: Eq. 1 on single primitives, or rollout fine-tuning over
// chained primitives of the 100-frame clips (seeds from the previous window's
// prediction, moved into the next ground-truth canonical frame, no BPTT across windows).
#include <torch/types.h>

#include <memory>

#include "core/canonical.h"
#include "core/contact.h"
#include "core/dist.h"
#include "core/error.h"
#include "data/dataset.h"
#include "data/h5.h"
#include "train/dataset_trainer.h"
#include "train/losses.h"
#include "train/trainers.h"

namespace gm {

MarkerPredictor buildPredictor(const TrainPredictorConfig& c, int64_t K, int64_t frames) {
  return MarkerPredictor(predictorOptionsFor(c, K, frames));
}

namespace {

class PredictorTrainer : public DatasetTrainer {
 public:
  explicit PredictorTrainer(const TrainPredictorConfig& c) : c_(c) {
    PrimitiveDatasetOptions o;
    o.group = c.rollout ? "clips" : "primitives";
    openData(c.data, o, c.optim.batch_size, c.rollout ? "clips" : "primitives");
    len_ = static_cast<int64_t>(H5Reader(c.data.train).attrDouble("/", "primitive_frames"));
    model_ = buildPredictor(c, train_->numMarkers(), len_);
    w_.rec = c.weight_rec;
    w_.td = c.weight_td;
    w_.kld = c.weight_kld;
    w_.robust = c.robust_kld;
  }
  std::string kind() const override { return "predictor"; }
  std::string network() const override { return optionsYaml(model_->options); }
  torch::nn::Module& module() override { return *model_; }

 private:
  StepLoss loss(const PrimitiveSet& ds, const std::vector<int64_t>& idx) override {
    PrimitiveBatch b = ds.get(idx);
    const int th = c_.t_his;
    if (!c_.rollout) {
      torch::Tensor goal;
      if (c_.goal_cond) goal = goalFeatures(b.seed(th), dataGoal(b));
      auto out = model_->forward(b.seed(th), b.future(th), goal);
      PredictorLoss l = predictorLoss(b.future(th), out.y, out.mu, out.logvar, w_);
      if (c_.weight_contact > 0) {
        l.contact = priorContactLoss(b, goal);
        l.total = l.total + c_.weight_contact * l.contact;
      }
      return pack(l, b.markers.size(0), 1);
    }
    // Rollout over chained windows of the clip.
    const int64_t B = b.markers.size(0), K = b.markers.size(2), L = len_, tp = L - th;
    const int64_t W = std::min<int64_t>(c_.max_rollout, (b.markers.size(1) - L) / tp + 1);
    PredictorLoss sum;
    torch::Tensor seed;
    RigidTransform prev_frame;
    for (int64_t w = 0; w < W; ++w) {
      const int64_t s = w * tp;
      RigidTransform f = canonicalFrame(b.joints.select(1, s));
      auto gt = f.toLocal(b.markers.narrow(1, s, L).reshape({B, L * K, 3})).reshape({B, L, K * 3});
      if (w == 0) {
        seed = gt.narrow(1, 0, th);
      } else {
        auto world = prev_frame.toWorld(seed.reshape({B, th * K, 3}));
        seed = f.toLocal(world).reshape({B, th, K * 3});
      }
      auto y = gt.narrow(1, th, tp);
      auto out = model_->forward(seed, y);
      PredictorLoss l = predictorLoss(y, out.y, out.mu, out.logvar, w_);
      if (w == 0)
        sum = l;
      else {
        sum.total = sum.total + l.total;
        sum.rec = sum.rec + l.rec;
        sum.td = sum.td + l.td;
        sum.kld = sum.kld + l.kld;
      }
      // Next seed: the last t_his frames of this window's (seed + prediction), detached.
      seed = torch::cat({seed, out.y}, 1).narrow(1, L - th, th).detach();
      prev_frame = f;
    }
    sum.total = sum.total / static_cast<double>(W);
    sum.rec = sum.rec / static_cast<double>(W);
    sum.td = sum.td / static_cast<double>(W);
    sum.kld = sum.kld / static_cast<double>(W);
    return pack(sum, B, W);
  }

  // Ours (issue 30): the decoder's motion for a latent of the prior N(0, std^2 I) (what a policy
  // or plain sampling feeds it), seed and future in world coordinates (the data's floor is
  // z = 0), scored by Eq. 11: 1 - score averaged over the batch. The reconstruction term
  // only sees posterior latents, and the fast latents a policy picks slid their feet.
  torch::Tensor priorContactLoss(const PrimitiveBatch& b, const torch::Tensor& goal) {
    const int th = c_.t_his;
    const int64_t B = b.markers.size(0), K = b.markers.size(2);
    if (B == 0) return torch::zeros({});  // a data-parallel rank without rows adds nothing
    auto seed = b.seed(th);
    auto z = dist::shardRandn({B, model_->options.z_dim()}) * c_.contact_latent_std;
    auto win = torch::cat({seed, model_->decode(seed, z, goal)}, 1);  // [B,L,K*3] canonical
    auto world = torch::matmul(win.reshape({B, -1, 3}), b.transf_rotmat.transpose(1, 2)) +
                 b.transf_transl.unsqueeze(1);
    auto score = contactScore(world.reshape({B, len_, K, 3}), 0.0, ContactOptions{});
    return dist::shardShare((1.0 - score).mean());
  }

  // g-CVAE training goals in each primitive's canonical frame: on the floor (world z = 0),
  // on the ray from the first to the last pelvis, at a distance uniform in
  // [ray length, goal_max_distance], drawn from the trainer's (seed, epoch) generator like
  // the reparameterisation noise.
  torch::Tensor dataGoal(const PrimitiveBatch& b) const {
    const int64_t B = b.joints.size(0), F = b.joints.size(1);
    auto R = b.transf_rotmat, t = b.transf_transl;  // canonical -> world
    auto toWorld = [&](const torch::Tensor& p) {
      return torch::matmul(R, p.unsqueeze(-1)).squeeze(-1) + t;
    };
    auto p0 = toWorld(b.joints.select(1, 0).select(1, 0));
    auto p1 = toWorld(b.joints.select(1, F - 1).select(1, 0));
    auto d = (p1 - p0).narrow(1, 0, 2);
    auto len = d.norm(2, 1, true);
    auto reach = len + dist::shardRand({B, 1}) * (c_.goal_max_distance - len).clamp_min(0);
    auto moving = len > 0.05;
    auto gxy = torch::where(moving, p0.narrow(1, 0, 2) + d / len.clamp_min(1e-6) * reach,
                            p1.narrow(1, 0, 2));
    auto gw = torch::cat({gxy, torch::zeros({B, 1})}, 1);
    return torch::matmul(R.transpose(1, 2), (gw - t).unsqueeze(-1)).squeeze(-1);
  }

  static StepLoss pack(const PredictorLoss& l, int64_t B, int64_t W) {
    StepLoss s;
    s.total = l.total;
    s.terms = {{"loss", l.total.item<double>()},
               {"rec", l.rec.item<double>()},
               {"td", l.td.item<double>()},
               {"kld", l.kld.item<double>()}};
    if (l.contact.defined()) s.terms.push_back({"contact", l.contact.item<double>()});
    s.samples = B * W;
    return s;
  }

  TrainPredictorConfig c_;
  int64_t len_ = 10;
  MarkerPredictor model_{nullptr};
  PredictorLossWeights w_;
};

}  // namespace

TrainResult trainPredictor(const TrainPredictorConfig& c, const TrainFlags& f) {
  torch::manual_seed(c.optim.seed);  // weight initialisation follows the seed too
  PredictorTrainer t(c);
  return runTraining(t, {c.optim, c.output_dir, toYaml(c), f});
}

}  // namespace gm
