#include "data/motion.h"

#include <cmath>
#include <filesystem>
#include <map>

#include "core/error.h"
#include "core/npy.h"

namespace gm {
namespace {

AmassRead fail(AmassStatus s, const std::string& msg) {
  AmassRead r;
  r.status = s;
  r.message = msg;
  return r;
}

bool allFinite(const std::vector<float>& v) {
  for (float x : v)
    if (!std::isfinite(x)) return false;
  return true;
}

}  // namespace

AmassRead readAmass(const std::string& path) {
  const std::string fname = std::filesystem::path(path).filename().string();
  try {
    NpzReader r(path);
    if (!r.has("poses")) {
      if (fname == "shape.npz" || r.has("betas"))
        return fail(AmassStatus::NotAMotion, path + ": no 'poses' (a per-subject shape file)");
      return fail(AmassStatus::Invalid, path + ": key 'poses' is missing");
    }
    AmassRead out;
    MotionSequence& s = out.seq;
    s.source = path;
    NpyArray poses = r.get("poses");
    if (poses.ndim() != 2)
      return fail(AmassStatus::Invalid, path + ": key 'poses': expected a (T, 156|162|165) array");
    const int64_t T = poses.shape[0], W = poses.shape[1];
    if (W != 156 && W != 162 && W != 165)
      return fail(AmassStatus::Invalid, path + ": key 'poses': expected width 156 (SMPL+H) or " +
                                            "162/165 (SMPL-X), got " + std::to_string(W));
    s.frames = T;
    auto pv = poses.toFloats();
    s.root_orient.resize(T * 3);
    s.pose_body.resize(T * 63);
    for (int64_t t = 0; t < T; ++t) {
      for (int k = 0; k < 3; ++k) s.root_orient[t * 3 + k] = pv[t * W + k];
      for (int k = 0; k < 63; ++k) s.pose_body[t * 63 + k] = pv[t * W + 3 + k];
    }
    auto takeExplicit = [&](const char* key, std::vector<float>& dst, int64_t width) -> bool {
      if (!r.has(key)) return true;
      NpyArray a = r.get(key);
      if (a.ndim() != 2 || a.shape[0] != T || a.shape[1] != width) return false;
      dst = a.toFloats();
      return true;
    };
    if (!takeExplicit("root_orient", s.root_orient, 3))
      return fail(AmassStatus::Invalid, path + ": key 'root_orient': expected shape (T, 3)");
    if (!takeExplicit("pose_body", s.pose_body, 63))
      return fail(AmassStatus::Invalid, path + ": key 'pose_body': expected shape (T, 63)");
    if (!r.has("trans")) return fail(AmassStatus::Invalid, path + ": key 'trans' is missing");
    NpyArray trans = r.get("trans");
    if (trans.ndim() != 2 || trans.shape[0] != T || trans.shape[1] != 3)
      return fail(AmassStatus::Invalid,
                  path + ": key 'trans': expected shape (" + std::to_string(T) + ", 3)");
    s.transl = trans.toFloats();
    if (!r.has("betas")) return fail(AmassStatus::Invalid, path + ": key 'betas' is missing");
    auto betas = r.get("betas").toFloats();
    if (betas.size() < 10)
      return fail(AmassStatus::Invalid, path + ": key 'betas': expected at least 10 values, got " +
                                            std::to_string(betas.size()));
    s.betas.assign(betas.begin(), betas.begin() + 10);
    const char* fps_key = r.has("mocap_frame_rate") ? "mocap_frame_rate" : "mocap_framerate";
    if (!r.has(fps_key))
      return fail(AmassStatus::Invalid,
                  path + ": key 'mocap_frame_rate' (or 'mocap_framerate') is missing");
    s.fps = r.get(fps_key).scalar();
    if (!(s.fps > 0 && s.fps < 10000))
      return fail(AmassStatus::Invalid, path + ": key '" + fps_key + "': expected a positive rate");
    if (!r.has("gender")) return fail(AmassStatus::Invalid, path + ": key 'gender' is missing");
    std::string g = r.get("gender").scalarString();
    try {
      s.gender = parseGender(g);
    } catch (const CheckError&) {
      return fail(AmassStatus::Invalid,
                  path + ": key 'gender': expected male, female or " + "neutral, got '" + g + "'");
    }
    for (auto* v : {&s.transl, &s.root_orient, &s.pose_body, &s.betas})
      if (!allFinite(*v))
        return fail(AmassStatus::Invalid, path + ": NaN or infinite values in the motion");
    out.status = AmassStatus::Ok;
    return out;
  } catch (const IoError& e) {
    return fail(AmassStatus::Invalid, e.what());
  } catch (const CheckError& e) {
    return fail(AmassStatus::Invalid, path + ": " + e.what());
  }
}

void writeAmassSmplx(const std::string& path, const MotionSequence& s) {
  const int64_t T = s.frames;
  GAMMA_CHECK(static_cast<int64_t>(s.transl.size()) == T * 3 &&
                  static_cast<int64_t>(s.root_orient.size()) == T * 3 &&
                  static_cast<int64_t>(s.pose_body.size()) == T * 63,
              "writeAmassSmplx: arrays do not match ", T, " frames");
  GAMMA_CHECK(s.pose_hand.empty() || static_cast<int64_t>(s.pose_hand.size()) == T * 90,
              "writeAmassSmplx: pose_hand does not match ", T, " frames");
  std::vector<double> poses(T * 165, 0.0), trans(s.transl.begin(), s.transl.end());
  for (int64_t t = 0; t < T; ++t) {
    for (int k = 0; k < 3; ++k) poses[t * 165 + k] = s.root_orient[t * 3 + k];
    for (int k = 0; k < 63; ++k) poses[t * 165 + 3 + k] = s.pose_body[t * 63 + k];
    // SMPL-X order: root, body, jaw, eyes (zero), then the hands from 75.
    if (!s.pose_hand.empty())
      for (int k = 0; k < 90; ++k) poses[t * 165 + 75 + k] = s.pose_hand[t * 90 + k];
  }
  std::vector<double> betas(16, 0.0);
  for (size_t i = 0; i < s.betas.size() && i < 16; ++i) betas[i] = s.betas[i];
  std::map<std::string, NpyArray> a;
  a["poses"] = NpyArray::fromDoubles(poses, {T, 165});
  a["trans"] = NpyArray::fromDoubles(trans, {T, 3});
  a["betas"] = NpyArray::fromDoubles(betas, {16});
  a["num_betas"] = NpyArray::fromInt64s({16}, {});
  a["gender"] = NpyArray::unicodeScalar(genderName(s.gender));
  a["mocap_frame_rate"] = NpyArray::scalarDouble(s.fps);
  a["mocap_time_length"] = NpyArray::scalarDouble(T / s.fps);
  a["surface_model_type"] = NpyArray::unicodeScalar("smplx");
  a["root_orient"] = NpyArray::fromDoubles(
      std::vector<double>(s.root_orient.begin(), s.root_orient.end()), {T, 3});
  a["pose_body"] =
      NpyArray::fromDoubles(std::vector<double>(s.pose_body.begin(), s.pose_body.end()), {T, 63});
  if (!s.pose_hand.empty())
    a["pose_hand"] =
        NpyArray::fromDoubles(std::vector<double>(s.pose_hand.begin(), s.pose_hand.end()), {T, 90});
  writeNpz(path, a, true);
}

}  // namespace gm
