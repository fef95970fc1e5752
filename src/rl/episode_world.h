#pragma once
// Where the policy's episodes happen. Without one: GAMMA's open ground (paper 3.3.1), a body
// at the centre and a goal anywhere in env.area. A scene world (scene/room_world.h) puts each
// batch of episodes in a room: starts and goals on its navmesh, the policy heading for the
// next waypoint of each body's path, the room's floor map for a policy that sees it, and
// DIMOS's collision reward.
#include <ATen/core/Tensor.h>

#include <cstdint>
#include <vector>

#include "rl/policy_latent.h"

namespace gm {

struct EpisodePlacement {
  std::vector<float> start;   // [E*2] xy of each episode's start
  std::vector<float> facing;  // [E] yaw [rad]
  std::vector<float> floor;   // [E] floor height under the start
  std::vector<float> goal;    // [E*3] the final goal
};

class EpisodeWorld {
 public:
  virtual ~EpisodeWorld() = default;
  // Episodes first..first+E-1 of a batch drawn with `seed`, each with `clones` bodies: the
  // same arguments give the same placement. Resets the bodies' waypoints.
  virtual EpisodePlacement place(uint64_t seed, int64_t first, int64_t E, int64_t clones) = 0;
  // The point each body heads for now, [B,3] world, from its pelvis [B,3] (bodies in the
  // order of the placement: episode-major, `clones` per episode).
  virtual at::Tensor heading(const at::Tensor& pelvis) = 0;
  // Per node, exp(-2 N): N the mean over the frames of the blocked 0.1 m floor cells inside
  // the horizontal box of the foot markers [M,L,F,3] (world).
  virtual at::Tensor collision(const at::Tensor& feet) const = 0;
  // The floor map of the current batch's room (for PolicyLatent), or null.
  virtual const FloorMapSource* floor() const = 0;
};

}  // namespace gm
