#include "infer/evaluate_realism.h"

#include <torch/torch.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.h"
#include "core/fs.h"
#include "core/plot.h"
#include "core/progress.h"
#include "data/dataset.h"
#include "infer/generate.h"
#include "infer/models.h"

namespace gm {

namespace {

std::vector<double> toDoubles(const at::Tensor& t) {
  auto c = t.to(at::kDouble).contiguous();
  return std::vector<double>(c.data_ptr<double>(), c.data_ptr<double>() + c.numel());
}

struct Scored {
  std::vector<double> contact, speed, foot_height;
  double skating_sum = 0, jerk_sum = 0, prior_sum = 0;
  int64_t n = 0, prior_n = 0;
  RunPersistence runs;
};

// Scores one motion: markers [T,K,3] of the body mesh (world), params [T,93] (world).
void score(Scored& s, const at::Tensor& markers, const at::Tensor& params,
           const std::vector<int64_t>& contact_idx, const std::vector<int64_t>& feet,
           InferenceModels& models) {
  ContactOptions co;
  auto sel = markers.index_select(1, at::tensor(contact_idx, at::kLong));
  auto c = contactScore(primitiveWindows(sel), 0.0, co);
  auto v = toDoubles(c);
  s.contact.insert(s.contact.end(), v.begin(), v.end());
  const auto fm = markers.index_select(1, at::tensor(feet, at::kLong));
  s.skating_sum += footSkatingRatio(fm, 0.0, co);
  const auto fh = toDoubles(fm.select(-1, 2).amin(1));
  s.foot_height.insert(s.foot_height.end(), fh.begin(), fh.end());
  s.jerk_sum += meanJerk(markers, co.fps);
  const auto sp = windowPelvisSpeeds(params, co.fps);
  s.speed.insert(s.speed.end(), sp.begin(), sp.end());
  const at::Tensor pose = params.narrow(1, 6, 63);
  if (models.hasPosePrior()) {
    s.prior_sum += models.posePrior()->encodeMean(pose).norm(2, 1).mean().item<double>();
    ++s.prior_n;
  }
  ++s.n;
}

RealismRow rowOf(const std::string& name, const Scored& s) {
  RealismRow r;
  r.name = name;
  r.contact = quartiles(s.contact);
  r.pelvis_speed = quartiles(s.speed);
  r.foot_height = quartiles(s.foot_height);
  r.skating = s.n ? s.skating_sum / s.n : 0;
  r.jerk = s.n ? s.jerk_sum / s.n : 0;
  r.prior_norm = s.prior_n ? s.prior_sum / s.prior_n : -1;
  r.runs = s.runs;
  return r;
}

// Markers of the body mesh for stitched params [T,93] (what a viewer shows).
at::Tensor meshMarkers(InferenceModels& models, Gender g, const at::Tensor& betas,
                       const at::Tensor& params) {
  const BodyModel& bm = models.body(g);
  ShapeCache cache = bm.prepare({betas.reshape({1, -1}), {}}, models.markers().vertex_ids);
  return bm.forwardSelected(cache, BodyPose::fromParams93(params)).vertices;
}

}  // namespace

RealismResult runEvaluateRealism(const EvaluateRealismConfig& c, bool quiet) {
  torch::NoGradGuard ng;
  InferenceModels models =
      InferenceModels::load(c.models, c.body, c.markers, c.start.source == "pose_prior");
  ensureDirectory(c.output_dir);
  writeFileAtomic(c.output_dir + "/config.yaml", toYaml(c));
  const auto feet = models.markers().footIndices();
  std::vector<int64_t> contact_idx = feet;
  if (c.contact_markers == "all") {
    contact_idx.clear();
    for (int64_t k = 0; k < models.numMarkers(); ++k) contact_idx.push_back(k);
  }
  RealismResult res;
  std::vector<BoxGroup> boxes, speed_boxes;
  std::ostringstream csv;
  csv << "variant,sequence,primitive,contact\n";

  if (!c.real_data.empty()) {
    PrimitiveDataset data(c.real_data);
    const int64_t n = std::min<int64_t>(c.real_primitives, data.size());
    const auto origins = data.origins();
    Scored s;
    // The speeds of consecutive windows of one clip, for run persistence: a run of windows
    // ends at a clip boundary or where a scored window does not follow the last.
    std::vector<double> clip_speeds;
    PrimitiveDataset::Origin last;
    auto endClip = [&] {
      countRunPersistence(clip_speeds, c.run_speed, s.runs);
      clip_speeds.clear();
    };
    // Evenly spaced primitives across the whole split.
    for (int64_t i = 0; i < n; ++i) {
      const int64_t idx = n == data.size() ? i : i * data.size() / n;
      PrimitiveBatch b = data.get({idx});
      const int code = static_cast<int>(b.gender[0].item<int64_t>());
      const Gender g = code == 0 ? Gender::Male : code == 1 ? Gender::Female : Gender::Neutral;
      if (!models.hasGender(g)) continue;
      // World params from the canonical ones; then the same mesh-marker path as generated.
      RigidTransform to_world{b.transf_rotmat, b.transf_transl.unsqueeze(1)};
      const BodyModel& bm = models.body(g);
      auto off = bm.pelvisOffset({b.betas, {}});
      auto p = reexpressParams(b.params, to_world.inverse(), off)[0];
      auto m = meshMarkers(models, g, b.betas[0], p);
      const size_t before = s.contact.size();
      score(s, m, p, contact_idx, feet, models);
      for (size_t k = before; k < s.contact.size(); ++k)
        csv << "real," << i << ",0," << s.contact[k] << "\n";
      if (!origins.empty()) {
        const auto& o = origins[idx];
        if (o.source != last.source || o.frame_start != last.frame_start + data.frames()) endClip();
        clip_speeds.push_back(s.speed.back());
        last = o;
      }
    }
    endClip();
    res.rows.push_back(rowOf("real", s));
    boxes.push_back({"REAL", s.contact});
    speed_boxes.push_back({"REAL", s.speed});
  }

  for (const auto& v : c.variants) {
    if (!v.predictor_1f.empty())
      models.setPredictor(1, v.predictor_1f);
    else if (!c.models.predictor_1f.empty())
      models.setPredictor(1, c.models.predictor_1f);
    if (!v.predictor_2f.empty())
      models.setPredictor(2, v.predictor_2f);
    else if (!c.models.predictor_2f.empty())
      models.setPredictor(2, c.models.predictor_2f);
    Progress prog("realism " + v.name,
                  primitivesFor(c.duration, v.synthesis.use_2frame) * c.num_sequences, "body-s");
    SynthesisRun run = synthesizeRandom(models, {.synthesis = v.synthesis,
                                                 .search = v.search,
                                                 .start = c.start,
                                                 .sequences = c.num_sequences,
                                                 .duration = c.duration,
                                                 .batch = c.batch,
                                                 .seed = c.seed,
                                                 .progress = quiet ? nullptr : &prog});
    if (!quiet) prog.finish();
    Scored s;
    for (size_t i = 0; i < run.sequences.size(); ++i) {
      const auto& q = run.sequences[i];
      auto m = meshMarkers(models, q.gender, q.betas, q.params);
      const size_t before = s.contact.size(), before_speed = s.speed.size();
      score(s, m, q.params, contact_idx, feet, models);
      countRunPersistence({s.speed.begin() + before_speed, s.speed.end()}, c.run_speed, s.runs);
      for (size_t k = before; k < s.contact.size(); ++k)
        csv << v.name << "," << i << "," << (k - before) << "," << s.contact[k] << "\n";
    }
    RealismRow row = rowOf(v.name, s);
    row.body_seconds_per_second = run.seconds > 0 ? run.body_seconds / run.seconds : 0;
    res.rows.push_back(row);
    boxes.push_back({v.name, s.contact});
    speed_boxes.push_back({v.name, s.speed});
  }

  nlohmann::json j = nlohmann::json::array();
  std::ostringstream sum;
  sum << "variant,primitives,contact_q1,contact_median,contact_q3,contact_mean,skating_ratio,"
         "mean_jerk,prior_norm,body_seconds_per_second,speed_p10,speed_q1,speed_median,speed_q3,"
         "speed_p90,foot_height_q1,foot_height_median,foot_height_q3,run_windows,run_persistence\n";
  for (const auto& r : res.rows) {
    j.push_back(
        {{"variant", r.name},
         {"primitives", r.contact.count},
         {"contact",
          {{"q1", r.contact.q1},
           {"median", r.contact.median},
           {"q3", r.contact.q3},
           {"mean", r.contact.mean}}},
         {"pelvis_speed",
          {{"p10", r.pelvis_speed.p10},
           {"q1", r.pelvis_speed.q1},
           {"median", r.pelvis_speed.median},
           {"q3", r.pelvis_speed.q3},
           {"p90", r.pelvis_speed.p90},
           {"mean", r.pelvis_speed.mean}}},
         {"foot_height",
          {{"q1", r.foot_height.q1}, {"median", r.foot_height.median}, {"q3", r.foot_height.q3}}},
         {"skating_ratio", r.skating},
         {"mean_jerk", r.jerk},
         {"prior_norm", r.prior_norm},
         {"body_seconds_per_second", r.body_seconds_per_second},
         {"run_persistence",
          {{"run_speed", c.run_speed},
           {"windows", r.runs.fast},
           {"share", r.runs.fast ? nlohmann::json(r.runs.share()) : nlohmann::json()}}}});
    sum << r.name << "," << r.contact.count << "," << r.contact.q1 << "," << r.contact.median << ","
        << r.contact.q3 << "," << r.contact.mean << "," << r.skating << "," << r.jerk << ","
        << r.prior_norm << "," << r.body_seconds_per_second << "," << r.pelvis_speed.p10 << ","
        << r.pelvis_speed.q1 << "," << r.pelvis_speed.median << "," << r.pelvis_speed.q3 << ","
        << r.pelvis_speed.p90 << "," << r.foot_height.q1 << "," << r.foot_height.median << ","
        << r.foot_height.q3 << "," << r.runs.fast << "," << r.runs.share() << "\n";
  }
  res.csv = c.output_dir + "/summary.csv";
  res.json = c.output_dir + "/summary.json";
  res.png = c.output_dir + "/contact_boxplot.png";
  writeFileAtomic(res.csv, sum.str());
  writeFileAtomic(res.json, j.dump(2) + "\n");
  writeFileAtomic(c.output_dir + "/contact_scores.csv", csv.str());
  PlotOptions po;
  po.title = "CONTACT SCORE PER PRIMITIVE (EQ. 11)";
  po.xlabel = "";
  po.width = std::max(600, 140 * static_cast<int>(boxes.size()) + 120);
  writeBoxPlot(res.png, boxes, po);
  po.title = "HORIZONTAL PELVIS SPEED PER 10-FRAME WINDOW [M/S]";
  writeBoxPlot(c.output_dir + "/speed_boxplot.png", speed_boxes, po);
  return res;
}

}  // namespace gm
