// Random furnished rooms (`gamma scene rooms`).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <set>

#include "core/error.h"
#include "core/fs.h"
#include "scene/evaluate_single.h"
#include "scene/navmesh.h"
#include "scene/populate_detail.h"
#include "scene/rooms.h"
#include "scene/scene_config.h"
#include "scene/scene_mesh.h"
#include "test_models.h"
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

// Clearance of a floor point [m]: its distance to the nearest wall (door gaps counted as
// wall: stricter) or piece, from the room's own rectangles.
float clearance(const RandomRoom& r, float x, float y) {
  float c = std::min({x, y, r.width - x, r.depth - y});
  for (const auto& f : r.furniture) {
    const float dx = std::max({f.min[0] - x, 0.f, x - f.max[0]});
    const float dy = std::max({f.min[1] - y, 0.f, y - f.max[1]});
    c = std::min(c, std::hypot(dx, dy));
  }
  return c;
}

// The farthest a floor point (random points of the 0.2 m navmesh) lies from a place with
// `width` / 2 of clearance (searched on a 2 cm lattice around it, up to 1 m): independent of
// the generator's grid.
float farthestFromWideBody(const RandomRoom& r, double width, uint64_t seed) {
  NavmeshConfig fine;
  fine.agent_radius = 0.2;
  const NavMesh a = NavMesh::bake(r.mesh, fine);
  const float half = static_cast<float>(0.5 * width), step = 0.02f;
  std::mt19937_64 rng(seed);
  float worst = 0;
  for (int k = 0; k < 300; ++k) {
    float p[3];
    if (!a.randomPoint(rng, p, 0.1)) continue;
    float best = 1.f;
    for (float dy = -1.f; dy <= 1.f; dy += step)
      for (float dx = -1.f; dx <= 1.f; dx += step) {
        const float d = std::hypot(dx, dy);
        if (d < best && clearance(r, p[0] + dx, p[1] + dy) >= half - 0.01f) best = d;
      }
    worst = std::max(worst, best);
  }
  return worst;
}

// With a passage width, no piece leaves a passage or niche narrower than it: every floor
// point lies within half the width (plus the floor's 5 cm and Recast's cells) of where a body
// that wide stands. The same rooms without it have floor that such a body cannot come near.
TEST(Rooms, PassageWidthLeavesNoNarrowerPassage) {
  RoomsOptions o;
  o.count = 5;
  o.furniture_max = 16;
  float worst_off = 0;
  int pieces = 0;
  for (int i = 0; i < o.count; ++i) {
    SCOPED_TRACE(i);
    o.passage_width = 0;
    worst_off = std::max(worst_off, farthestFromWideBody(makeRandomRoom(o, i), 0.8, i));
    o.passage_width = 0.8;
    const RandomRoom r = makeRandomRoom(o, i);
    pieces += static_cast<int>(r.furniture.size());
    EXPECT_EQ(r.reachable, 1.0);
    const float off = farthestFromWideBody(r, 0.8, i);
    EXPECT_LE(off, 0.4f + 0.05f + 0.02f);  // + the generator's and this lattice's cells
  }
  EXPECT_GT(worst_off, 0.6f);  // the check above can fail
  EXPECT_GT(pieces, 5 * 3);    // still furnished
  o.passage_width = 0.45;      // not wider than the floor's own 2 x (0.2 + 0.05)
  EXPECT_THROW(checkRoomsOptions(o), ConfigError);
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

namespace gm {
namespace {

std::string singleYaml(const std::string& scenes, const std::string& extra = "",
                       const std::string& scene_extra = "") {
  return test::tinyModelsYaml() + "protocol: single\nscenes: " + scenes +
         "\npairs_per_scene: 3\nscene: {bake: {agent_radius: 0.2}" + scene_extra +
         "}\nmin_path: 1\nmax_seconds: 1\n"
         "goal_thresh: 0.2\nsearch: {children: 2}\nwrite: {npz: false, details: false, glb: "
         "false}\noutput_dir: out\nvariants:\n  - {name: plain, search: {children: 1}, avoid: "
         "{enabled: false}}\n  - {name: searched}\n" +
         extra;
}

// `count` small rooms (3-4 m, at most 4 pieces) into `dir`.
void writeSmallRooms(int count, const std::string& dir) {
  RoomsOptions o;
  o.count = count;
  o.side_min = 3;
  o.side_max = 4;
  o.furniture_max = 4;
  writeRandomRooms(o, dir);
}

// DIMOS's protocol on two generated rooms: a row per variant and scene and one over all
// scenes, the JSON rows hold exactly the protocol's keys, shares are shares, and the room's
// own navmesh is used (the rooms folder is not written to).
TEST(SingleProtocol, RowsPerSceneAndInTotalWithTheProtocolsKeys) {
  const std::string d = test::scratchDir("single_protocol");
  writeSmallRooms(2, d + "/rooms");
  const auto nav_time = fs::last_write_time(d + "/rooms/room_000.nav.bin");
  std::ofstream(d + "/e.yaml") << singleYaml("[rooms]", "", ", measure_radius: 0.05");
  const EvaluateSceneConfig c = loadEvaluateSceneConfig(d + "/e.yaml");
  const std::vector<SingleRow> rows = runEvaluateSingle(c, true);
  ASSERT_EQ(rows.size(), 6u);  // 2 variants x (2 rooms + all)
  EXPECT_EQ(rows[0].scene, "room_000");
  EXPECT_EQ(rows[2].scene, "all");
  EXPECT_EQ(rows[3].variant, "searched");
  for (const auto& r : rows) {
    EXPECT_EQ(r.pairs, r.scene == "all" ? 6 : 3);
    EXPECT_EQ(r.skipped, 0);  // a room's floor is one region: every pair has a path
    for (double v : {r.success, r.feet_in_navmesh, r.marker_in_obstacle}) {
      EXPECT_GE(v, 0);
      EXPECT_LE(v, 1);
    }
    EXPECT_GT(r.contact, 0);
    EXPECT_GT(r.final_dist_m, 0);
    // DIMOS's nearest joint: the pelvis is one of them.
    EXPECT_GE(r.final_dist_joints_m, 0);
    EXPECT_LE(r.final_dist_joints_m, r.final_dist_m + 1e-6);
    // The feet are judged on the tight navmesh, which holds the paths' 0.2 m one.
    EXPECT_GE(r.feet_in_navmesh, r.feet_in_path_navmesh - 1e-9);
  }
  EXPECT_EQ(fs::last_write_time(d + "/rooms/room_000.nav.bin"), nav_time);
  EXPECT_FALSE(fs::exists(d + "/out/navmesh/room_000.nav.bin"));
  EXPECT_TRUE(fs::exists(d + "/out/plain/room_001/topdown.png"));
  const auto j = nlohmann::json::parse(readTextFile(d + "/out/table.json"));
  ASSERT_EQ(j.size(), 6u);
  std::set<std::string> keys;
  for (const auto& [k, v] : j[0].items()) keys.insert(k);
  EXPECT_EQ(keys, (std::set<std::string>{"variant", "scene", "success", "time_s", "final_dist_m",
                                         "contact", "feet_in_navmesh", "marker_in_obstacle",
                                         "walked_over_path"}));
  const std::string md = readTextFile(d + "/out/table.md");
  EXPECT_NE(md.find("| plain | all | 6 (0) |"), std::string::npos);
  EXPECT_NE(md.find("baked for a 0.05 m agent"), std::string::npos) << md;
}

// scene.measure_radius bakes DIMOS's tight navmesh for the feet measures: it holds the
// scene's (0.2 m) navmesh and reaches closer to the walls and furniture (by about the
// radii's difference); 0 or the scene's own radius bakes none.
TEST(SingleProtocol, MeasureRadiusBakesTheTightNavmesh) {
  const std::string d = test::scratchDir("measure_radius");
  writeSmallRooms(1, d + "/rooms");
  PopulateConfig c;
  c.scene.mesh = d + "/rooms/room_000.obj";
  c.scene.bake.agent_radius = 0.2;
  const SceneMesh mesh = loadSceneObj(c.scene.mesh, false);
  EXPECT_EQ(populate_detail::measureNavmesh(c, mesh), nullptr);
  c.scene.measure_radius = 0.2;
  EXPECT_EQ(populate_detail::measureNavmesh(c, mesh), nullptr);
  c.scene.measure_radius = 0.05;
  const auto tight = populate_detail::measureNavmesh(c, mesh);
  ASSERT_NE(tight, nullptr);
  const NavMesh loose = NavMesh::bake(mesh, c.scene.bake);
  int on_loose = 0, on_tight = 0, loose_not_tight = 0;
  float h;
  for (float x = -0.5f; x <= 4.5f; x += 0.02f)
    for (float y = -0.5f; y <= 4.5f; y += 0.02f) {
      const bool l = loose.heightAt(x, y, &h, 1e-3f), t = tight->heightAt(x, y, &h, 1e-3f);
      on_loose += l, on_tight += t;
      // Recast's voxels move an edge by up to a cell (0.05 m).
      loose_not_tight += l && !tight->heightAt(x, y, &h, 0.05f);
    }
  EXPECT_GT(on_loose, 1000);
  EXPECT_EQ(loose_not_tight, 0);
  // The room's walls alone (perimeter >= 12 m) add >= 12 m x 0.1 m of floor (2.5 cm^2 points).
  EXPECT_GT(on_tight - on_loose, 12 * 0.1 / (0.02 * 0.02));
}

// A variant may run another policy; the others keep the one above.
TEST(SingleProtocol, VariantsOverrideThePolicy) {
  const std::string d = test::scratchDir("single_policy");
  std::ofstream(d + "/e.yaml") << test::tinyModelsYaml()
                               << "protocol: single\nscenes: [rooms]\npolicy: a.pt\noutput_dir: o\n"
                                  "variants:\n  - {name: base}\n  - {name: other, policy: b.pt}\n";
  const EvaluateSceneConfig c = loadEvaluateSceneConfig(d + "/e.yaml");
  ASSERT_EQ(c.variants.size(), 2u);
  EXPECT_EQ(c.variants[0].policy, d + "/a.pt");
  EXPECT_EQ(c.variants[1].policy, d + "/b.pt");
}

TEST(SingleProtocol, BadScenesAndSettingsAreClearErrors) {
  const std::string d = test::scratchDir("single_bad");
  fs::create_directories(d + "/empty");
  auto err = [&](const std::string& yaml) {
    std::ofstream(d + "/e.yaml") << yaml;
    try {
      runEvaluateSingle(loadEvaluateSceneConfig(d + "/e.yaml"), true);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(err(singleYaml("[nowhere.obj]")).find("nowhere.obj"), std::string::npos);
  EXPECT_NE(err(singleYaml("[empty]")).find("holds no .obj"), std::string::npos);
  EXPECT_NE(err(singleYaml("[]")).find("scenes"), std::string::npos);
  EXPECT_NE(err(singleYaml("[empty]", "crowd: {enabled: true}\n")).find("interact"),
            std::string::npos);
  EXPECT_NE(err(singleYaml("[empty]", "starts: [[1, 1], [1, 2], [1, 3]]\n")).find("starts"),
            std::string::npos);
}

}  // namespace
}  // namespace gm
