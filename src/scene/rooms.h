#pragma once
// Random furnished rooms (`gamma scene rooms`), the scenes of DIMOS's locomotion protocol:
// one rectangular room per scene, sides drawn in [side_min, side_max], walls with one or two
// door gaps, and up to furniture_max pieces (beds, tables, sofas, cabinets, chairs) as boxes
// of plausible sizes. Furniture never cuts the floor apart: a piece is kept only when the
// free floor (the interior less every box grown by the agent radius) stays connected to
// every door, with at least `min_reachable` of it (default all: no pockets) reachable by a
// body `passage_width` wide; so every start-goal pair on the floor's navmesh has a path.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "scene/navmesh.h"
#include "scene/scene_mesh.h"

namespace gm {

struct RoomsOptions {
  int count = 5;           // rooms
  uint64_t seed = 0;       // room r draws from (seed, r)
  double side_min = 2.0;   // [m] interior sides (DIMOS: 2-7 m)
  double side_max = 7.0;   // [m]
  int furniture_max = 16;  // pieces tried per room (DIMOS: up to 16); 0 allowed
  int doors_min = 1, doors_max = 2;
  double agent_radius = 0.2;   // [m] free-floor check and navmesh bake (DIMOS: 0.2)
  double min_reachable = 1.0;  // share of the free floor the doors must reach
  // [m] a body this wide must reach that share of the free floor from the doors (it lies
  // within half the width of where such a body can go): no piece leaves a narrower passage or
  // niche behind. 0.8 m: a walking body with its arms' swing (shoulders about 0.45 m); the
  // navmesh's 0.4 m passages let the shortest paths squeeze between furniture where no body
  // passes untouched. 0: plain connectivity of the free floor (the rooms before 2026-12-22).
  // Otherwise above 2 (agent_radius + 0.05).
  double passage_width = 0.8;
  double wall_height = 2.5, wall_thickness = 0.1;  // [m]
};

struct RoomDoor {
  int wall = 0;            // 0 south (y = 0), 1 east (x = W), 2 north (y = D), 3 west (x = 0)
  float from = 0, to = 0;  // [m] the gap along that wall
};

struct RoomFurniture {
  std::string type;  // bed | table | sofa | cabinet | chair
  float min[3], max[3];
};

struct RandomRoom {
  SceneMesh mesh;              // floor slab (top at z = 0) over [0, W] x [0, D], walls outside it
  float width = 0, depth = 0;  // W, D [m]
  std::vector<RoomDoor> doors;
  std::vector<RoomFurniture> furniture;
  int furniture_tried = 0;  // pieces drawn (some do not fit)
  double free_area = 0;     // [m^2] floor farther than agent_radius from walls and boxes
  double reachable = 0;     // share of free_area connected to the doors
};

// ConfigError naming the option when the options are out of range.
void checkRoomsOptions(const RoomsOptions& o);
RandomRoom makeRandomRoom(const RoomsOptions& o, int index);

struct RoomsWritten {
  std::vector<std::string> objs, navmeshes;
  std::string json;
};
// The navmesh file beside a scene OBJ, as writeRandomRooms names it: DIR/NAME.nav.bin for
// DIR/NAME.obj.
std::string navmeshBesidePath(const std::string& obj);
// That navmesh, when it is there and baked for `bake`; otherwise nothing. IoError naming the
// file when it is there but damaged.
std::optional<NavMesh> navmeshBeside(const std::string& obj, const NavmeshConfig& bake);

// DIR/room_NNN.obj, DIR/room_NNN.nav.bin (baked for agent_radius) and DIR/rooms.json (sizes,
// doors, furniture, free area; the options). IoError when a room's floor yields no navmesh.
RoomsWritten writeRandomRooms(const RoomsOptions& o, const std::string& dir);

}  // namespace gm
