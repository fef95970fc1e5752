// Random furnished rooms (`gamma scene rooms`).
#include <gtest/gtest.h>

#include <filesystem>
#include <random>
#include <set>

#include "core/error.h"
#include "core/fs.h"
#include "scene/navmesh.h"
#include "scene/rooms.h"
#include "test_util.h"

namespace fs = std::filesystem;

namespace gm {
namespace {

bool inside(const RoomFurniture& f, float x, float y) {
  return x > f.min[0] && x < f.max[0] && y > f.min[1] && y < f.max[1];
}

// Rooms keep the DIMOS ranges, furniture lies inside the room without overlaps or blocking a
// door, and the navmesh joins any two floor points (the doors reach the free floor).
TEST(Rooms, RandomRoomsAreFurnishedWalkableAndInRange) {
  RoomsOptions o;
  o.count = 6;
  int pieces = 0;
  std::set<std::string> types;
  for (int i = 0; i < o.count; ++i) {
    SCOPED_TRACE(i);
    const RandomRoom r = makeRandomRoom(o, i);
    EXPECT_GE(r.width, 2.f);
    EXPECT_LE(r.width, 7.f);
    EXPECT_GE(r.depth, 2.f);
    EXPECT_LE(r.depth, 7.f);
    EXPECT_GE(r.doors.size(), 1u);
    EXPECT_LE(r.doors.size(), 2u);
    EXPECT_LE(static_cast<int>(r.furniture.size()), 16);
    EXPECT_EQ(r.reachable, 1.0);
    pieces += static_cast<int>(r.furniture.size());
    for (size_t a = 0; a < r.furniture.size(); ++a) {
      const auto& f = r.furniture[a];
      types.insert(f.type);
      for (int k = 0; k < 2; ++k) {
        EXPECT_GE(f.min[k], -1e-4f);
        EXPECT_LE(f.max[k], (k == 0 ? r.width : r.depth) + 1e-4f);
      }
      EXPECT_GT(f.max[2], 0.4f);
      for (size_t b = a + 1; b < r.furniture.size(); ++b) {
        const auto& g = r.furniture[b];
        const bool overlap = f.min[0] < g.max[0] && g.min[0] < f.max[0] && f.min[1] < g.max[1] &&
                             g.min[1] < f.max[1];
        EXPECT_FALSE(overlap) << f.type << " and " << g.type;
      }
    }
    // Nothing stands in a door or just inside it (the point 0.3 m in from its middle).
    for (const auto& d : r.doors) {
      const float m = 0.5f * (d.from + d.to);
      const float p[4][2] = {{m, 0.3f}, {r.width - 0.3f, m}, {m, r.depth - 0.3f}, {0.3f, m}};
      for (const auto& f : r.furniture) EXPECT_FALSE(inside(f, p[d.wall][0], p[d.wall][1]));
    }
    // Paths between random floor points: all exist (one connected floor).
    NavmeshConfig bake;
    bake.agent_radius = o.agent_radius;
    const NavMesh nav = NavMesh::bake(r.mesh, bake);
    std::mt19937_64 rng(i);
    int ok = 0, tried = 0;
    for (int k = 0; k < 20; ++k) {
      float a[3], b[3];
      if (!nav.randomPoint(rng, a, 0.1) || !nav.randomPoint(rng, b, 0.1)) continue;
      ++tried;
      ok += nav.findPath(a, b).status == PathStatus::Ok;
    }
    EXPECT_GE(tried, 18);
    EXPECT_EQ(ok, tried);
  }
  EXPECT_GT(pieces, 6 * 3);  // furnished, not empty
  EXPECT_GE(types.size(), 4u);
}

TEST(Rooms, WritesObjNavmeshAndJsonTheSameForTheSameSeed) {
  const std::string a = test::scratchDir("rooms_a"), b = test::scratchDir("rooms_b");
  RoomsOptions o;
  o.count = 2;
  o.seed = 7;
  const RoomsWritten w = writeRandomRooms(o, a);
  ASSERT_EQ(w.objs.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_NO_THROW(validateScene(loadSceneObj(w.objs[i])));
    NavmeshConfig bake;
    bake.agent_radius = 0.2;
    EXPECT_TRUE(NavMesh::load(w.navmeshes[i]).bakedFor(bake));
  }
  const std::string json = readTextFile(w.json);
  EXPECT_NE(json.find("\"furniture\""), std::string::npos);
  EXPECT_NE(json.find("\"seed\": 7"), std::string::npos);
  writeRandomRooms(o, b);
  EXPECT_EQ(readTextFile(a + "/room_001.obj"), readTextFile(b + "/room_001.obj"));
  o.seed = 8;
  writeRandomRooms(o, b);
  EXPECT_NE(readTextFile(a + "/room_001.obj"), readTextFile(b + "/room_001.obj"));
  // An empty room (no furniture) and the CLI's option errors.
  o.furniture_max = 0;
  EXPECT_TRUE(makeRandomRoom(o, 0).furniture.empty());
  o = RoomsOptions{};
  o.side_max = 1.9;
  try {
    checkRoomsOptions(o);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("side_max"), std::string::npos) << e.what();
  }
  std::string out;
  EXPECT_NE(
      test::runCommand(
          std::string(GAMMA_CLI_PATH) + " scene rooms --out " + b + " --agent-radius 2", &out),
      0);
  EXPECT_NE(out.find("agent_radius"), std::string::npos) << out;
}

}  // namespace
}  // namespace gm
