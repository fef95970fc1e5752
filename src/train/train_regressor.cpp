// The body-regressor trainer (Eq. 2): L1 between the input markers and the markers of
// the regressed body through the body model's marker-only path, plus a hand-pose L2; ours:
// optionally an L1 on the body pose's rotation matrices against the data's poses. Every
// step logs the mean joint-angle error against those poses (pose_deg): the markers alone
// leave a twist about a bone's axis free, which the marker error cannot show.
#include <torch/types.h>

#include <filesystem>
#include <memory>

#include "body/body_loading.h"
#include "body/body_model.h"
#include "core/dist.h"
#include "core/error.h"
#include "core/rotation.h"
#include "data/dataset.h"
#include "data/h5.h"
#include "data/prepare.h"
#include "train/dataset_trainer.h"
#include "train/trainers.h"

namespace fs = std::filesystem;

namespace gm {

BodyRegressor buildRegressor(const TrainRegressorConfig& c, int64_t K) {
  return BodyRegressor(regressorOptionsFor(c, K));
}

namespace {

class RegressorTrainer : public DatasetTrainer {
 public:
  explicit RegressorTrainer(const TrainRegressorConfig& c) : c_(c) {
    const Gender g = parseGender(c.gender);
    PrimitiveDatasetOptions o;
    o.gender = genderCode(g);
    openData(c.data, o, c.optim.batch_size, c.gender + " primitives");
    ids_ = H5Reader(c.data.train).attrInts("/", "marker_vertex_ids");
    body_ = std::make_unique<BodyModel>(loadBodyModel(c.body, g));
    basis_ = body_->markerBasis(ids_);  // what every step's prepare() shares
    model_ = buildRegressor(c, train_->numMarkers());
  }
  std::string kind() const override { return "regressor"; }
  std::string network() const override { return optionsYaml(model_->options); }
  torch::nn::Module& module() override { return *model_; }

 private:
  StepLoss loss(const PrimitiveSet& ds, const std::vector<int64_t>& idx) override {
    PrimitiveBatch b = ds.get(idx);
    const int64_t B = b.markers.size(0), F = b.markers.size(1), K = b.markers.size(2);
    auto markers = b.markers.reshape({B * F, K * 3});
    auto betas = b.betas.repeat_interleave(F, 0);
    auto params = model_->forward(markers, betas);
    ShapeCache cache = body_->prepare({b.betas, {}}, basis_);  // poses are body-major
    auto fk = body_->forwardSelected(cache, BodyPose::fromParams93(params)).vertices;
    auto gt = markers.reshape({B * F, K, 3});
    // This rank's shares of the batch means under data-parallel training (dist.h).
    auto rec = dist::shardShare((fk - gt).abs().mean());
    auto hand = dist::shardShare(params.narrow(1, 69, 24).pow(2).mean());
    // Body pose against the data's: rotation matrices (no axis-angle wrap-around), and
    // the angle of R_pred^T R_gt for the log.
    auto r_pred = rot::aaToMatrix(params.narrow(1, 6, 63).reshape({B * F, 21, 3}));
    auto r_gt =
        rot::aaToMatrix(b.params.reshape({B * F, -1}).narrow(1, 6, 63).reshape({B * F, 21, 3}));
    auto pose = dist::shardShare((r_pred - r_gt).abs().mean());
    const auto rel = at::matmul(r_pred.detach().transpose(-1, -2), r_gt);
    const auto deg = dist::shardShare(rot::matrixToAa(rel).norm(2, -1).mean() * (180.0 / M_PI));
    StepLoss s;
    s.total = c_.weight_rec * rec + c_.weight_hand * hand;
    if (c_.weight_pose > 0) s.total = s.total + c_.weight_pose * pose;
    s.terms = {{"loss", s.total.item<double>()},
               {"rec", rec.item<double>()},
               {"hand", hand.item<double>()},
               {"pose", pose.item<double>()},
               {"pose_deg", deg.item<double>()},
               {"marker_mm",
                1000.0 * dist::shardShare((fk - gt).detach().norm(2, -1).mean()).item<double>()}};
    s.samples = B;
    return s;
  }

  TrainRegressorConfig c_;
  std::unique_ptr<BodyModel> body_;
  std::vector<int64_t> ids_;
  MarkerBasis basis_;
  BodyRegressor model_{nullptr};
};

}  // namespace

TrainResult trainRegressor(const TrainRegressorConfig& c, const TrainFlags& f) {
  torch::manual_seed(c.optim.seed);  // weight initialisation follows the seed too
  RegressorTrainer t(c);
  return runTraining(t, {c.optim, c.output_dir, toYaml(c), f});
}

}  // namespace gm
