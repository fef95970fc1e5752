#include "train/train_config.h"

#include "core/config_section.h"
#include "models/body_regressor.h"
#include "models/marker_predictor.h"
#include "models/pose_prior.h"

namespace gm {
using namespace config_detail;

namespace {

void readOptim(Section s, OptimConfig& o) {
  s.number("learning_rate", o.learning_rate, 1e-7, 1, "Adam step size",
           "learning rate at the start (constant for num_epochs_fix epochs)");
  s.number("batch_size", o.batch_size, 1, 65536, "windows", "training windows per step");
  s.number("num_epochs", o.num_epochs, 1, 100000, "epochs", "length of the training");
  s.number("num_epochs_fix", o.num_epochs_fix, 0, 100000, "epochs",
           "constant learning rate for these, then linear decay to 0 (<= num_epochs)");
  s.number("grad_clip", o.grad_clip, 0, 1e6, "L2 norm, 0 = off", "gradient norm clip");
  s.number("save_every", o.save_every, 1, 100000, "epochs",
           "checkpoint period (the last epoch is always saved)");
  s.number("seed", o.seed, 0, 1.8e19, "", "batches and noise are derived from (seed, epoch)");
  s.finish();
  s.require(o.num_epochs_fix <= o.num_epochs, s.full("num_epochs_fix"), "a value <= num_epochs");
}

void readTrainData(Section s, TrainDataConfig& d) {
  s.path("train", d.train, "<split>.h5 from `gamma data prepare`");
  s.path("val", d.val, "validation split");
  s.items("mix", d.mix, TrainDataConfig::Mix{}, ItemStyle{true, false},
          "a list of {file, weight} mappings",
          "further training files: each epoch draws round(weight x rows) rows of each beside "
          "every row of `train` once (weight < 1: an evenly spaced subset, > 1: rows "
          "repeated)",
          [](Section& m, TrainDataConfig::Mix& x) {
            m.path("file", x.file, "a prepared .h5 with the same markers");
            m.number("weight", x.weight, 0.001, 100, "draws per row and epoch",
                     "rows of this file drawn per epoch, as a multiple of its size");
            m.finish();
            m.require(!x.file.empty(), m.full("file"), "a path to a prepared .h5 file");
          });
  s.number("fast_speed", d.fast_speed, 0, 20, "m/s",
           "training rows whose pelvis moves at least this fast over the window (0: off) ...");
  s.number("fast_repeat", d.fast_repeat, 1, 100, "count",
           "... are drawn this many times per epoch (rebalancing the rare runs)");
  s.finish();
  s.require(!d.train.empty(), s.full("train"), "a path to a prepared .h5 file");
  s.require(!d.val.empty(), s.full("val"), "a path to a prepared .h5 file");
}

const char* kOutputDoc = "checkpoints, log.csv, losses.png and config.yaml go here";

void requireOutput(Section& s, const std::string& out) {
  s.require(!out.empty(), "output_dir", "a folder for checkpoints and logs");
}

void describeTrainPredictor(Section& s, TrainPredictorConfig& c) {
  readTrainData(s.sub("data"), c.data);
  s.path("output_dir", c.output_dir, kOutputDoc);
  Section m = s.sub("model");
  m.number("t_his", c.t_his, 1, 2, "seed frames", "the 1-frame and 2-frame models");
  m.number("h_dim", c.h_dim, 8, 4096, "", "hidden width of the encoder and decoder GRUs");
  m.number("z_dim", c.z_dim, 1, 1024, "", "latent size");
  m.boolean("residual", c.residual, "the decoder predicts offsets from the last seed frame");
  m.finish();
  Section l = s.sub("loss");
  l.number("weight_rec", c.weight_rec, 0, 1e3, "", "L1 reconstruction (Eq. 1)");
  l.number("weight_td", c.weight_td, 0, 1e3, "", "L1 of temporal differences (lambda in Eq. 1)");
  l.number("weight_kld", c.weight_kld, 0, 1e3, "", "KL divergence term");
  l.boolean("robust_kld", c.robust_kld, "Psi(s) = sqrt(1 + s^2) - 1 on the KLD (paper 3.2)");
  l.number("weight_contact", c.weight_contact, 0, 1e3, "",
           "ours, not the paper's: 1 - the Eq. 11 contact score of each primitive decoded "
           "from a latent of N(0, contact_latent_std^2 I) (seed + future, in world "
           "coordinates, where the prepared data's floor is z = 0), so that the latents a "
           "policy may choose plant a foot; 0 = off (single primitives only)");
  l.number("contact_latent_std", c.contact_latent_std, 0.05, 5, "std-devs",
           "spread of the contact term's latents, z ~ N(0, std^2 I): above 1 reaches the "
           "tails a policy picks from");
  l.finish();
  Section r = s.sub("rollout");
  r.boolean("enabled", c.rollout, "fine-tune over chained primitives of the rollout clips");
  r.number("max_rollout", c.max_rollout, 1, 100, "primitives", "longest chain trained");
  r.finish();
  Section g = s.sub("goal");
  g.boolean("enabled", c.goal_cond,
            "g-CVAE (the Table-1 baseline): the seed encoder also sees the Eq. 3 goal "
            "features, goals drawn on the ray through the data's own future pelvis");
  g.number("max_distance", c.goal_max_distance, 0, 100, "m",
           "training goals lie on the ray from the primitive's first to its last pelvis, "
           "at a distance uniform in [its travel, this] (primitives moving < 5 cm: their "
           "last pelvis)");
  g.finish();
  readOptim(s.sub("optim"), c.optim);
  s.finish();
  requireOutput(s, c.output_dir);
  s.require(!(c.goal_cond && c.rollout), "goal.enabled",
            "false with rollout.enabled (the g-CVAE trains on single primitives)");
  s.require(!(c.weight_contact > 0 && c.rollout), "loss.weight_contact",
            "0 with rollout.enabled (the contact term trains single primitives)");
}

void describeTrainRegressor(Section& s, TrainRegressorConfig& c) {
  readTrainData(s.sub("data"), c.data);
  readBodyModel(s.sub("body"), c.body);
  s.choice("gender", c.gender, {"male", "female", "neutral"}, "body model the regressor is for");
  s.path("output_dir", c.output_dir, kOutputDoc);
  Section m = s.sub("model");
  m.number("h_dim", c.h_dim, 8, 4096, "", "hidden width");
  m.number("n_blocks", c.n_blocks, 1, 100, "count", "residual blocks");
  m.number("n_recur", c.n_recur, 1, 20, "count", "recurrent refinement passes");
  m.finish();
  Section l = s.sub("loss");
  l.number("weight_rec", c.weight_rec, 0, 1e3, "", "L1 of the markers through the body (Eq. 2)");
  l.number("weight_hand", c.weight_hand, 0, 1e3, "", "hand-PCA L2 (alpha in Eq. 2)");
  l.number("weight_pose", c.weight_pose, 0, 1e3, "",
           "ours, not the paper's: L1 between the regressed body-pose rotation matrices and the "
           "data's own, so that a twist the markers hardly see (a shin turned half round, its "
           "foot turned back) costs something; 0 = the paper's loss");
  l.finish();
  readOptim(s.sub("optim"), c.optim);
  s.finish();
  requireOutput(s, c.output_dir);
}

void describeTrainPosePrior(Section& s, TrainPosePriorConfig& c) {
  readTrainData(s.sub("data"), c.data);
  s.path("output_dir", c.output_dir, kOutputDoc);
  Section m = s.sub("model");
  m.number("h_dim", c.h_dim, 8, 4096, "", "hidden width");
  m.number("z_dim", c.z_dim, 1, 512, "", "latent size");
  m.finish();
  Section l = s.sub("loss");
  l.number("weight_kld", c.weight_kld, 0, 1e3, "", "KL divergence term");
  l.finish();
  readOptim(s.sub("optim"), c.optim);
  s.finish();
  requireOutput(s, c.output_dir);
}

}  // namespace

TrainPredictorConfig loadTrainPredictorConfig(const std::string& path) {
  return readYaml<TrainPredictorConfig>(loadYamlFile(path), path, describeTrainPredictor);
}
TrainPredictorConfig loadTrainPredictorConfigText(const std::string& text,
                                                  const std::string& origin) {
  return readYaml<TrainPredictorConfig>(parseYamlText(text, origin), origin,
                                        describeTrainPredictor);
}
std::string toYaml(const TrainPredictorConfig& c) {
  return emitYaml(c, describeTrainPredictor);
}

TrainRegressorConfig loadTrainRegressorConfig(const std::string& path) {
  return readYaml<TrainRegressorConfig>(loadYamlFile(path), path, describeTrainRegressor);
}
std::string toYaml(const TrainRegressorConfig& c) {
  return emitYaml(c, describeTrainRegressor);
}

TrainPosePriorConfig loadTrainPosePriorConfig(const std::string& path) {
  return readYaml<TrainPosePriorConfig>(loadYamlFile(path), path, describeTrainPosePrior);
}
std::string toYaml(const TrainPosePriorConfig& c) {
  return emitYaml(c, describeTrainPosePrior);
}

MarkerPredictorOptions predictorOptionsFor(const TrainPredictorConfig& c, int64_t K,
                                           int64_t frames) {
  MarkerPredictorOptions o;
  o.in_dim(K * 3).h_dim(c.h_dim).z_dim(c.z_dim).t_his(c.t_his).t_pred(frames - c.t_his);
  o.residual(c.residual);
  if (c.goal_cond) o.goal_dim(K * 3);
  return o;
}

BodyRegressorOptions regressorOptionsFor(const TrainRegressorConfig& c, int64_t K) {
  BodyRegressorOptions o;
  o.in_dim(K * 3).num_betas(c.body.num_betas).h_dim(c.h_dim).n_blocks(c.n_blocks);
  o.n_recur(c.n_recur).gender(c.gender);
  return o;
}

PosePriorOptions posePriorOptionsFor(const TrainPosePriorConfig& c) {
  PosePriorOptions o;
  o.h_dim(c.h_dim).z_dim(c.z_dim);
  return o;
}

}  // namespace gm
