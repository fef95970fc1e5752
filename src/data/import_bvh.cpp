#include "data/import_bvh.h"

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>

#include "body/body_loading.h"
#include "core/error.h"
#include "core/fs.h"
#include "core/progress.h"

namespace fs = std::filesystem;

namespace gm {

namespace {

bool isBvh(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), ::tolower);
  return e == ".bvh";
}

// (input file, output path relative to the output folder), sorted per input.
std::vector<std::pair<std::string, std::string>> listInputs(const std::vector<std::string>& in) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& i : in) {
    if (fs::is_directory(i)) {
      std::vector<std::pair<std::string, std::string>> here;
      for (const auto& e : fs::recursive_directory_iterator(i))
        if (e.is_regular_file() && isBvh(e.path()))
          here.emplace_back(e.path().string(),
                            fs::relative(e.path(), i).replace_extension(".npz").string());
      std::sort(here.begin(), here.end());
      if (here.empty()) throw IoError(i + ": no .bvh files in this folder");
      out.insert(out.end(), here.begin(), here.end());
    } else if (fs::is_regular_file(i)) {
      out.emplace_back(i, fs::path(i).filename().replace_extension(".npz").string());
    } else {
      throw IoError(i + ": no such BVH file or folder");
    }
  }
  return out;
}

// FNV-1a: a hash that, unlike std::hash, is the same on every platform and run.
uint64_t stableHash(const std::string& s) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

std::vector<float> clipBetas(const std::string& rel, uint64_t seed, double sd, int n) {
  std::mt19937_64 rng(stableHash(rel) ^ (seed * 0x9E3779B97F4A7C15ull));
  std::normal_distribution<double> N(0.0, sd);
  std::vector<float> b(n);
  for (auto& v : b) v = static_cast<float>(std::clamp(N(rng), -3.0, 3.0));
  return b;
}

}  // namespace

ImportBvhReport runImportBvh(const ImportBvhOptions& o) {
  if (o.output_dir.empty()) throw CheckError("--out DIR is required");
  if (o.inputs.empty()) throw CheckError("at least one BVH file or folder is required");
  if (!(o.betas_std >= 0 && o.betas_std <= 3))
    throw CheckError("--betas-std: expected a standard deviation in [0, 3]");
  if (o.betas_std > 0 && o.retarget.fit_betas)
    throw CheckError("--betas-std and --fit-betas both set the shape: choose one");
  const SkeletonMapConfig map = skeletonMap(o.skeleton);
  const auto files = listInputs(o.inputs);
  const BodyModel model = loadBodyModel(o.body, o.retarget.gender);
  ensureDirectory(o.output_dir);

  ImportBvhReport rep;
  rep.skeleton_yaml = (fs::path(o.output_dir) / "skeleton_map.yaml").string();
  writeFileAtomic(rep.skeleton_yaml, toYaml(map));
  Progress progress("import-bvh", static_cast<int64_t>(files.size()), "frames");
  double frames = 0;
  nlohmann::json clips = nlohmann::json::array();
  for (size_t i = 0; i < files.size(); ++i) {
    const auto& [in, rel] = files[i];
    RetargetOptions ro = o.retarget;
    if (o.betas_std > 0) ro.betas = clipBetas(rel, o.seed, o.betas_std, model.options().num_betas);
    Retargeted r = retargetBvh(readBvh(in), map, model, ro);
    const std::string outp = (fs::path(o.output_dir) / rel).string();
    ensureDirectory(fs::path(outp).parent_path().string());
    r.seq.source = in;
    writeAmassSmplx(outp, r.seq);
    const RetargetReport& q = r.report;
    clips.push_back({{"input", in},
                     {"output", outp},
                     {"source_frames", q.source_frames},
                     {"source_fps", q.source_fps},
                     {"frames", q.frames},
                     {"fps", q.fps},
                     {"source_leg_m", q.source_leg},
                     {"target_leg_m", q.target_leg},
                     {"root_scale", q.root_scale},
                     {"floor_shift_m", q.floor_shift},
                     {"bone_angle_mean_deg", q.bone_angle_mean},
                     {"bone_angle_max_deg", q.bone_angle_max},
                     {"bone_length_rms_m", q.bone_length_rms},
                     {"betas", q.betas}});
    rep.clips.push_back({in, outp, q});
    frames += static_cast<double>(q.source_frames);
    progress.update(static_cast<int64_t>(i + 1), frames);
  }
  progress.finish();
  rep.seconds = progress.elapsedSeconds();
  nlohmann::json j = {{"skeleton", map.name},
                      {"skeleton_map", rep.skeleton_yaml},
                      {"body_model_dir", o.body.model_dir},
                      {"gender", genderName(o.retarget.gender)},
                      {"fit_betas", o.retarget.fit_betas},
                      {"betas_std", o.betas_std},
                      {"seed", o.seed},
                      {"fps", o.retarget.fps},
                      {"align_floor", o.retarget.align_floor},
                      {"seconds", rep.seconds},
                      {"clips", clips}};
  rep.report_json = (fs::path(o.output_dir) / "import_report.json").string();
  writeFileAtomic(rep.report_json, j.dump(2) + "\n");
  return rep;
}

}  // namespace gm
