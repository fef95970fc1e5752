#include "targets.h"

#include <unistd.h>

#include <exception>
#include <filesystem>
#include <fstream>
#include <typeinfo>

#include "body/body_config.h"
#include "body/body_loading.h"
#include "body/body_model.h"
#include "body/marker_set.h"
#include "core/error.h"
#include "core/npy.h"
#include "core/torch_save.h"
#include "data/bvh.h"
#include "data/data_config.h"
#include "data/dataset.h"
#include "data/motion.h"
#include "infer/glb.h"
#include "infer/infer_config.h"
#include "models/checkpoint.h"
#include "models/load.h"
#include "rl/rl_config.h"
#include "scene/navmesh.h"
#include "scene/scene_config.h"
#include "scene/scene_mesh.h"
#include "train/train_config.h"

namespace gm::fuzz {

namespace {

// One scratch folder per process (fuzzers run in parallel with -jobs), removed at exit.
const std::string& scratch() {
  struct Dir {
    std::string path;
    Dir()
        : path((std::filesystem::temp_directory_path() /
                ("gamma_fuzz_" + std::to_string(static_cast<long>(getpid()))))
                   .string()) {
      std::filesystem::create_directories(path);
    }
    ~Dir() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static const Dir dir;
  return dir.path;
}

void bvh(const std::string& f) {
  const BvhClip c = readBvh(f);
  BvhPose pose;
  bvhRestPose(c, pose);
  if (c.frames > 0) bvhForward(c, c.frames - 1, pose);
}

void npy(const std::string& f) {
  readNpy(f);
}
void npz(const std::string& f) {
  readNpz(f);
}
// torch.save files (official GAMMA checkpoints): the reader, then every node described.
void torchsave(const std::string& f) {
  const PickleTree t = readTorchSave(f);
  for (size_t i = 0; i < t.size(); ++i) t.describe(static_cast<int>(i));
}
void amass(const std::string& f) {
  readAmass(f);
}

// A SMPL-X model file (the official npz schema): the loader checks every array it reads.
void smplx(const std::string& f) {
  const std::string dir = std::filesystem::path(f).parent_path().string() + "/smplx";
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(f, dir + "/" + bodyModelFileName(Gender::Neutral),
                             std::filesystem::copy_options::overwrite_existing);
  BodyModelConfig c;
  c.model_dir = dir;
  loadBodyModel(c, Gender::Neutral);
}

void markers(const std::string& f) {
  loadMarkerSet(f, 10475);
}

// Both groups are read, each on its own (a damaged one does not hide the other from the
// fuzzer); the first refusal is the answer.
void h5(const std::string& f) {
  std::exception_ptr refused;
  for (const char* group : {"primitives", "clips"}) {
    PrimitiveDatasetOptions o;
    o.group = group;
    try {
      PrimitiveDataset d(f, o);
      (void)d.size();
    } catch (const IoError&) {
      if (!refused) refused = std::current_exception();
    } catch (const CheckError&) {
      if (!refused) refused = std::current_exception();
    }
  }
  if (refused) std::rethrow_exception(refused);
}

void obj(const std::string& f) {
  for (bool y_up : {false, true}) validateScene(loadSceneObj(f, y_up));
}

void navmesh(const std::string& f) {
  const NavMesh n = NavMesh::load(f);
  const float a[3] = {0.5f, 0.5f, 0}, b[3] = {2.5f, 1.5f, 0};
  n.findPath(a, b);
}

void glb(const std::string& f) {
  readGlbSummary(f);
  poseGlbMesh(f, "body_000", 0.0);
}

// Our checkpoint format, then the network its kind names, built from its stored options.
void checkpoint(const std::string& f) {
  const CheckpointInfo info = readCheckpointInfo(f);
  if (info.kind == "predictor") loadMarkerPredictor(f, 67);
  if (info.kind == "regressor") loadBodyRegressor(f, 67);
  if (info.kind == "poseprior") loadPosePrior(f);
  if (info.kind == "policy") loadGammaPolicy(f, 67, 128);
}

// Every command's config loader; the input's first byte picks which, the rest is the YAML.
void config(const std::string& f) {
  std::ifstream in(f, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.empty()) return;
  // Configs of the AMASS recipe name their data by ${GAMMA_DATA}; any folder resolves it.
  setenv("GAMMA_DATA", scratch().c_str(), 0);
  const std::string yaml = f + ".yaml";
  std::ofstream(yaml, std::ios::binary) << bytes.substr(1);
  switch (static_cast<unsigned char>(bytes[0]) % 13) {
    case 0:
      loadGenerateConfig(yaml);
      break;
    case 1:
      loadPopulateConfig(yaml);
      break;
    case 2:
      loadEvaluateSceneConfig(yaml);
      break;
    case 3:
      loadEvaluateControlConfig(yaml);
      break;
    case 4:
      loadEvaluateRealismConfig(yaml);
      break;
    case 5:
      loadTrainPredictorConfig(yaml);
      break;
    case 6:
      loadTrainRegressorConfig(yaml);
      break;
    case 7:
      loadTrainPosePriorConfig(yaml);
      break;
    case 8:
      loadTrainPolicyConfig(yaml);
      break;
    case 9:
      loadDataSynthConfig(yaml);
      break;
    case 10:
      loadDataPrepareConfig(yaml);
      break;
    case 11:
      loadBodyDemoConfig(yaml);
      break;
    default:
      loadSkeletonMapConfig(yaml);
      break;
  }
}

}  // namespace

const std::vector<Target>& targets() {
  static const std::vector<Target> t = {
      {"bvh", ".bvh", bvh},
      {"npy", ".npy", npy},
      {"npz", ".npz", npz},
      {"amass", ".npz", amass},
      {"smplx", ".npz", smplx},
      {"markers", ".json", markers},
      {"h5", ".h5", h5},
      {"obj", ".obj", obj},
      {"navmesh", ".bin", navmesh},
      {"glb", ".glb", glb},
      {"checkpoint", ".pt", checkpoint},
      {"torchsave", ".ckp", torchsave},
      {"config", ".bin", config},
  };
  return t;
}

const Target* findTarget(const std::string& name) {
  for (const auto& t : targets())
    if (name == t.name) return &t;
  return nullptr;
}

Outcome runInput(const Target& t, const uint8_t* data, size_t size) {
  const std::string file = scratch() + "/input" + t.ext;
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  Outcome o;
  try {
    t.run(file);
  } catch (const IoError& e) {
    o = {Outcome::Refused, e.what()};
  } catch (const ConfigError& e) {
    o = {Outcome::Refused, e.what()};
  } catch (const CheckError& e) {
    o = {Outcome::Refused, e.what()};
  } catch (const std::exception& e) {
    o = {Outcome::Escaped, std::string(typeid(e).name()) + ": " + e.what()};
  } catch (...) {
    o = {Outcome::Escaped, "an exception of unknown type"};
  }
  return o;
}

}  // namespace gm::fuzz
