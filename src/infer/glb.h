#pragma once
// Binary glTF (GLB) export of animated SMPL-X-format bodies and static scene meshes,
// via tinygltf. Each body is a skinned mesh: the shaped rest mesh, the 55-joint
// skeleton (rest offsets from the shaped joints), four skinning weights per vertex,
// and one animation with a rotation track per joint and the root translation, at the
// motion's frame rate. The world is Z-up (AMASS); a root node turns it Y-up for glTF.
// Linear blend skinning in the viewer equals our body model without pose correctives
// (the synthetic body has none).
#include <ATen/core/Tensor.h>

#include <cstdint>
#include <string>
#include <vector>

namespace gm {

class BodyModel;

struct GlbBody {
  const BodyModel* model = nullptr;
  at::Tensor betas;   // [num_betas]
  at::Tensor params;  // [T,93] world, GAMMA layout
  std::string name;
};

struct GlbMesh {
  std::vector<float> vertices;  // xyz, world (Z-up) metres
  std::vector<uint32_t> faces;  // triangles
  std::string name;
  float rgba[4] = {0.8f, 0.8f, 0.8f, 1.f};
};

// Writes atomically (temporary name, then rename). fps: animation rate.
void writeGlb(const std::string& path, const std::vector<GlbBody>& bodies,
              const std::vector<GlbMesh>& meshes, double fps);

// What a GLB holds, read back with tinygltf (tests and `inspect`).
struct GlbSummary {
  int meshes = 0, skins = 0, animations = 0, nodes = 0;
  std::vector<int> joints_per_skin;
  std::vector<int> vertices_per_mesh;
  double duration = 0;  // longest animation input [s]
  // Skinned vertices' joint slots without weight, and those of them naming a joint other
  // than 0 (glTF wants 0 there).
  int64_t empty_slots = 0, empty_slots_with_joint = 0;
};
GlbSummary readGlbSummary(const std::string& path);

// One frame of the skinned mesh of node `node_name`, posed from the GLB alone (its rest
// positions, JOINTS_0 / WEIGHTS_0, inverse bind matrices, node tree and every animation
// channel sampled at `time` [s]): the linear blend skinning a glTF viewer computes, in the
// file's world frame (Y-up), [V*3] floats. Tests hold the writer to the body model with it.
std::vector<float> poseGlbMesh(const std::string& path, const std::string& node_name, double time);

}  // namespace gm
