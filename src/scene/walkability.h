#pragma once
// DIMOS's local walkability map (Zhao et al., ICCV 2023), the scene input of a policy that
// sees the floor: cells x cells cells covering extent x extent metres centred on the pelvis,
// in the body's canonical frame (x to the body's right, y forward; row iy along y, column ix
// along x, index iy * cells + ix), +1 where the cell centre is at least `margin` inside the
// scene map's walkable area (floor a foot may stand on), -1 elsewhere.
#include <ATen/core/Tensor.h>

#include <cstdint>

#include "rl/policy_latent.h"

namespace gm {

class SceneMap;

// DIMOS's walkable floor: (x, y) is at least `margin` [m] inside the scene map's walkable
// area. The map's cells and the rooms' collision reward (scene/room_world.h) both read it.
bool walkableFloor(const SceneMap& map, float x, float y, float margin);

class WalkabilityMap : public FloorMapSource {
 public:
  WalkabilityMap(const SceneMap& map, int64_t cells, double extent, double margin = 0);
  // frame_R [N,3,3] (columns: the canonical axes in the world), frame_t [N,1,3] (the pelvis
  // origin in the world) -> [N, cells * cells] float.
  at::Tensor sample(const at::Tensor& frame_R, const at::Tensor& frame_t) const override;
  int64_t cells() const override { return cells_; }
  double extent() const override { return extent_; }

 private:
  const SceneMap& map_;
  int64_t cells_;
  double extent_;
  float margin_;
};

}  // namespace gm
