// Scenes and navmeshes: OBJ loading and validation, Recast baking, Detour paths (around
// obstacles, unreachable goals), save/load, and a small population run.
#include <ATen/ATen.h>
#include <DetourNavMesh.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "core/error.h"
#include "core/fs.h"
#include "infer/infer_config.h"
#include "scene/evaluate_scene.h"
#include "scene/navmesh.h"
#include "scene/populate.h"
#include "scene/populate_detail.h"
#include "scene/scene_config.h"
#include "scene/scene_mesh.h"
#include "test_models.h"
#include "test_util.h"

namespace gm {
namespace {

// A W x H room with walls; extra boxes given as {x0,y0,x1,y1,height}.
std::string room(const std::string& name, float W, float H,
                 const std::vector<std::array<float, 5>>& boxes = {}) {
  std::vector<std::array<float, 6>> b;
  for (const auto& x : boxes) b.push_back({x[0], x[1], 0, x[2], x[3], x[4]});
  return test::roomObj(name, W, H, b);
}

NavmeshConfig fine() {
  NavmeshConfig c;
  c.cell_size = 0.05;
  c.agent_radius = 0.2;
  return c;
}

TEST(Navmesh, BoxRoomIsWalkableInsideOnly) {
  NavMesh n = NavMesh::bake(loadSceneObj(room("box", 4, 4)), fine());
  EXPECT_GT(n.numPolygons(), 0);
  float z = 1;
  ASSERT_TRUE(n.heightAt(2, 2, &z));
  EXPECT_NEAR(z, 0.0, 0.05);
  EXPECT_FALSE(n.heightAt(-1, 2, &z));
  EXPECT_FALSE(n.heightAt(2, 0.1f, &z));  // inside the wall's clearance band
  EXPECT_NEAR(n.distanceOff(2, 2), 0.0, 1e-4);
  EXPECT_NEAR(n.distanceOff(2, -0.7f), 0.7 + 0.1 + 0.2, 0.08);  // wall 0.1 + radius 0.2
  const float a[3] = {0.8f, 0.8f, 0}, b[3] = {3.2f, 3.2f, 0};
  NavPath p = n.findPath(a, b);
  EXPECT_EQ(p.status, PathStatus::Ok);
  EXPECT_NEAR(p.length(), std::hypot(2.4, 2.4), 0.05);  // straight across the open room
}

// DIMOS's "loco pene": a frame counts as off when any ankle or foot joint (SMPL-X 7, 10, 8,
// 11) is not over the navmesh, whatever the other joints do. The box room's navmesh ends
// 0.3 m from the room's sides (wall 0.1 m + agent radius 0.2 m).
TEST(Navmesh, FootJointsOffTheNavmeshAsDimosCountsThem) {
  NavMesh n = NavMesh::bake(loadSceneObj(room("feet", 4, 4)), fine());
  auto j = at::zeros({4, 55, 3});
  j.select(2, 0).fill_(2.f);
  j.select(2, 1).fill_(2.f);
  j[1][10][1] = 0.22f;  // the left foot over the wall's clearance band: off
  j[2][20][1] = 0.05f;  // a wrist over the wall: not a foot joint
  j[3][11][1] = 0.38f;  // the right foot just inside the navmesh's edge
  EXPECT_NEAR(populate_detail::footJointsOffNavmesh(n, j, 4), 0.25, 1e-9);
  EXPECT_NEAR(populate_detail::footJointsOffNavmesh(n, j, 2), 0.5, 1e-9);
  EXPECT_NEAR(populate_detail::footJointsOffNavmesh(n, j, 1), 0.0, 1e-9);
  j[3][7][0] = 3.8f;  // the left ankle beyond the far edge (x = 3.7)
  EXPECT_NEAR(populate_detail::footJointsOffNavmesh(n, j, 10), 0.5, 1e-9);  // frames clamped
}

TEST(Navmesh, PathGoesAroundAnObstacle) {
  // A 6 x 4 room; a wall-like block from y = 0 to 3 at x in [2.8, 3.2].
  NavMesh n = NavMesh::bake(loadSceneObj(room("obst", 6, 4, {{{2.8f, 0, 3.2f, 3, 1.5f}}})), fine());
  const float a[3] = {1, 1, 0}, b[3] = {5, 1, 0};
  NavPath p = n.findPath(a, b);
  ASSERT_EQ(p.status, PathStatus::Ok) << p.message;
  // Over the top of the block: at least up to y = 3 + radius and back.
  EXPECT_GT(p.length(), 2 * std::hypot(2.0, 2.2) - 0.1);
  double top = 0;
  for (size_t i = 1; i < p.points.size(); i += 3) top = std::max<double>(top, p.points[i]);
  EXPECT_GE(top, 3.0 + 0.2 - 0.05);
  // No corner inside the block (with its clearance).
  for (size_t i = 0; i + 2 < p.points.size(); i += 3)
    EXPECT_FALSE(p.points[i] > 2.65 && p.points[i] < 3.35 && p.points[i + 1] < 3.0)
        << p.points[i] << " " << p.points[i + 1];
  // Save and load give the same path.
  const std::string f = test::scratchDir("scene_save") + "/n.navmesh";
  n.save(f);
  NavMesh m = NavMesh::load(f);
  NavPath q = m.findPath(a, b);
  EXPECT_EQ(q.status, PathStatus::Ok);
  EXPECT_NEAR(q.length(), p.length(), 1e-4);
}

TEST(Navmesh, UnreachableGoalsAreReportedNotCrashes) {
  // A full-height wall across the room at x in [2.9, 3.1]: two disconnected halves.
  NavMesh n = NavMesh::bake(loadSceneObj(room("split", 6, 4, {{{2.9f, 0, 3.1f, 4, 2}}})), fine());
  const float a[3] = {1, 2, 0}, b[3] = {5, 2, 0};
  NavPath p = n.findPath(a, b);
  EXPECT_NE(p.status, PathStatus::Ok);
  EXPECT_FALSE(p.message.empty());
  if (p.status == PathStatus::Partial) {
    ASSERT_GE(p.points.size(), 3u);
    EXPECT_LT(p.points[p.points.size() - 3], 3.0);  // ends on the start's side
  }
  const float far[3] = {100, 100, 0};
  NavPath q = n.findPath(a, far);
  EXPECT_EQ(q.status, PathStatus::NoPath);
  EXPECT_NE(q.message.find("goal"), std::string::npos) << q.message;
  EXPECT_THROW(NavMesh::load(test::scratchDir("scene_bad") + "/missing.navmesh"), IoError);
}

// Detour reads a tile's counts and indices unchecked: a damaged saved navmesh is refused
// with the file's name before Detour sees it (found by fuzzing: a SEGV in findPath).
TEST(Navmesh, DamagedFilesAreRefusedBeforeDetourReadsThem) {
  const NavMesh n = NavMesh::bake(loadSceneObj(room("damaged", 4, 3)), fine());
  const std::string d = test::scratchDir("scene_damaged");
  n.save(d + "/good.bin");
  const std::string good = readTextFile(d + "/good.bin");
  auto refused = [&](std::string bytes, const std::string& why) {
    std::ofstream(d + "/bad.bin", std::ios::binary) << bytes;
    try {
      NavMesh::load(d + "/bad.bin");
      ADD_FAILURE() << "accepted: " << why;
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find("bad.bin"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  };
  refused(good.substr(0, good.size() - 4), "bytes of tile data");  // truncated
  std::string more = good;
  more[12 + offsetof(dtMeshHeader, maxLinkCount)]++;  // one link more than the data holds
  refused(more, "do not add up");
  std::string past = good;  // the first polygon's first vertex index: past the vertices
  dtMeshHeader h;
  std::memcpy(&h, &good[12], sizeof(h));
  const size_t poly0 = 12 + ((sizeof(dtMeshHeader) + 3) & ~size_t{3}) +
                       ((12 * static_cast<size_t>(h.vertCount) + 3) & ~size_t{3});
  past[poly0 + offsetof(dtPoly, verts)] = '\xff';
  past[poly0 + offsetof(dtPoly, verts) + 1] = '\xff';
  refused(past, "missing vertex");
  EXPECT_NO_THROW(NavMesh::load(d + "/good.bin"));
}

TEST(Scene, ValidationNamesTheProblem) {
  const std::string d = test::scratchDir("scene_valid");
  std::ofstream(d + "/empty.obj") << "# nothing\n";
  std::ofstream(d + "/walls.obj") << "v 0 0 0\nv 1 0 0\nv 1 0 1\nf 1 2 3\n";  // vertical only
  std::ofstream(d + "/degen.obj") << "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n";  // collinear
  std::ofstream(d + "/yup.obj") << "v 0 0 0\nv 1 0 0\nv 0 0 -1\nf 1 2 3\n";   // floor, Y up
  auto msg = [](const std::string& p, bool yup = false) {
    try {
      loadSceneObj(p, yup);
    } catch (const IoError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(msg(d + "/empty.obj").find("empty"), std::string::npos);
  EXPECT_NE(msg(d + "/walls.obj").find("floor not found"), std::string::npos);
  EXPECT_NE(msg(d + "/degen.obj").find("degenerate"), std::string::npos);
  EXPECT_NE(msg(d + "/yup.obj").find("floor not found"), std::string::npos);
  EXPECT_EQ(msg(d + "/yup.obj", true), "");  // as Y-up it is a floor
  EXPECT_NE(msg(d + "/none.obj").find("not found"), std::string::npos);
  // The demo scene is valid and has walkable rooms connected by doors.
  SceneMesh demo = makeDemoScene();
  EXPECT_NO_THROW(validateScene(demo));
  NavMesh n = NavMesh::bake(demo, NavmeshConfig{});
  const float a[3] = {2, 2, 0}, b[3] = {14, 8, 0};  // south-west room to north-east
  EXPECT_EQ(n.findPath(a, b).status, PathStatus::Ok);
}

TEST(Populate, WritesPerBodyAndSceneOutputs) {
  const std::string d = test::scratchDir("scene_pop");
  const std::string scene = room("pop", 6, 4);
  const ModelsConfig& m = test::tinyModels();
  std::ofstream(d + "/p.yaml") << "body: {model_dir: " << test::smallBodyDir() << "}\n"
                               << "models: {predictor_1f: " << m.predictor_1f
                               << ", predictor_2f: " << m.predictor_2f
                               << ", regressor_male: " << m.regressor_male
                               << ", regressor_female: " << m.regressor_female
                               << ", pose_prior: " << m.pose_prior << "}\n"
                               << "scene: {mesh: " << scene << ", navmesh: nav.bin}\n"
                               << "num_bodies: 2\nstarts: [[1, 1], [1, 3]]\n"
                                  "goals: [[5, 1], [100, 100]]\nmax_seconds: 1\n"
                                  "search: {children: 4}\noutput_dir: out\n";
  PopulateResult r = runPopulate(loadPopulateConfig(d + "/p.yaml"), true);
  ASSERT_EQ(r.bodies.size(), 2u);
  EXPECT_EQ(r.bodies[0].path_status, "ok");
  EXPECT_EQ(r.bodies[1].path_status, "no path");  // goal outside the scene: skipped
  EXPECT_GT(r.bodies[0].seconds, 0.9);
  EXPECT_EQ(r.bodies[1].seconds, 0);
  EXPECT_GT(r.bake_seconds, 0);
  for (const char* f : {"scene.glb", "topdown.png", "summary.json", "summary.csv", "body_000.npz",
                        "body_000_primitives.h5", "config.yaml"})
    EXPECT_TRUE(std::filesystem::exists(d + "/out/" + f)) << f;
  EXPECT_TRUE(std::filesystem::exists(d + "/nav.bin"));
  // The scene with its bodies passes the Khronos validator without a warning.
  const test::GltfValidation v = test::gltfValidate(d + "/out/scene.glb");
  ASSERT_TRUE(v.ok) << v.report;
  EXPECT_EQ(v.errors, 0) << v.report;
  EXPECT_EQ(v.warnings, 0) << v.report;
  // Second run loads the saved navmesh instead of baking.
  PopulateResult r2 = runPopulate(loadPopulateConfig(d + "/p.yaml"), true);
  EXPECT_EQ(r2.bake_seconds, 0);
  EXPECT_NEAR(r2.bodies[0].path_length, r.bodies[0].path_length, 1e-5);
  // Other bake settings: the saved navmesh is not reused.
  PopulateConfig other = loadPopulateConfig(d + "/p.yaml");
  other.scene.bake.agent_radius = 0.3;
  EXPECT_GT(runPopulate(other, true).bake_seconds, 0);
  EXPECT_TRUE(NavMesh::load(d + "/nav.bin").bakedFor(other.scene.bake));
}

TEST(EvaluateScene, RowsPerSeedAndTheirTotalAndAStartOffTheNavmeshIsReported) {
  const std::string d = test::scratchDir("scene_eval_seeds");
  const std::string scene = room("evs", 6, 4);
  std::ofstream(d + "/e.yaml") << test::tinyModelsYaml() << "scene: {mesh: " << scene << "}\n"
                               << "num_bodies: 2\nstarts: [[1, 1], [3, 8]]\n"
                                  "goals: [[5, 1], [5, 3]]\nmax_seconds: 1\n"
                                  "search: {children: 2}\nseeds: [0, 3]\noutput_dir: out\n"
                                  "write: {npz: false, details: false, glb: false}\n";
  const std::vector<SceneRow> rows = runEvaluateScene(loadEvaluateSceneConfig(d + "/e.yaml"), true);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].seed, "0");
  EXPECT_EQ(rows[1].seed, "3");
  EXPECT_EQ(rows[2].seed, "all");
  EXPECT_EQ(rows[2].bodies, rows[0].bodies + rows[1].bodies);
  EXPECT_EQ(rows[2].reached, rows[0].reached + rows[1].reached);
  EXPECT_EQ(rows[2].unreachable, 2);  // the body starting 4 m off the navmesh, on each seed
  for (const char* f : {"table.json", "table.csv", "table.md", "scene_aware/seed_0/summary.json",
                        "scene_aware/seed_3/summary.json"})
    EXPECT_TRUE(std::filesystem::exists(d + "/out/" + f)) << f;
  std::ifstream js(d + "/out/scene_aware/seed_3/summary.json");
  const std::string text((std::istreambuf_iterator<char>(js)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("off the navmesh"), std::string::npos);
  // Every body's mesh was judged against the scene: fields present, shares in [0, 1].
  EXPECT_NE(text.find("\"mesh_inside\""), std::string::npos);
  EXPECT_GE(rows[2].mesh_inside, 0.0);
  EXPECT_LE(rows[2].mesh_inside, 1.0);
  // The command itself, end to end: the same table as the library call (timings aside).
  {
    std::ifstream in(d + "/e.yaml");
    std::string yaml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    yaml.replace(yaml.find("output_dir: out"), 15, "output_dir: cli");
    std::ofstream(d + "/cli.yaml") << yaml;
  }
  std::string log;
  ASSERT_EQ(test::runCommand(
                std::string(GAMMA_CLI_PATH) + " evaluate scene --config " + d + "/cli.yaml --quiet",
                &log),
            0)
      << log;
  auto withoutRate = [](const std::string& path) {  // the table minus its last column
    std::ifstream in(path);
    std::string out;
    for (std::string line; std::getline(in, line);) out += line.substr(0, line.rfind(',')) + "\n";
    return out;
  };
  const std::string lib = withoutRate(d + "/out/table.csv");
  EXPECT_GT(lib.size(), 100u);
  EXPECT_EQ(withoutRate(d + "/cli/table.csv"), lib);
}

TEST(Populate, TwoRanksWriteWhatOneProcessWrites) {
  // --nproc 2: one batch of one body per rank in turn; rank 0 gathers and writes. The
  // bodies' figures equal one process's (timings aside).
  const std::string d = test::scratchDir("scene_pop_dp");
  const std::string scene = room("popdp", 6, 4);
  const ModelsConfig& m = test::tinyModels();
  for (const char* run : {"one", "two"})
    std::ofstream(d + "/" + run + ".yaml")
        << "body: {model_dir: " << test::smallBodyDir() << "}\n"
        << "models: {predictor_1f: " << m.predictor_1f << ", predictor_2f: " << m.predictor_2f
        << ", regressor_male: " << m.regressor_male << ", regressor_female: " << m.regressor_female
        << ", pose_prior: " << m.pose_prior << "}\n"
        << "scene: {mesh: " << scene << ", navmesh: nav.bin}\n"
        << "num_bodies: 3\nstarts: [[1, 1], [1, 3], [2, 2]]\n"
           "goals: [[5, 1], [5, 3], [4, 1]]\nmax_seconds: 1\nbatch: 1\n"
           "search: {children: 2}\noutput_dir: "
        << run << "\n";
  const std::string cli = "OPENBLAS_NUM_THREADS=1 " + std::string(GAMMA_CLI_PATH) + " populate ";
  std::string out;
  ASSERT_EQ(test::runCommand(cli + "--quiet --config " + d + "/one.yaml", &out), 0) << out;
  ASSERT_EQ(test::runCommand(cli + "--quiet --nproc 2 --config " + d + "/two.yaml", &out), 0)
      << out;
  auto bodies = [](const std::string& f) {
    return test::fileSection(f, "\"bodies\"", "\"body_seconds\"");
  };
  const std::string b1 = bodies(d + "/one/summary.json");
  EXPECT_NE(b1.find("\"body\": 2"), std::string::npos) << b1;
  EXPECT_EQ(b1, bodies(d + "/two/summary.json"));
  for (const char* f : {"scene.glb", "topdown.png", "body_001.npz", "body_002_primitives.h5"})
    EXPECT_TRUE(std::filesystem::exists(d + "/two/" + f)) << f;
}

}  // namespace
}  // namespace gm
