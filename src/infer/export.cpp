#include "infer/export.h"

#include <torch/torch.h>

#include "body/body_model.h"
#include "body/marker_set.h"
#include "core/layout.h"
#include "data/h5.h"

namespace gm {

namespace {
std::vector<float> floats(const at::Tensor& t) {
  auto c = t.to(at::kFloat).contiguous();
  return std::vector<float>(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
}
}  // namespace

MotionSequence toMotionSequence(const SynthesizedSequence& s, const BodyModel& model,
                                const std::string& source) {
  torch::NoGradGuard ng;
  MotionSequence m;
  m.source = source;
  m.gender = s.gender;
  m.betas = floats(s.betas);
  m.fps = Synthesizer::kFps;
  m.frames = s.params.size(0);
  m.transl = floats(s.params.narrow(1, 0, 3));
  m.root_orient = floats(s.params.narrow(1, 3, 3));
  m.pose_body = floats(s.params.narrow(1, 6, 63));
  auto full = model.fullPose(BodyPose::fromParams93(s.params.to(at::kFloat)), m.frames);
  m.pose_hand = floats(full.narrow(1, 25, 30).reshape({m.frames, 90}));
  return m;
}

void writeSequenceDetails(const std::string& path, const SynthesizedSequence& s,
                          const MarkerSet& markers, const std::string& config_yaml) {
  H5Writer w(path);
  const int64_t P = s.prim_params.size(0), L = s.prim_params.size(1), T = s.params.size(0);
  const int64_t K = markers.size();
  w.createGroup("primitives");
  w.createGroup("motion");
  auto put = [&](const std::string& name, const at::Tensor& t, std::vector<int64_t> row) {
    if (!t.defined()) return;
    w.createFloat(name, row);
    auto v = floats(t);
    w.append(name, v.data(), t.size(0));
  };
  put("primitives/markers", s.prim_markers, {L, K, 3});
  put("primitives/blended", s.prim_blended, {L, K, 3});
  put("primitives/params", s.prim_params, {L, kBodyParams});
  put("primitives/transf_rotmat", s.transf_R, {3, 3});
  put("primitives/transf_transl", s.transf_t, {3});
  put("primitives/z", s.z, {s.z.size(1)});
  put("primitives/cost", s.cost.reshape({P, 1}), {1});
  w.createInt("primitives/t_his", {1});
  std::vector<int32_t> th(s.t_his.begin(), s.t_his.end());
  w.append("primitives/t_his", th.data(), P);
  put("motion/params", s.params, {kBodyParams});
  put("motion/markers", s.markers, {K, 3});
  w.writeStrings("marker_names", markers.names);
  w.attr("/", "gender", genderName(s.gender));
  w.attr("/", "fps", Synthesizer::kFps);
  w.attr("/", "frames", static_cast<double>(T));
  w.attr("/", "primitives", static_cast<double>(P));
  w.attr("/", "config", config_yaml);
  std::vector<int64_t> vid(markers.vertex_ids.begin(), markers.vertex_ids.end());
  w.attr("/", "marker_vertex_ids", vid);
  put("betas", s.betas.reshape({1, -1}), {s.betas.numel()});
  w.commit();
}

}  // namespace gm
