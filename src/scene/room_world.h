#pragma once
// Furnished rooms as the world of the policy's training episodes (rl/episode_world.h): DIMOS's
// setting. Each batch of episodes happens in one room (drawn from the seed and the batch's
// first episode); starts and goals are random navmesh points on the floor at least min_path
// apart with a complete path; each body heads for the next corner of its path, moving on
// within waypoint_thresh; the floor map is the room's walkability map; the collision term
// counts the cells under the feet that the map calls blocked (the same margin).
#include <memory>
#include <string>
#include <vector>

#include "rl/episode_world.h"
#include "rl/rl_config.h"

namespace gm {

class RoomWorld : public EpisodeWorld {
 public:
  // `rooms`: OBJ files (a NAME.nav.bin beside one, baked for the radius, is used). IoError
  // naming the OBJ when its floor yields no navmesh.
  RoomWorld(const std::vector<std::string>& rooms, const PolicyRoomsConfig& c, int64_t map_cells,
            double map_extent, double map_margin = 0);
  ~RoomWorld() override;

  EpisodePlacement place(uint64_t seed, int64_t first, int64_t E, int64_t clones) override;
  at::Tensor heading(const at::Tensor& pelvis) override;
  at::Tensor collision(const at::Tensor& feet) const override;
  const FloorMapSource* floor() const override;

  int rooms() const;
  int current() const { return current_; }  // the room of the last place()

 private:
  struct Room;
  std::vector<std::unique_ptr<Room>> rooms_;
  PolicyRoomsConfig c_;
  float margin_ = 0;  // [m] cells walkable this far inside the walkable area
  int current_ = 0;
  std::vector<std::vector<float>> paths_;  // per body: xyz corners of its navmesh path
  std::vector<size_t> next_;               // per body: the corner it heads for
};

}  // namespace gm
