#include <ATen/ATen.h>
#include <H5Cpp.h>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "body/marker_set.h"
#include "core/canonical.h"
#include "core/error.h"
#include "core/fs.h"
#include "core/npy.h"
#include "data/data_config.h"
#include "data/dataset.h"
#include "data/h5.h"
#include "data/inspect.h"
#include "data/motion.h"
#include "data/prepare.h"
#include "data/procedural.h"
#include "infer/evaluate_realism.h"
#include "test_models.h"
#include "test_util.h"

namespace fs = std::filesystem;

namespace gm {
namespace {

struct Fixture {
  std::string root, input, out;
  std::vector<MotionSequence> seqs;  // the good sequences of subset Walk, in file order
  DataPrepareConfig config;
  PrepareReport report;
};

MotionSequence makeSeq(uint64_t seed, Gender g, double seconds) {
  BodyModel m = BodyModel::load(test::smallBodyDir() + "/" + bodyModelFileName(g));
  std::mt19937_64 rng(seed);
  LocomotionOptions o;
  o.duration = seconds;
  o.fps = 40;  // already at the target rate: prepare keeps frames as they are
  std::vector<float> betas(10, 0.f);
  betas[0] = 0.5f;
  return synthesizeLocomotion(m, g, betas, o, rng).seq;
}

const Fixture& fixture() {
  static Fixture f = [] {
    Fixture f;
    f.root = test::scratchDir("prepare");
    f.input = f.root + "/amass";
    f.out = f.root + "/prepared";
    ensureDirectory(f.input + "/Walk");
    ensureDirectory(f.input + "/Held");
    f.seqs = {makeSeq(1, Gender::Male, 5.85), makeSeq(2, Gender::Female, 3.0)};
    writeAmassSmplx(f.input + "/Walk/a.npz", f.seqs[0]);
    writeAmassSmplx(f.input + "/Walk/b.npz", f.seqs[1]);
    writeAmassSmplx(f.input + "/Held/c.npz", makeSeq(3, Gender::Male, 2.5));
    // Bad inputs, each to be reported while the rest of the run continues.
    MotionSequence tiny = makeSeq(4, Gender::Male, 2.0);
    tiny.frames = 3;
    tiny.transl.resize(9);
    tiny.root_orient.resize(9);
    tiny.pose_body.resize(3 * 63);
    writeAmassSmplx(f.input + "/Walk/three_frames.npz", tiny);
    auto arrays = readNpz(f.input + "/Walk/a.npz").arrays;
    auto missing = arrays;
    missing.erase("trans");
    writeNpz(f.input + "/Walk/missing_trans.npz", missing);
    auto nan = arrays;
    auto p = nan["poses"].toDoubles();
    p[10] = std::nan("");
    nan["poses"] = NpyArray::fromDoubles(p, nan["poses"].shape);
    nan.erase("pose_body");
    writeNpz(f.input + "/Walk/nan.npz", nan);
    auto wide = arrays;
    wide["poses"] = NpyArray::fromDoubles(std::vector<double>(wide["poses"].shape[0] * 70),
                                          {wide["poses"].shape[0], 70});
    writeNpz(f.input + "/Walk/wide.npz", wide);
    std::string bytes = readTextFile(f.input + "/Walk/a.npz");
    writeFileAtomic(f.input + "/Walk/truncated.npz", bytes.substr(0, bytes.size() / 3));
    std::map<std::string, NpyArray> shape;
    shape["betas"] = NpyArray::fromDoubles(std::vector<double>(16), {16});
    writeNpz(f.input + "/Walk/shape.npz", shape);

    const std::string yaml = f.root + "/prepare.yaml";
    std::ofstream(yaml) << "body:\n  model_dir: " << test::smallBodyDir()
                        << "\ninput_dir: amass\noutput_dir: prepared\n"
                           "splits:\n  train: [Walk]\n  test: [Held]\nworkers: 2\n";
    f.config = loadDataPrepareConfig(yaml);
    f.report = runDataPrepare(f.config);
    return f;
  }();
  return f;
}

TEST(Prepare, ReportsBadFilesAndKeepsGoing) {
  const auto& f = fixture();
  ASSERT_EQ(f.report.splits.size(), 2u);
  const SplitReport& tr = f.report.splits[0];
  EXPECT_EQ(tr.split, "train");
  EXPECT_EQ(tr.sequences, 2);
  std::map<std::string, std::string> reasons;
  for (const auto& s : tr.skipped) reasons[fs::path(s.file).filename().string()] = s.reason;
  EXPECT_EQ(reasons.size(), 5u);  // shape.npz is skipped silently
  EXPECT_NE(reasons["three_frames.npz"].find("too short"), std::string::npos);
  EXPECT_NE(reasons["missing_trans.npz"].find("'trans'"), std::string::npos);
  EXPECT_NE(reasons["nan.npz"].find("NaN"), std::string::npos);
  EXPECT_NE(reasons["wide.npz"].find("width"), std::string::npos);
  EXPECT_NE(reasons["truncated.npz"].find("truncated.npz"), std::string::npos);
  auto j = nlohmann::json::parse(readTextFile(f.report.report_json));
  EXPECT_EQ(j["train"]["skipped"].size(), 5u);
  EXPECT_TRUE(fs::exists(f.report.config_yaml));
}

TEST(Prepare, WindowCountsAndBoundaries) {
  const auto& f = fixture();
  H5Reader r(f.out + "/train.h5");
  // 5.85 s at 40 fps = 235 frames -> 23 primitives, 2 clips; 3 s = 121 frames -> 12, 1.
  EXPECT_EQ(f.seqs[0].frames, 235);
  EXPECT_EQ(r.shape("/primitives/markers"), (std::vector<int64_t>{35, 10, 67, 3}));
  EXPECT_EQ(r.shape("/clips/markers"), (std::vector<int64_t>{3, 100, 67, 3}));
  auto start = r.readInt("/primitives/frame_start");
  auto src = r.readInt("/primitives/source");
  for (int i = 0; i < 23; ++i) {
    EXPECT_EQ(start[i], 10 * i);
    EXPECT_EQ(src[i], src[0]);
  }
  EXPECT_EQ(start[23], 0);  // next sequence
  EXPECT_NE(src[23], src[0]);
  // The loader hands the same origins per row, also through a gender filter.
  const auto o = PrimitiveDataset(f.out + "/train.h5").origins();
  ASSERT_EQ(o.size(), 35u);
  for (int i = 0; i < 35; ++i) {
    EXPECT_EQ(o[i].source, src[i]);
    EXPECT_EQ(o[i].frame_start, start[i]);
  }
  PrimitiveDatasetOptions fem;
  fem.gender = 1;
  PrimitiveDataset female(f.out + "/train.h5", fem);
  const auto g = r.readInt("/primitives/gender");
  const auto of = female.origins();
  ASSERT_EQ(of.size(), static_cast<size_t>(female.size()));
  for (int i = 0, k = 0; i < 35; ++i) {
    if (g[i] != 1) continue;
    EXPECT_EQ(of[k].source, src[i]);
    EXPECT_EQ(of[k++].frame_start, start[i]);
  }
  auto files = r.readStrings("/sources/file");
  EXPECT_EQ(files[src[0]], "Walk/a.npz");
  EXPECT_DOUBLE_EQ(r.attrDouble("/", "fps"), 40.0);
  EXPECT_EQ(r.attrInts("/", "marker_vertex_ids").size(), 67u);
  EXPECT_NE(r.attrString("/", "config").find("input_dir"), std::string::npos);
  H5Reader t(f.out + "/test.h5");
  EXPECT_EQ(t.shape("/primitives/markers")[0], 10);  // 2.5 s = 101 frames
  EXPECT_EQ(t.readStrings("/sources/subset")[0], "Held");
}

// The real row's run persistence pairs a window only with the next one of its own clip:
// counted here again from the file's own translations, sources and first frames.
TEST(Prepare, RealismPairsRealWindowsOnlyWithinTheirClip) {
  const auto& f = fixture();
  H5Reader h(f.out + "/train.h5");
  const auto p = h.readFloat("/primitives/params");
  const auto src = h.readInt("/primitives/source");
  const auto start = h.readInt("/primitives/frame_start");
  const size_t n = src.size();
  std::vector<double> speed(n);
  for (size_t i = 0; i < n; ++i) {
    const float* a = &p[i * 10 * 93];
    const float* b = a + 9 * 93;
    speed[i] = std::hypot(b[0] - a[0], b[1] - a[1]) * 40.0 / 9.0;
  }
  std::vector<double> sorted = speed;
  std::sort(sorted.begin(), sorted.end());
  EvaluateRealismConfig c;
  c.body = test::smallBody();
  c.markers = c.body.model_dir + "/markers_ssm2_67.json";
  c.models = test::tinyModels();
  c.real_data = f.out + "/train.h5";
  c.real_primitives = static_cast<int>(n);
  c.run_speed = sorted[n / 2];  // half the windows "run"
  c.output_dir = test::scratchDir("prepare_realism_runs");
  int64_t fast = 0, kept = 0;
  for (size_t i = 0; i + 1 < n; ++i) {
    if (speed[i] < c.run_speed || src[i + 1] != src[i] || start[i + 1] != start[i] + 10) continue;
    ++fast;
    kept += speed[i + 1] >= c.run_speed;
  }
  ASSERT_GT(fast, 0);
  ASSERT_GT(fast, kept);  // the test can tell a pair from a non-pair
  const RealismResult r = runEvaluateRealism(c, true);
  ASSERT_EQ(r.rows.size(), 1u);
  EXPECT_EQ(r.rows[0].runs.fast, fast);
  EXPECT_EQ(r.rows[0].runs.kept, kept);
  EXPECT_NE(readTextFile(r.csv).find("run_persistence"), std::string::npos);
}

TEST(Prepare, CanonicalToWorldRestoresTheMarkers) {
  const auto& f = fixture();
  PrimitiveDataset ds(f.out + "/train.h5");
  auto b = ds.get({0, 7, 22});
  // World markers straight from the body model at the same frames.
  const MotionSequence& s = f.seqs[0];
  BodyModel m = BodyModel::load(test::smallBodyDir() + "/SMPLX_MALE.npz");
  auto ms = loadMarkerSet(test::smallBodyDir() + "/markers_ssm2_67.json");
  auto params = at::zeros({s.frames, 93});
  params.narrow(1, 0, 3).copy_(at::tensor(s.transl).reshape({-1, 3}));
  params.narrow(1, 3, 3).copy_(at::tensor(s.root_orient).reshape({-1, 3}));
  params.narrow(1, 6, 63).copy_(at::tensor(s.pose_body).reshape({-1, 63}));
  auto cache = m.prepare({at::tensor(s.betas).reshape({1, -1}), {}}, ms.vertex_ids);
  auto world = m.forwardSelected(cache, BodyPose::fromParams93(params)).vertices;
  RigidTransform tf{b.transf_rotmat, b.transf_transl.unsqueeze(1)};
  auto restored = tf.toWorld(b.markers.reshape({3, -1, 3})).reshape({3, 10, 67, 3});
  int k = 0;
  for (int w : {0, 7, 22}) {
    auto expect = world.narrow(0, 10 * w, 10);
    EXPECT_LT((restored[k++] - expect).abs().max().item<double>(), 1e-5) << "window " << w;
  }
  // In the canonical frame the first pelvis is at the origin, hips along x.
  auto j0 = b.joints.select(1, 0);  // [3,22,3]
  EXPECT_LT(j0.select(1, 0).abs().max().item<double>(), 1e-5);
  EXPECT_LT((j0.select(1, 2) - j0.select(1, 1)).select(1, 1).abs().max().item<double>(), 1e-5);
  // The re-expressed parameters reproduce the canonical markers.
  auto local = m.forwardSelected(cache, BodyPose::fromParams93(b.params.reshape({-1, 93})));
  EXPECT_LT((local.vertices.reshape({3, 10, 67, 3}) - b.markers).abs().max().item<double>(), 1e-4);
}

TEST(Prepare, SameResultWithAnyWorkerCount) {
  const auto& f = fixture();
  DataPrepareConfig c = f.config;
  c.workers = 1;
  c.output_dir = f.root + "/prepared_1worker";
  runDataPrepare(c);
  H5Reader a(f.out + "/train.h5"), b(c.output_dir + "/train.h5");
  EXPECT_EQ(a.readFloat("/primitives/markers"), b.readFloat("/primitives/markers"));
  EXPECT_EQ(a.readFloat("/clips/params"), b.readFloat("/clips/params"));
}

TEST(Prepare, LoadersGiveSeedFuturePairsAndGenderBatches) {
  const auto& f = fixture();
  PrimitiveDataset all(f.out + "/train.h5");
  EXPECT_EQ(all.size(), 35);
  EXPECT_TRUE(all.inMemory());
  auto b = all.get({1, 2, 3, 4});
  EXPECT_EQ(b.seed(1).sizes(), (std::vector<int64_t>{4, 1, 201}));
  EXPECT_EQ(b.future(1).sizes(), (std::vector<int64_t>{4, 9, 201}));
  EXPECT_EQ(b.seed(2).sizes(), (std::vector<int64_t>{4, 2, 201}));
  EXPECT_EQ(b.future(2).sizes(), (std::vector<int64_t>{4, 8, 201}));
  EXPECT_TRUE(at::equal(b.future(2)[0][0], b.markers[0][2].reshape({201})));
  PrimitiveDatasetOptions fem;
  fem.gender = 1;
  PrimitiveDataset female(f.out + "/train.h5", fem);
  EXPECT_EQ(female.size(), 12);
  EXPECT_TRUE((female.get({0, 11}).gender == 1).all().item<bool>());
  // Chunked reads (memory limit 0) give the same batches.
  PrimitiveDatasetOptions chunked;
  chunked.memory_limit_mb = 0;
  PrimitiveDataset disk(f.out + "/train.h5", chunked);
  EXPECT_FALSE(disk.inMemory());
  auto c = disk.get({1, 2, 3, 4});
  EXPECT_TRUE(at::equal(c.markers, b.markers));
  EXPECT_TRUE(at::equal(c.params, b.params));
  PrimitiveDatasetOptions clips;
  clips.group = "clips";
  EXPECT_EQ(PrimitiveDataset(f.out + "/train.h5", clips).frames(), 100);
  // Seeded shuffling is reproducible and covers every item once.
  BatchSampler s1(35, 8, 5), s2(35, 8, 5);
  auto e1 = s1.epoch(), e2 = s2.epoch();
  EXPECT_EQ(e1, e2);
  EXPECT_EQ(e1.size(), 4u);   // 35 / 8, last partial batch dropped
  EXPECT_NE(s1.epoch(), e1);  // a new order next epoch
}

TEST(Prepare, InspectAndH5pyCanReadTheFile) {
  const auto& f = fixture();
  const std::string text = inspectDataset(f.out + "/train.h5");
  EXPECT_NE(text.find("primitives: 35 windows"), std::string::npos) << text;
  EXPECT_NE(text.find("male 23, female 12"), std::string::npos) << text;
  std::string out;
  if (test::runCommand("/usr/bin/python3 -c 'import h5py'") != 0)
    GTEST_SKIP() << "python3-h5py not installed";
  EXPECT_EQ(
      test::runCommand("/usr/bin/python3 -c \"import h5py; f=h5py.File('" + f.out +
                           "/train.h5','r'); assert f['primitives/markers'].shape==(35,10,67,3); "
                           "assert f.attrs['fps']==40; "
                           "assert f['sources/file'][0].decode()=='Walk/a.npz'\"",
                       &out),
      0)
      << out;
}

TEST(Prepare, ConfigRejectsOverlappingSplits) {
  const std::string dir = test::scratchDir("prepare_cfg");
  std::ofstream(dir + "/p.yaml") << "body:\n  model_dir: m\ninput_dir: a\noutput_dir: o\n"
                                    "splits:\n  train: [CMU, ACCAD]\n  test: [ACCAD]\n";
  try {
    loadDataPrepareConfig(dir + "/p.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("ACCAD"), std::string::npos) << e.what();
  }
}

// Same contents, same bytes: no modification times in the file (HDF5 records them in
// seconds by default, so the second file is written more than a second later).
TEST(H5, SameContentsGiveSameBytes) {
  const std::string dir = test::scratchDir("h5_bytes");
  auto write = [&](const std::string& path) {
    H5Writer w(path);
    w.createGroup("/g");
    w.createFloat("/g/a", {2});
    const float a[4] = {1, 2, 3, 4};
    w.append("/g/a", a, 2);
    w.writeStrings("/names", {"a", "b"});
    w.attr("/g", "x", 2.5);
    w.commit();
  };
  write(dir + "/a.h5");
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  write(dir + "/b.h5");
  EXPECT_EQ(readTextFile(dir + "/a.h5"), readTextFile(dir + "/b.h5"));
}

TEST(H5, RoundTripOfDatasetsStringsAndAttributes) {
  const std::string path = test::scratchDir("h5_rt") + "/x.h5";
  {
    H5Writer w(path);
    w.createGroup("/g");
    w.createFloat("/g/a", {2, 3});
    std::vector<float> a(2 * 2 * 3);
    for (size_t i = 0; i < a.size(); ++i) a[i] = 0.5f * i;
    w.append("/g/a", a.data(), 2);
    w.append("/g/a", a.data(), 1);
    w.createInt("/g/i", {});
    std::vector<int32_t> iv = {4, -5};
    w.append("/g/i", iv.data(), 2);
    w.writeStrings("/names", {"é", "b"});
    w.attr("/", "note", std::string("hello"));
    w.attr("/g", "x", 2.5);
    w.attr("/", "ids", std::vector<int64_t>{1, 2, 3});
    w.commit();
  }
  H5Reader r(path);
  EXPECT_EQ(r.shape("/g/a"), (std::vector<int64_t>{3, 2, 3}));
  auto a = r.readFloat("/g/a", 1, 2);
  EXPECT_FLOAT_EQ(a[0], 3.0f);  // row 1 starts at element 6
  EXPECT_FLOAT_EQ(a[6], 0.0f);  // row 2 = first row again
  EXPECT_EQ(r.readInt("/g/i"), (std::vector<int32_t>{4, -5}));
  EXPECT_EQ(r.readStrings("/names"), (std::vector<std::string>{"é", "b"}));
  EXPECT_EQ(r.attrString("/", "note"), "hello");
  EXPECT_DOUBLE_EQ(r.attrDouble("/g", "x"), 2.5);
  EXPECT_EQ(r.attrInts("/", "ids"), (std::vector<int64_t>{1, 2, 3}));
  EXPECT_THROW(r.readFloat("/g/a", 2, 5), IoError);
  EXPECT_THROW(H5Reader("/nonexistent.h5"), IoError);
  // A writer that is not committed leaves nothing behind.
  { H5Writer w(path + ".2"); }
  EXPECT_FALSE(fs::exists(path + ".2"));
  // Attributes that are missing or not a list of integers are IoErrors naming the key
  // (HDF5 writes one size per dimension, so a 2-D one must not reach that call).
  EXPECT_THROW(r.attrInts("/", "nope"), IoError);
  {
    H5::H5File f(path + ".3", H5F_ACC_TRUNC);
    const hsize_t dims[2] = {2, 2};
    const int64_t v[4] = {1, 2, 3, 4};
    f.openGroup("/")
        .createAttribute("grid", H5::PredType::NATIVE_INT64, H5::DataSpace(2, dims))
        .write(H5::PredType::NATIVE_INT64, v);
  }
  try {
    H5Reader(path + ".3").attrInts("/", "grid");
    ADD_FAILURE() << "a 2-D attribute was read as a list";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("'grid'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace gm
