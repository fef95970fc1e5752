#include "scene/scene_config.h"

#include "core/config_section.h"

namespace gm {
using namespace config_detail;

namespace {

void readAvoid(Section s, AvoidConfig& c) {
  s.boolean("enabled", c.enabled,
            "judge candidates against the scene map and the other bodies (off: only the "
            "pelvis-off-navmesh cost)");
  s.number("map_cell", c.map_cell, 0.01, 1, "m", "grid cell of the obstacle and walkable maps");
  s.number("penetration_slack", c.penetration_slack, 0, 1, "m",
           "a marker this far inside an obstacle rejects its candidate");
  s.number("walkable_slack", c.walkable_slack, 0, 1, "m",
           "a foot marker this far off the walkable area rejects its candidate");
  s.number("weight_off_navmesh", c.weight_off_navmesh, 0, 1e4, "1/m",
           "cost per metre the pelvis ends a primitive off the navmesh");
  s.number("weight_feet_off_navmesh", c.weight_feet_off_navmesh, 0, 1e4, "1/m",
           "cost per metre the foot markers are off the navmesh (the farthest foot marker of "
           "each new frame, averaged over the frames; DIMOS's feet-in-navmesh; 0: off)");
  s.number("clearance", c.clearance, 0, 2, "m", "marker distance to obstacles wanted");
  s.number("weight_clearance", c.weight_clearance, 0, 1e4, "1/m",
           "cost per metre a marker is nearer than clearance");
  s.number("clearance_fade", c.clearance_fade, 0, 100, "m",
           "the clearance cost scales by min(1, distance / clearance_fade) of the candidate's "
           "last pelvis to the body's goal: a goal sampled on the navmesh beside furniture is "
           "nearer to it than clearance, and the term would keep the body off its goal "
           "(0 = off)");
  s.number("min_separation", c.min_separation, 0, 10, "m",
           "pelvis distance kept between bodies (0: off)");
  s.number("personal_space", c.personal_space, 0, 10, "m",
           "pelvis distance between bodies at the end of each primitive: a candidate ending "
           "nearer (and nearer than now) is refused, which leaves the frames in between room "
           "to sway above min_separation (0: off)");
  s.number("resample", c.resample, 0, 100, "count",
           "re-draws before a body whose candidates are all rejected stands");
  s.number("stuck_slack", c.stuck_slack, 0, 0.5, "m",
           "for every primitive in a row that a body stood with every candidate rejected by "
           "the scene, penetration_slack and walkable_slack grow by this for it (up to "
           "stuck_slack_max; back to the keys' values once it moves): its planted foot's "
           "predicted markers lie millimetres past a limit in every draw, and it would stand "
           "out its time where a person shifts a foot (0: off)");
  s.number("stuck_slack_max", c.stuck_slack_max, 0, 0.5, "m",
           "the most stuck_slack adds to each slack");
  s.boolean("redraw_stuck", c.redraw_stuck,
            "re-draw also a body that stood the primitive before with every candidate rejected "
            "by the scene (off: such a body gets one draw a primitive until it moves)");
  s.number("pelvis_slack", c.pelvis_slack, 0, 2, "m",
           "a candidate whose pelvis goes farther than this off the navmesh (and farther "
           "than it is now) is rejected: the navmesh is baked for the body's clearance, and a "
           "pelvis far off it has cut a corner into a door jamb (0: a cost only, "
           "weight_off_navmesh)");
  s.number("limb_radius", c.limb_radius, 0, 0.2, "m",
           "capsules of this radius along the limbs between markers are judged too (0: the "
           "markers only)");
  s.number("arm_clearance", c.arm_clearance, 0, 0.5, "m",
           "before the body is fitted, each candidate's arm markers nearer than this to an "
           "obstacle are swung away from it about the shoulder (at most 0.15 m), as people "
           "pull their arms in where it is tight (src/scene/arm_push.h; 0: off)");
  s.number("plan_radius", c.plan_radius, 0, 2, "m",
           "paths are planned on a second navmesh baked for this agent radius wherever it "
           "joins start and goal: a wider berth round furniture for a body with swinging arms "
           "(0, or not above scene.bake.agent_radius: the scene's navmesh only)");
  s.number("start_fit", c.start_fit, 0, 100, "count",
           "re-draws of a random start pose (the body's shape kept) that puts a marker, a limb "
           "capsule or a vertex of the posed body more than penetration_slack into an "
           "obstacle, or a foot marker more than "
           "walkable_slack off the walkable area, where the body starts; the best is kept "
           "(0: off)");
  s.number("start_clearance", c.start_clearance, 0, 1, "m",
           "with start_fit, a start pose is drawn again also while a marker is nearer than this "
           "to an obstacle: room for the first steps (0: only penetration counts)");
  s.finish();
}

void readCrowd(Section s, CrowdConfig& c) {
  s.boolean("enabled", c.enabled,
            "bodies follow a crowd of DetourCrowd agents with a cooperative plan (off: each "
            "body follows its navmesh waypoints, src/scene/path_follow.h)");
  s.number("radius_margin", c.radius_margin, 0, 1, "m",
           "added to half of avoid.min_separation for each agent's disc");
  s.number("margin_grow", c.margin_grow, 0, 60, "s",
           "the plan's discs start radius_margin smaller (the bodies' own separation) and "
           "grow to their size this far into the plan: bodies standing closer than the discs "
           "are not boxed in, their plans part over this time (0: full discs from the "
           "first step)");
  s.number("plan_trail", c.plan_trail, 0, 1, "fraction",
           "each agent's disc at a time t into the plan also covers its plan from this "
           "share of t on: bodies walk slower than their plans (0.6-0.7 of them in crowds), "
           "and the others keep clear of where they will really be (1: the plan's position "
           "only, the default before 2026-12-25)");
  s.boolean("radius_from_body", c.radius_from_body,
            "the disc holds the body's start pose instead (its farthest marker from the "
            "pelvis, plus radius_margin), when that is larger");
  s.number("max_speed", c.max_speed, 0.1, 5, "m/s",
           "fastest planned walk (the shipped models walk 1.0-1.3 m/s)");
  s.number("max_acceleration", c.max_acceleration, 0.1, 50, "m/s^2",
           "largest change of planned velocity");
  s.number("avoidance_quality", c.avoidance_quality, -1, 3, "level",
           "DetourCrowd's velocity-sampling avoidance on top of the plan: -1 off, 0 low .. 3 "
           "high (Recast's presets)");
  s.number("separation_weight", c.separation_weight, 0, 100, "",
           "DetourCrowd's push away from neighbours closer than the agents' discs (0: off)");
  s.number("lead", c.lead, 0.1, 10, "m",
           "the goal of the policy and the search: the point of the agent's plan this far "
           "(at max_speed) after the primitive's end");
  s.number("weight_track", c.weight_track, 0, 1000, "1/m",
           "search cost per metre between a candidate's pelvis at the primitive's end and "
           "where the agent's plan is then: the bodies keep to the plan in time, not only "
           "to its direction (0: off)");
  s.number("stand_speed", c.stand_speed, 0, 5, "m/s",
           "a planned speed below this makes the body stand for the primitive (it waits)");
  s.number("substep", c.substep, 0.005, 0.25, "s", "crowd update step within a primitive");
  s.number("plan_cell", c.plan_cell, 0.05, 1, "m", "grid cell of the cooperative plan");
  s.number("plan_window", c.plan_window, 0.5, 60, "s",
           "time the cooperative plan looks ahead (planned again every primitive)");
  s.number("plan_edge", c.plan_edge, 0, 2, "m",
           "a planned step nearer than this to the navmesh's edge costs up to half a time "
           "step more: plans keep off walls and corners where the way is wide (0: off)");
  s.boolean("give_way", c.give_way,
            "a body standing at its goal within 2 m of one the plan has held back 3 s steps "
            "aside for it and comes back (off: bodies at their goals never move, and one "
            "standing in a door or a corridor closes it)");
  s.number("stuck_after", c.stuck_after, 0, 10000, "primitives",
           "a body that stood this many primitives in a row (its plan moving; waits neither "
           "count nor break the run) is stuck: the others' plans go round where it stands "
           "instead of waiting for a plan it does not walk, and it is planned after them (0: "
           "off)");
  s.finish();
}

void readScene(Section sc, SceneConfig& c, bool mesh_required = true) {
  sc.path("mesh", c.mesh, "OBJ of the scene");
  sc.boolean("y_up", c.y_up, "the OBJ is Y-up (default: Z-up, as AMASS)");
  sc.path("navmesh", c.navmesh, "baked navmesh file; baked and saved here when missing");
  Section b = sc.sub("bake");
  NavmeshConfig& n = c.bake;
  b.number("cell_size", n.cell_size, 0.01, 1, "m", "horizontal voxel size");
  b.number("cell_height", n.cell_height, 0.005, 1, "m", "vertical voxel size");
  b.number("agent_radius", n.agent_radius, 0, 5, "m", "clearance kept from walls and obstacles");
  b.number("agent_height", n.agent_height, 0.1, 5, "m", "headroom needed");
  b.number("max_climb", n.max_climb, 0, 5, "m", "highest step walked up");
  b.number("max_slope", n.max_slope, 0, 89, "deg", "steepest walkable slope");
  b.number("min_region", n.min_region, 0, 1e4, "m^2", "smaller walkable islands are dropped");
  b.finish();
  sc.number("measure_radius", c.measure_radius, 0, 5, "m",
            "the feet-over-navmesh measures judge the feet against a navmesh baked with this "
            "agent radius (DIMOS's `_navmesh_tight`: 0.05; paths stay on scene.bake's); 0: "
            "against the scene's navmesh");
  sc.finish();
  sc.require(!c.mesh.empty() || !mesh_required, sc.full("mesh"), "a path to the scene OBJ");
}

// The populate keys of section s (the caller finishes s).
void readPopulate(Section& s, PopulateConfig& c, bool mesh_required = true) {
  readBodyModel(s.sub("body"), c.body);
  readMarkers(s, c.markers, c.body);
  readModels(s.sub("models"), c.models);
  s.path("policy", c.policy, "policy checkpoint (empty: z ~ N(0, I) with the search)");
  s.path("fast_policy", c.fast_policy,
         "second policy checkpoint drawing fast_share of every node's children (empty: none)");
  s.number("fast_share", c.fast_share, 0, 1, "fraction",
           "share of each node's children drawn from fast_policy (rounded to whole children)");
  s.require(c.fast_policy.empty() || !c.policy.empty(), s.full("fast_policy"),
            "a policy as well (the other children come from it)");
  readSynthesis(s, c.synthesis);
  readSearch(s.sub("search"), c.search);
  readScene(s.sub("scene"), c.scene, mesh_required);
  s.number("num_bodies", c.num_bodies, 1, 10000, "count", "bodies in the scene");
  s.points("starts", c.starts, "start of each body, one per body (empty: random)");
  s.points("goals", c.goals, "goal of each body, one per body (empty: random)");
  s.number("min_path", c.min_path, 0, 1000, "m", "random start-goal pairs at least this far apart");
  s.number("max_seconds", c.max_seconds, 1, 36000, "s", "motion per body at most");
  s.number("waypoint_thresh", c.waypoint_thresh, 0.05, 10, "m",
           "advance to the next waypoint within this (waypoint follower)");
  s.number("goal_thresh", c.goal_thresh, 0.05, 10, "m",
           "pelvis this close to the goal: reached, and the body stands (but see stop_thresh)");
  s.number("stop_thresh", c.stop_thresh, 0, 10, "m",
           "a body that reached its goal walks on toward it until this close, then stands "
           "(DIMOS's early stop: 0.05); 0 or above goal_thresh: it stands at goal_thresh");
  s.number("stop_speed", c.stop_speed, 0, 10, "m/s",
           "a body within stop_thresh stands only once its pelvis moved slower than this over "
           "a primitive, so that it comes to rest by its own motion instead of freezing "
           "mid-stride (0: it stands at once)");
  s.boolean("lookahead", c.lookahead,
            "head for the farthest waypoint in a straight walkable line (waypoint follower)");
  readCrowd(s.sub("crowd"), c.crowd);
  readAvoid(s.sub("avoid"), c.avoid);
  s.number("betas_std", c.betas_std, 0, 3, "std-devs", "spread of sampled betas");
  s.number("start_pose_std", c.start_pose_std, 0, 3, "std-devs",
           "spread of the pose-prior latent of each start pose (1: the official N(0, I); 0: the "
           "prior's mean pose)");
  s.number("batch", c.batch, 1, 4096, "bodies", "simulated together");
  s.number("seed", c.seed, 0, 1e18, "", "random seed of bodies, plans and latents");
  s.boolean("interact", c.interact,
            "bodies see each other (separation, stepping aside); false: each as if alone");
  s.path("output_dir", c.output_dir, "folder for the population");
  readWrite(s.sub("write"), c.write_npz, c.write_details, c.write_glb);
  const std::string n = std::to_string(c.num_bodies);
  s.require(c.starts.empty() || static_cast<int>(c.starts.size()) == c.num_bodies, "starts",
            "one point per body (num_bodies = " + n + ")");
  s.require(c.goals.empty() || static_cast<int>(c.goals.size()) == c.num_bodies, "goals",
            "one point per body (num_bodies = " + n + ")");
  s.require(!c.output_dir.empty(), "output_dir", "a folder for the population");
  s.require(c.interact || !c.crowd.enabled, "interact",
            "true with crowd.enabled (a crowd's agents always see each other)");
}

void describePopulate(Section& s, PopulateConfig& c) {
  readPopulate(s, c);
  s.finish();
}

void describeEvaluateScene(Section& s, EvaluateSceneConfig& c) {
  s.choice("protocol", c.protocol, {"population", "single"},
           "population: num_bodies bodies together in scene.mesh; single: DIMOS's protocol, "
           "pairs_per_scene start-goal pairs per scene of `scenes`, each body as if alone "
           "(docs/inference.md)");
  const bool single = c.protocol == "single";
  // DIMOS's bodies walk as if alone: no crowd leads them unless a config says so (and
  // then it is refused below).
  if (single) c.base.crowd.enabled = false;
  readPopulate(s, c.base, !single);
  s.pathList("scenes", c.scenes,
             "protocol single: scene OBJs, or folders whose *.obj are scenes (e.g. `gamma scene "
             "rooms` output); a navmesh NAME.nav.bin beside NAME.obj baked for scene.bake is used");
  s.number("pairs_per_scene", c.pairs_per_scene, 1, 100000, "pairs",
           "protocol single: random start-goal pairs (min_path apart) per scene");
  s.integers("seeds", c.seeds, 0, 1e18,
             "seeds every variant runs on, one population each (default: [seed])");
  SceneVariant proto;
  proto.avoid = c.base.avoid;
  proto.crowd = c.base.crowd;
  proto.search = c.base.search;
  proto.goal_thresh = c.base.goal_thresh;
  proto.stop_speed = c.base.stop_speed;
  proto.fast_share = c.base.fast_share;
  const std::string expect =
      "a list of variants, each {name, avoid, crowd, search, goal_thresh, stop_speed, policy, "
      "fast_policy, fast_share}";
  const bool given = s.items(
      "variants", c.variants, proto, ItemStyle{}, expect,
      "populations compared on the same plans: a name and overrides of the keys above "
      "(default: one, scene_aware, with the keys above)",
      [&c](Section& v, SceneVariant& sv) {
        v.string("name", sv.name, "variant label; names its folder");
        v.require(!sv.name.empty() && sv.name.find_first_of("/\\ ") == std::string::npos,
                  v.full("name"), "a name without spaces or slashes (it names a folder)");
        for (const auto& o : c.variants)
          v.require(o.name != sv.name, v.full("name"), "a name not used by another variant");
        readAvoid(v.sub("avoid"), sv.avoid);
        readCrowd(v.sub("crowd"), sv.crowd);
        readSearch(v.sub("search"), sv.search);
        v.number("goal_thresh", sv.goal_thresh, 0.05, 10, "m", "overrides goal_thresh");
        v.number("stop_speed", sv.stop_speed, 0, 10, "m/s", "overrides stop_speed");
        v.path("policy", sv.policy, "overrides policy (empty: the policy above)");
        if (sv.policy.empty()) sv.policy = c.base.policy;
        v.path("fast_policy", sv.fast_policy, "overrides fast_policy (empty: the one above)");
        if (sv.fast_policy.empty()) sv.fast_policy = c.base.fast_policy;
        v.number("fast_share", sv.fast_share, 0, 1, "fraction",
                 "overrides fast_share (0: every child from the policy)");
        v.finish();
      });
  s.finish();
  s.require(!given || !c.variants.empty(), "variants", expect);
  s.require(!single || !c.scenes.empty(), "scenes", "at least one OBJ or folder (protocol single)");
  s.require(!single || c.base.scene.mesh.empty(), "scene.mesh",
            "no mesh with protocol single (its scenes are listed under scenes:)");
  s.require(single || c.scenes.empty(), "scenes", "no scenes with protocol population");
  s.require(!single || (c.base.starts.empty() && c.base.goals.empty()), "starts",
            "no given starts or goals with protocol single (its pairs are random)");
  s.require(!single || c.seeds.size() <= 1, "seeds",
            "one seed with protocol single (the pairs of every scene come from it)");
  for (const auto& v : c.variants)
    s.require(!single || !v.crowd.enabled, "variants",
              "no crowd with protocol single (its bodies do not interact): " + v.name);
  if (!given && s.reading()) {
    proto.name = "scene_aware";
    proto.policy = c.base.policy;  // the one variant keeps the policies above
    proto.fast_policy = c.base.fast_policy;
    c.variants.push_back(proto);
  }
}

}  // namespace

PopulateConfig loadPopulateConfig(const std::string& path) {
  PopulateConfig c;
  c.search.children = 8;
  return readYaml(loadYamlFile(path), path, describePopulate, c);
}
std::string toYaml(const PopulateConfig& c) {
  return emitYaml(c, describePopulate);
}

EvaluateSceneConfig loadEvaluateSceneConfig(const std::string& path) {
  EvaluateSceneConfig c;
  c.base.search.children = 8;
  return readYaml(loadYamlFile(path), path, describeEvaluateScene, c);
}
std::string toYaml(const EvaluateSceneConfig& c) {
  return emitYaml(c, describeEvaluateScene);
}

}  // namespace gm
