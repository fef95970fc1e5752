#include "data/prepare.h"

#include <ATen/ATen.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "body/body_loading.h"
#include "body/body_model.h"
#include "body/marker_set.h"
#include "core/canonical.h"
#include "core/error.h"
#include "core/fs.h"
#include "core/layout.h"
#include "core/progress.h"
#include "data/h5.h"
#include "data/resample.h"

namespace fs = std::filesystem;

namespace gm {

int genderCode(Gender g) {
  return g == Gender::Male ? 0 : (g == Gender::Female ? 1 : 2);
}

std::vector<std::string> listNpzFiles(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ".npz") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

namespace {

constexpr int kBodyJoints = 22;

// Windows of one sequence, canonicalised at their first frame, flattened for HDF5.
struct Windows {
  int64_t count = 0;
  std::vector<float> markers, joints, params, betas, rotmat, transl;
  std::vector<int32_t> gender, source, start;
};

std::vector<float> toVec(const at::Tensor& t) {
  auto c = t.to(at::kFloat).contiguous();
  return std::vector<float>(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
}

Windows cut(const at::Tensor& markers, const at::Tensor& joints, const at::Tensor& params,
            const at::Tensor& betas, const at::Tensor& pelvis, int len, int gender, int source) {
  Windows w;
  const int64_t T = markers.size(0), K = markers.size(1);
  w.count = T / len;  // non-overlapping; the tail is dropped
  if (w.count == 0) return w;
  const int64_t W = w.count;
  auto m = markers.narrow(0, 0, W * len).reshape({W, len * K, 3});
  auto j = joints.narrow(0, 0, W * len).reshape({W, len, kBodyJoints, 3});
  auto p = params.narrow(0, 0, W * len).reshape({W, len, kBodyParams});
  RigidTransform f = canonicalFrame(j.select(1, 0));
  w.markers = toVec(f.toLocal(m));
  w.joints = toVec(f.toLocal(j.reshape({W, len * kBodyJoints, 3})));
  w.params = toVec(reexpressParams(p, f, pelvis.expand({W, 3})));
  w.betas = toVec(betas.reshape({1, -1}).expand({W, betas.numel()}));
  w.rotmat = toVec(f.R);
  w.transl = toVec(f.t.reshape({W, 3}));
  w.gender.assign(W, gender);
  w.source.assign(W, source);
  for (int64_t i = 0; i < W; ++i) w.start.push_back(static_cast<int32_t>(i * len));
  return w;
}

struct SeqResult {
  bool ok = false;
  std::string reason;  // when skipped
  bool quiet = false;  // not a motion (shape.npz): skipped without a warning
  MotionSequence seq;  // resampled
  Windows prims, clips;
};

class Preparer {
 public:
  explicit Preparer(const DataPrepareConfig& c) : c_(c) {
    for (Gender g : {Gender::Male, Gender::Female, Gender::Neutral}) {
      // Genders without a model file are skipped per sequence, with the reason.
      if (fs::exists(fs::path(c.body.model_dir) / bodyModelFileName(g)))
        models_[genderCode(g)] = std::make_unique<BodyModel>(loadBodyModel(c.body, g));
    }
    if (models_.empty())
      throw IoError(c.body.model_dir + ": no SMPLX_{MALE,FEMALE,NEUTRAL}.npz body model found");
    const int64_t V = models_.begin()->second->numVertices();
    markers_ = loadMarkerSet(c.markers, V);
  }

  const MarkerSet& markers() const { return markers_; }

  SeqResult process(const std::string& file, int source_index) const {
    SeqResult r;
    AmassRead a = readAmass(file);
    if (a.status != AmassStatus::Ok) {
      r.reason = a.message;
      r.quiet = a.status == AmassStatus::NotAMotion;
      return r;
    }
    const int len = c_.primitive_frames;
    MotionSequence s = resampleMotion(a.seq, c_.fps);
    if (s.frames < len) {
      r.reason = file + ": too short: " + std::to_string(s.frames) + " frames at " +
                 std::to_string(static_cast<int>(c_.fps)) + " fps, a primitive needs " +
                 std::to_string(len);
      return r;
    }
    auto it = models_.find(genderCode(s.gender));
    if (it == models_.end()) {
      r.reason = file + ": no " + genderName(s.gender) + " body model in " + c_.body.model_dir;
      return r;
    }
    const BodyModel& m = *it->second;
    at::NoGradGuard ng;
    const int64_t T = s.frames;
    auto betas = at::zeros({1, c_.body.num_betas});  // AMASS gives 10 (or more) used betas
    const int64_t nb = std::min<int64_t>(c_.body.num_betas, static_cast<int64_t>(s.betas.size()));
    betas.narrow(1, 0, nb).copy_(at::tensor(s.betas).narrow(0, 0, nb).reshape({1, nb}));
    auto params = at::zeros({T, kBodyParams});
    params.narrow(1, 0, 3).copy_(at::tensor(s.transl).reshape({T, 3}));
    params.narrow(1, 3, 3).copy_(at::tensor(s.root_orient).reshape({T, 3}));
    params.narrow(1, 6, 63).copy_(at::tensor(s.pose_body).reshape({T, 63}));
    ShapeCache cache = m.prepare({betas, {}}, markers_.vertex_ids);
    std::vector<at::Tensor> mk, jt;
    for (int64_t t0 = 0; t0 < T; t0 += 2048) {
      const int64_t n = std::min<int64_t>(2048, T - t0);
      auto out = m.forwardSelected(cache, BodyPose::fromParams93(params.narrow(0, t0, n)));
      mk.push_back(out.vertices);
      jt.push_back(out.joints.narrow(1, 0, kBodyJoints));
    }
    auto markers = at::cat(mk, 0), joints = at::cat(jt, 0);
    auto pelvis = cache.joints_rest.select(1, 0);  // [1,3]
    const int g = genderCode(s.gender);
    r.prims = cut(markers, joints, params, betas, pelvis, len, g, source_index);
    r.clips =
        cut(markers, joints, params, betas, pelvis, len * c_.clip_primitives, g, source_index);
    r.seq = std::move(s);
    r.ok = true;
    return r;
  }

 private:
  const DataPrepareConfig& c_;
  std::map<int, std::unique_ptr<BodyModel>> models_;
  MarkerSet markers_;
};

void createGroup(H5Writer& w, const std::string& g, int64_t len, int64_t K, int64_t nb) {
  w.createGroup(g);
  w.createFloat(g + "/markers", {len, K, 3});
  w.createFloat(g + "/joints", {len, kBodyJoints, 3});
  w.createFloat(g + "/params", {len, kBodyParams});
  w.createFloat(g + "/betas", {nb});
  w.createInt(g + "/gender", {});
  w.createFloat(g + "/transf_rotmat", {3, 3});
  w.createFloat(g + "/transf_transl", {3});
  w.createInt(g + "/source", {});
  w.createInt(g + "/frame_start", {});
  w.attr(g, "frames", static_cast<double>(len));
}

void appendWindows(H5Writer& w, const std::string& g, const Windows& x) {
  if (x.count == 0) return;
  w.append(g + "/markers", x.markers.data(), x.count);
  w.append(g + "/joints", x.joints.data(), x.count);
  w.append(g + "/params", x.params.data(), x.count);
  w.append(g + "/betas", x.betas.data(), x.count);
  w.append(g + "/gender", x.gender.data(), x.count);
  w.append(g + "/transf_rotmat", x.rotmat.data(), x.count);
  w.append(g + "/transf_transl", x.transl.data(), x.count);
  w.append(g + "/source", x.source.data(), x.count);
  w.append(g + "/frame_start", x.start.data(), x.count);
}

SplitReport prepareSplit(const DataPrepareConfig& c, const Preparer& prep, const std::string& split,
                         const std::vector<std::string>& subsets) {
  SplitReport rep;
  rep.split = split;
  rep.output = (fs::path(c.output_dir) / (split + ".h5")).string();
  std::vector<std::string> files, subset_of;
  for (const auto& sub : subsets) {
    const fs::path dir = fs::path(c.input_dir) / sub;
    if (!fs::is_directory(dir))
      throw ConfigError("splits." + split + ": subset folder '" + dir.string() + "' not found");
    for (auto& f : listNpzFiles(dir.string())) {
      files.push_back(f);
      subset_of.push_back(sub);
    }
  }
  if (c.max_sequences > 0 && static_cast<int>(files.size()) > c.max_sequences) {
    files.resize(c.max_sequences);
    subset_of.resize(c.max_sequences);
  }
  const int64_t N = static_cast<int64_t>(files.size());
  const int64_t K = prep.markers().size(), len = c.primitive_frames;

  H5Writer w(rep.output);
  createGroup(w, "/primitives", len, K, c.body.num_betas);
  createGroup(w, "/clips", len * c.clip_primitives, K, c.body.num_betas);

  // Workers process sequences in any order; the writer appends them in file order, so
  // the output does not depend on the number of workers.
  std::vector<std::unique_ptr<SeqResult>> results(N);
  std::mutex mu;
  std::condition_variable cv;
  std::atomic<int64_t> next{0};
  auto work = [&] {
    for (int64_t i; (i = next++) < N;) {
      auto r = std::make_unique<SeqResult>();
      try {
        *r = prep.process(files[i], static_cast<int>(i));
      } catch (const std::exception& e) {
        r->ok = false;
        r->reason = files[i] + ": " + e.what();
      }
      std::lock_guard<std::mutex> lk(mu);
      results[i] = std::move(r);
      cv.notify_all();
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::max(1, c.workers); ++t) pool.emplace_back(work);

  std::vector<std::string> src_files, src_subsets;
  std::vector<int32_t> src_frames, src_gender;
  std::vector<float> src_fps;
  Progress progress("prepare " + split, N, "frames");
  for (int64_t i = 0; i < N; ++i) {
    std::unique_ptr<SeqResult> r;
    {
      std::unique_lock<std::mutex> lk(mu);
      cv.wait(lk, [&] { return results[i] != nullptr; });
      r = std::move(results[i]);
    }
    if (r->ok) {
      appendWindows(w, "/primitives", r->prims);
      appendWindows(w, "/clips", r->clips);
      rep.sequences++;
      rep.frames += r->seq.frames;
      rep.primitives += r->prims.count;
      rep.clips += r->clips.count;
    } else if (!r->quiet) {
      rep.skipped.push_back({files[i], r->reason});
      std::fprintf(stderr, "prepare %s: skipped %s\n", split.c_str(), r->reason.c_str());
    }
    // Every file gets a source row (index i), so `source` indexes this table directly.
    src_files.push_back(fs::relative(files[i], c.input_dir).string());
    src_subsets.push_back(subset_of[i]);
    src_frames.push_back(r->ok ? static_cast<int32_t>(r->seq.frames) : 0);
    src_gender.push_back(r->ok ? genderCode(r->seq.gender) : -1);
    src_fps.push_back(r->ok ? static_cast<float>(r->seq.fps) : 0.f);
    progress.update(i + 1, static_cast<double>(rep.frames));
  }
  for (auto& t : pool) t.join();
  progress.finish();

  w.createGroup("/sources");
  w.writeStrings("/sources/file", src_files);
  w.writeStrings("/sources/subset", src_subsets);
  w.createInt("/sources/frames", {});
  w.append("/sources/frames", src_frames.data(), N);
  w.createInt("/sources/gender", {});
  w.append("/sources/gender", src_gender.data(), N);
  nlohmann::json names = prep.markers().names;
  w.attr("/", "format", std::string("gamma-primitives"));
  w.attr("/", "format_version", 1.0);
  w.attr("/", "split", split);
  w.attr("/", "fps", c.fps);
  w.attr("/", "primitive_frames", static_cast<double>(len));
  w.attr("/", "clip_frames", static_cast<double>(len * c.clip_primitives));
  w.attr("/", "marker_names", names.dump());
  w.attr("/", "marker_vertex_ids", prep.markers().vertex_ids);
  w.attr("/", "marker_set", c.markers);
  w.attr("/", "body_model", c.body.model_dir);
  w.attr("/", "gender_codes", std::string("{\"male\": 0, \"female\": 1, \"neutral\": 2}"));
  w.attr("/", "config", toYaml(c));
  w.commit();
  rep.seconds = progress.elapsedSeconds();
  return rep;
}

}  // namespace

PrepareReport runDataPrepare(const DataPrepareConfig& c) {
  if (!fs::is_directory(c.input_dir))
    throw IoError(c.input_dir + ": input folder not found (key 'input_dir')");
  ensureDirectory(c.output_dir);
  Preparer prep(c);
  PrepareReport out;
  nlohmann::json report = nlohmann::json::object();
  for (const auto& [split, subsets] : c.splits) {
    out.splits.push_back(prepareSplit(c, prep, split, subsets));
    const auto& s = out.splits.back();
    nlohmann::json skipped = nlohmann::json::array();
    for (const auto& k : s.skipped) skipped.push_back({{"file", k.file}, {"reason", k.reason}});
    report[split] = {{"output", s.output},
                     {"sequences", s.sequences},
                     {"frames", s.frames},
                     {"primitives", s.primitives},
                     {"clips", s.clips},
                     {"seconds", s.seconds},
                     {"frames_per_second", s.seconds > 0 ? s.frames / s.seconds : 0.0},
                     {"skipped", skipped}};
  }
  out.report_json = (fs::path(c.output_dir) / "prepare_report.json").string();
  out.config_yaml = (fs::path(c.output_dir) / "prepare.config.yaml").string();
  writeFileAtomic(out.report_json, report.dump(2) + "\n");
  writeFileAtomic(out.config_yaml, toYaml(c));
  return out;
}

}  // namespace gm
