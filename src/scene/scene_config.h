#pragma once
// The configs of `gamma populate` and `gamma evaluate scene`, and the scene sections they
// share (navmesh bake, avoid, crowd); read, emitted and documented by the Section calls in
// scene_config.cpp (core/config_section.h).
#include <cstdint>
#include <string>
#include <vector>

#include "infer/infer_config.h"

namespace gm {

// Recast navmesh baking (section `navmesh:`), in metres and degrees.
struct NavmeshConfig {
  double cell_size = 0.05;
  double cell_height = 0.02;
  double agent_radius = 0.25;
  double agent_height = 1.8;
  double max_climb = 0.2;
  double max_slope = 45;
  double min_region = 0.5;
};

struct SceneConfig {
  std::string mesh;
  bool y_up = false;
  std::string navmesh;
  NavmeshConfig bake;
  // [m] The feet-over-navmesh measures judge the feet against a second navmesh baked with
  // this agent radius (DIMOS measures on its `_navmesh_tight`, radius 0.05, and plans on the
  // 0.2 m one); 0: against the scene's navmesh (scene.bake).
  double measure_radius = 0;
};

// Scene terms of the populate search (section `avoid:`): every candidate primitive is
// judged against the scene map (src/scene/scene_map.h) and the other bodies of its batch.
struct AvoidConfig {
  bool enabled = true;
  double map_cell = 0.025;  // [m] 0.05 before 2026-12-24: faces known to half a cell
  double penetration_slack = 0.02;
  double walkable_slack = 0.05;
  double weight_off_navmesh = 10;
  double weight_feet_off_navmesh = 0;
  double clearance = 0.35;
  double weight_clearance = 20;
  double clearance_fade = 0;  // [m] the clearance term fades out this near the goal (0: never)
  double min_separation = 0.6;
  double personal_space = 0;
  int resample = 3;
  double stuck_slack = 0;      // [m] per primitive the scene stood a body: its slacks grow ...
  double stuck_slack_max = 0;  // [m] ... up to this much (0: never)
  bool redraw_stuck = false;
  double pelvis_slack = 0.1;
  double limb_radius = 0.03;
  double arm_clearance = 0.08;
  double plan_radius = 0;
  int start_fit = 0;
  double start_clearance = 0;
};

// The crowd that leads the bodies (section `crowd:`, src/scene/crowd.h; opt-in): every
// body is a DetourCrowd agent; the crowd plans each primitive for all agents together and
// the policy and search follow each agent's plan. Off: the waypoint follower
// (src/scene/path_follow.h).
struct CrowdConfig {
  bool enabled = true;
  double radius_margin = 0.08;
  double margin_grow = 1.5;
  double plan_trail = 0.7;
  bool radius_from_body = false;
  double max_speed = 1.2;
  double max_acceleration = 3.0;
  int avoidance_quality = -1;
  double separation_weight = 0;
  double lead = 0.6;
  double weight_track = 10;
  double stand_speed = 0.15;
  double substep = 0.05;
  double plan_cell = 0.1;
  double plan_window = 6.0;
  double plan_edge = 0.2;
  bool give_way = true;
  int stuck_after = 10;
};

// `gamma populate --config`: bodies walking navmesh paths with the policy and search.
struct PopulateConfig {
  BodyModelConfig body;
  std::string markers;
  ModelsConfig models;
  std::string policy;
  // A second policy that draws the last round(fast_share * children) children of every
  // search node (infer/latent.h, MixedLatent): e.g. one trained to close on its goal fast.
  std::string fast_policy;
  double fast_share = 0.25;
  SynthesisConfig synthesis;
  SearchConfig search;
  SceneConfig scene;
  int num_bodies = 10;
  std::vector<std::vector<double>> starts, goals;
  double min_path = 3;
  double max_seconds = 60;
  double waypoint_thresh = 0.75;
  double goal_thresh = 0.5;
  double stop_thresh = 0;  // [m] 0: goal_thresh
  double stop_speed = 0;   // [m/s] 0: a body stands at stop_thresh however fast it arrives
  bool lookahead = true;
  CrowdConfig crowd;
  AvoidConfig avoid;
  double betas_std = 1.0;
  double start_pose_std = 1.0;
  int batch = 64;
  uint64_t seed = 0;
  bool interact = true;  // false: every body as if alone in the scene
  std::string output_dir;
  bool write_npz = true, write_details = true, write_glb = true;
};

PopulateConfig loadPopulateConfig(const std::string& path);
std::string toYaml(const PopulateConfig& c);

// `gamma evaluate scene --config`: the populate keys at the top level (scene, models,
// bodies) plus `seeds:` (every variant runs on each seed; default: the one `seed`) and
// `variants:`, each a name and overrides of `avoid`, `crowd`, `search`, `goal_thresh`, `policy`,
// `fast_policy` and `fast_share`;
// every variant populates the same plans of a seed.
struct SceneVariant {
  std::string name;
  AvoidConfig avoid;
  CrowdConfig crowd;
  SearchConfig search;
  double goal_thresh = 0.5;
  double stop_speed = 0;
  std::string policy;
  std::string fast_policy;
  double fast_share = 0.25;
};
struct EvaluateSceneConfig {
  PopulateConfig base;
  std::vector<uint64_t> seeds;
  std::vector<SceneVariant> variants;
  // protocol "single" (DIMOS's; scene/evaluate_single.h): pairs_per_scene bodies per scene,
  // each as if alone, in every OBJ of `scenes` (files, or folders of OBJs).
  std::string protocol = "population";
  std::vector<std::string> scenes;
  int pairs_per_scene = 100;
};
EvaluateSceneConfig loadEvaluateSceneConfig(const std::string& path);
std::string toYaml(const EvaluateSceneConfig& c);

}  // namespace gm
