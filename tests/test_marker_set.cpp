#include <gtest/gtest.h>

#include <fstream>

#include "body/marker_set.h"
#include "core/error.h"
#include "test_util.h"

namespace gm {
namespace {

const std::string kOfficial = std::string(GAMMA_SOURCE_DIR) + "/configs/markers/ssm2_67_smplx.json";

TEST(MarkerSet, OfficialSsm2InFileOrder) {
  auto m = loadMarkerSet(kOfficial, 10475);
  ASSERT_EQ(m.size(), 67);
  // File order, not alphabetical: GAMMA takes the values in key order.
  EXPECT_EQ(m.names[0], "C7");
  EXPECT_EQ(m.vertex_ids[0], 3832);
  EXPECT_EQ(m.names[66], "RBHD");
  EXPECT_EQ(m.vertex_ids[66], 3066);
  // The six foot markers at the list positions DIMOS uses.
  EXPECT_EQ(m.footIndices(), (std::vector<int64_t>{47, 60, 55, 16, 30, 25}));
  EXPECT_EQ(m.vertex_ids[m.indexOf("LHEE")], 8846);
  EXPECT_EQ(m.indexOf("NOPE"), -1);
}

TEST(MarkerSet, SaveLoadRoundTripKeepsOrder) {
  MarkerSet m;
  m.names = {"Z", "A", "M"};
  m.vertex_ids = {5, 1, 3};
  const std::string path = test::scratchDir("markers_rt") + "/m.json";
  saveMarkerSet(path, m);
  auto r = loadMarkerSet(path);
  EXPECT_EQ(r.names, m.names);
  EXPECT_EQ(r.vertex_ids, m.vertex_ids);
  EXPECT_THROW(r.footIndices(), CheckError);
}

TEST(MarkerSet, BadFilesNameTheProblem) {
  const std::string dir = test::scratchDir("markers_bad");
  auto expectError = [&](const std::string& text, const std::string& needle, int64_t maxv = 0) {
    std::ofstream(dir + "/m.json") << text;
    try {
      loadMarkerSet(dir + "/m.json", maxv);
      FAIL() << text;
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("m.json"), std::string::npos) << e.what();
    }
  };
  expectError("{not json", "invalid JSON");
  expectError("{\"sets\": []}", "markersets");
  expectError("{\"markersets\": [{\"other\": 1}]}", "indices");
  expectError("{\"markersets\": [{\"indices\": {\"A\": \"x\"}}]}", "marker 'A'");
  expectError("{\"markersets\": [{\"indices\": {\"A\": 1, \"B\": 1}}]}", "used twice");
  expectError("{\"markersets\": [{\"indices\": {\"A\": 20}}]}", "outside [0, 10)", 10);
  expectError("{\"markersets\": [{\"indices\": {}}]}", "empty");
  EXPECT_THROW(loadMarkerSet(dir + "/missing.json"), IoError);
}

}  // namespace
}  // namespace gm
