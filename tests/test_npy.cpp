#include <gtest/gtest.h>

#include <fstream>

#include "core/error.h"
#include "core/fs.h"
#include "core/npy.h"
#include "test_util.h"

namespace gm {
namespace {

const std::string kData = std::string(GAMMA_SOURCE_DIR) + "/tests/data/";

std::map<std::string, NpyArray> sampleArrays() {
  std::map<std::string, NpyArray> m;
  m["f32"] = NpyArray::fromFloats({0.5f, -1.25f, 3.f, 4.f, 5.f, 6.f}, {2, 3});
  m["f64"] = NpyArray::fromDoubles({1e-300, 2.5}, {2});
  m["i32"] = NpyArray::fromInt32s({-7, 8}, {2, 1});
  m["i64"] = NpyArray::fromInt64s({int64_t(1) << 50}, {1});
  m["u8"] = NpyArray::fromUInt8s({0, 255}, {2});
  m["b"] = NpyArray::fromUInt8s({1, 0, 1}, {3}, true);
  m["gender"] = NpyArray::unicodeScalar("female");
  m["accent"] = NpyArray::unicodeScalar("ré");
  m["bytes"] = NpyArray::bytesScalar("male");
  m["fps"] = NpyArray::scalarDouble(59.94);
  m["empty"] = NpyArray::fromFloats({}, {0, 3});
  return m;
}

void expectSame(const NpyArray& a, const NpyArray& b) {
  EXPECT_EQ(a.dtype, b.dtype);
  EXPECT_EQ(a.shape, b.shape);
  EXPECT_EQ(a.itemsize, b.itemsize);
  EXPECT_EQ(a.data, b.data);
}

TEST(Npy, RoundTripEveryDtypeStoredAndCompressed) {
  const auto arrays = sampleArrays();
  for (bool compress : {false, true}) {
    const std::string path = test::scratchDir("npy_rt") + "/a.npz";
    writeNpz(path, arrays, compress);
    NpzReader r(path);
    EXPECT_EQ(r.keys().size(), arrays.size());
    for (const auto& [k, v] : arrays) expectSame(r.get(k), v);
  }
  EXPECT_EQ(arrays.at("accent").scalarString(), "ré");
  EXPECT_EQ(arrays.at("bytes").scalarString(), "male");
  EXPECT_DOUBLE_EQ(arrays.at("fps").scalar(), 59.94);
}

TEST(Npy, SingleNpyRoundTrip) {
  const std::string path = test::scratchDir("npy_single") + "/x.npy";
  auto a = NpyArray::fromDoubles({1, 2, 3, 4, 5, 6}, {3, 2});
  writeNpy(path, a);
  expectSame(readNpy(path), a);
}

TEST(Npy, ReadsNumpyWrittenFiles) {
  for (const char* file : {"numpy_compressed.npz", "numpy_stored.npz"}) {
    SCOPED_TRACE(file);
    NpzContents c = readNpz(kData + file);
    auto f32 = c.arrays.at("f32").toFloats();
    ASSERT_EQ(c.arrays.at("f32").shape, (std::vector<int64_t>{3, 4}));
    for (int i = 0; i < 12; ++i) EXPECT_FLOAT_EQ(f32[i], i / 4.0f);
    // Fortran order comes back in C order: element [i][j][k] = i*12 + j*4 + k.
    auto f = c.arrays.at("f64_fortran").toDoubles();
    for (int i = 0; i < 24; ++i) EXPECT_DOUBLE_EQ(f[i], i);
    EXPECT_EQ(c.arrays.at("i32").toInt64s(), (std::vector<int64_t>{-3, 0, 7}));
    EXPECT_EQ(c.arrays.at("i64").toInt64s(), (std::vector<int64_t>{int64_t(1) << 40, -5}));
    EXPECT_EQ(c.arrays.at("u8").toInt64s(), (std::vector<int64_t>{0, 128, 255}));
    EXPECT_EQ(c.arrays.at("b").dtype, DType::Bool);
    EXPECT_EQ(c.arrays.at("b").toInt64s(), (std::vector<int64_t>{1, 0, 1}));
    EXPECT_EQ(c.arrays.at("gender").ndim(), 0);
    EXPECT_EQ(c.arrays.at("gender").scalarString(), "female");
    EXPECT_DOUBLE_EQ(c.arrays.at("mocap_framerate").scalar(), 120.0);
    EXPECT_EQ(c.arrays.at("names").stringAt(1), "jaw");
    EXPECT_EQ(c.arrays.at("names").stringAt(2), "é");
    EXPECT_EQ(c.arrays.at("raw").stringAt(0), "ab");
    EXPECT_EQ(c.arrays.at("big_endian").toDoubles(), (std::vector<double>{1.5, -2.25}));
  }
  auto single = readNpy(kData + "numpy_fortran.npy").toDoubles();
  EXPECT_DOUBLE_EQ(single[23], 23.0);
}

TEST(Npy, ObjectArraysAreReportedByKeyAndSkippable) {
  NpzContents c = readNpz(kData + "numpy_compressed.npz");
  ASSERT_EQ(c.skipped.count("obj"), 1u);
  EXPECT_NE(c.skipped.at("obj").find("'obj'"), std::string::npos);
  EXPECT_NE(c.skipped.at("obj").find("object"), std::string::npos);
  NpzReader r(kData + "numpy_compressed.npz");
  try {
    r.get("obj");
    FAIL() << "object array should not be readable";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("numpy_compressed.npz: key 'obj'"), std::string::npos);
  }
}

TEST(Npy, BadInputsGiveClearErrors) {
  EXPECT_THROW(NpzReader("/nonexistent/x.npz"), IoError);
  const std::string dir = test::scratchDir("npy_bad");
  { std::ofstream(dir + "/junk.npy") << "not numpy at all"; }
  try {
    readNpy(dir + "/junk.npy");
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("junk.npy"), std::string::npos);
  }
  // Truncated data.
  auto bytes = serializeNpy(NpyArray::fromDoubles({1, 2, 3}, {3}));
  bytes.resize(bytes.size() - 8);
  EXPECT_THROW(parseNpy(bytes, "truncated"), IoError);
  // Header fields that are not integers, and shapes the data cannot hold (found by
  // fuzzing: std::stoul escaped; a huge shape must not overflow or allocate).
  auto header = [](const std::string& h) {
    std::string text = "\x93NUMPY\x01";
    text += '\0';
    std::string dict = h;
    while ((10 + dict.size() + 1) % 16) dict += ' ';
    dict += '\n';
    text += static_cast<char>(dict.size() & 0xff);
    text += static_cast<char>(dict.size() >> 8);
    text += dict + std::string(8, '\0');
    return std::vector<uint8_t>(text.begin(), text.end());
  };
  auto refusedWith = [&](const std::string& h, const std::string& why) {
    try {
      parseNpy(header(h), "h.npy");
      ADD_FAILURE() << "accepted " << h;
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  };
  EXPECT_EQ(parseNpy(header("{'descr': '<f8', 'fortran_order': False, 'shape': (1,), }"), "ok")
                .toDoubles()
                .size(),
            1u);
  refusedWith("{'descr': '<fx', 'fortran_order': False, 'shape': (1,), }", "dtype size");
  refusedWith("{'descr': '<f8', 'fortran_order': False, 'shape': (1, y), }", "dimension");
  refusedWith("{'descr': '<f8', 'fortran_order': False, 'shape': (1099511627776, 1099511627776), }",
              "data truncated");
  refusedWith("{'descr': '|S0', 'fortran_order': False, 'shape': (1000000000,), }", "0 bytes");
  // A zip member whose stated size its compressed bytes cannot hold is refused before
  // anything is allocated.
  writeNpz(dir + "/big.npz", {{"a", NpyArray::fromDoubles({1, 2, 3}, {3})}}, false);
  std::string zip = readTextFile(dir + "/big.npz");
  const size_t cd = zip.find("PK\x01\x02");
  ASSERT_NE(cd, std::string::npos);
  for (int k = 0; k < 4; ++k) zip[cd + 24 + k] = k == 3 ? '\x7f' : '\xff';  // uncompressed size
  std::ofstream(dir + "/big.npz", std::ios::binary) << zip;
  try {
    NpzReader(dir + "/big.npz").get("a");
    ADD_FAILURE() << "a member claiming 2 GB was read";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("claims"), std::string::npos) << e.what();
  }
  NpzReader r(kData + "numpy_stored.npz");
  try {
    r.get("nope");
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("'nope' is missing"), std::string::npos);
  }
}

TEST(Npy, OurFilesLoadInNumpy) {
  const std::string py = test::numpyPython();
  if (py.empty()) GTEST_SKIP() << "python3-numpy not installed";
  for (bool compress : {false, true}) {
    const std::string path = test::scratchDir("npy_numpy") + "/ours.npz";
    writeNpz(path, sampleArrays(), compress);
    const std::string script =
        "import numpy as np; d = np.load('" + path +
        "'); "
        "assert d['f32'].dtype == np.float32 and d['f32'].shape == (2, 3) and d['f32'][0, 1] == "
        "-1.25; "
        "assert d['i64'][0] == 2**50 and d['i32'].shape == (2, 1) and d['u8'][1] == 255; "
        "assert d['b'].dtype == bool and list(d['b']) == [True, False, True]; "
        "assert d['gender'].shape == () and str(d['gender']) == 'female'; "
        "assert str(d['accent']) == 'r\\u00e9' and d['bytes'].item() == b'male'; "
        "assert float(d['fps']) == 59.94 and d['empty'].shape == (0, 3)";
    std::string out;
    EXPECT_EQ(test::runCommand(py + " -c \"" + script + "\"", &out), 0) << out;
  }
}

}  // namespace
}  // namespace gm
