#pragma once
// Populating a scene (paper 5, Fig. 1): bodies of random gender and shape walk navmesh
// paths between their starts and goals with the policy and the tree search; the
// waypoint advances within `waypoint_thresh`, the floor under each body comes from the
// navmesh. Outputs per body (npz, primitive HDF5), one scene GLB with every body, a
// top-down PNG, and a JSON/CSV summary.
#include <string>
#include <vector>

#include "core/config.h"

namespace gm {

struct PopulatedBody {
  int index = 0;
  std::string gender, path_status, note;
  bool reached = false;
  double seconds = 0;       // motion written (until the goal when reached)
  double path_length = 0;   // [m] navmesh path
  double contact = 0;       // median Eq. 11 over primitives
  double feet_outside = 0;  // share of frames with a foot marker off the navmesh
  double feet_below = 0;    // share of frames with a foot marker below the floor
  double final_dist = 0;    // [m] to the goal
};

struct PopulateResult {
  std::vector<PopulatedBody> bodies;
  double bake_seconds = 0;  // 0 when the navmesh was loaded
  double wall_seconds = 0;  // synthesis
  double body_seconds = 0;  // motion written, all bodies
  std::string summary_json, glb, png;
};

PopulateResult runPopulate(const PopulateConfig& c, bool quiet = false);

}  // namespace gm
