// Reading GLBs back: a summary for tests and `inspect`, and the skinning a glTF viewer
// computes, from nothing but the file, so that tests can hold the writer to the body model.
#include <tiny_gltf.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cstring>
#include <functional>
#include <map>

#include "core/error.h"
#include "infer/glb.h"

namespace gm {

namespace {

tinygltf::Model loadGlb(const std::string& path) {
  tinygltf::Model m;
  tinygltf::TinyGLTF io;
  std::string err, warn;
  if (!io.LoadBinaryFromFile(&m, &err, &warn, path)) throw IoError(path + ": not a GLB: " + err);
  return m;
}

// An accessor's elements of `comps` components, widened to float; the component types the
// glTF spec allows for the attributes read here (float, unsigned byte / short for joints).
std::vector<float> readAccessor(const tinygltf::Model& m, int index, int comps,
                                const std::string& path) {
  GAMMA_CHECK(index >= 0 && index < static_cast<int>(m.accessors.size()), path, ": accessor ",
              index, " does not exist");
  const auto& a = m.accessors[index];
  GAMMA_CHECK(tinygltf::GetNumComponentsInType(a.type) == comps, path, ": accessor ", index,
              " has ", tinygltf::GetNumComponentsInType(a.type), " components, expected ", comps);
  GAMMA_CHECK(a.bufferView >= 0 && a.bufferView < static_cast<int>(m.bufferViews.size()), path,
              ": accessor ", index, " has no buffer view");
  const auto& bv = m.bufferViews[a.bufferView];
  GAMMA_CHECK(bv.buffer >= 0 && bv.buffer < static_cast<int>(m.buffers.size()), path,
              ": buffer view ", a.bufferView, " names no buffer");
  const auto& data = m.buffers[bv.buffer].data;
  const int csize = tinygltf::GetComponentSizeInBytes(a.componentType);
  GAMMA_CHECK(a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT ||
                  a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ||
                  a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
              path, ": accessor ", index, " has component type ", a.componentType,
              ", expected float, unsigned short or unsigned byte");
  const size_t stride = bv.byteStride ? bv.byteStride : static_cast<size_t>(comps * csize);
  const size_t start = bv.byteOffset + a.byteOffset;
  const size_t need = a.count ? start + (a.count - 1) * stride + comps * csize : start;
  GAMMA_CHECK(need <= bv.byteOffset + bv.byteLength && need <= data.size(), path, ": accessor ",
              index, " reaches past its buffer");
  std::vector<float> out(a.count * comps);
  for (size_t i = 0; i < a.count; ++i)
    for (int c = 0; c < comps; ++c) {
      const unsigned char* p = data.data() + start + i * stride + c * csize;
      float v;
      if (a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT) {
        std::memcpy(&v, p, 4);
      } else if (a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
        uint16_t u;
        std::memcpy(&u, p, 2);
        v = u;
      } else {
        v = *p;
      }
      out[i * comps + c] = v;
    }
  return out;
}

struct Trs {
  Eigen::Vector3d t = Eigen::Vector3d::Zero(), s = Eigen::Vector3d::Ones();
  Eigen::Quaterniond r = Eigen::Quaterniond::Identity();
  bool matrix = false;
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  Eigen::Matrix4d local() const {
    if (matrix) return m;
    Eigen::Matrix4d out = Eigen::Matrix4d::Identity();
    out.topLeftCorner<3, 3>() = r.toRotationMatrix() * s.asDiagonal();
    out.topRightCorner<3, 1>() = t;
    return out;
  }
};

// Samples one channel at `time` (clamped to its keys), as glTF defines STEP and LINEAR
// (rotations by spherical interpolation).
void sampleChannel(const tinygltf::Model& m, const tinygltf::Animation& anim,
                   const tinygltf::AnimationChannel& ch, double time, Trs& node,
                   const std::string& path) {
  GAMMA_CHECK(ch.sampler >= 0 && ch.sampler < static_cast<int>(anim.samplers.size()), path,
              ": animation ", anim.name, " channel names no sampler");
  const auto& smp = anim.samplers[ch.sampler];
  GAMMA_CHECK(smp.interpolation == "LINEAR" || smp.interpolation == "STEP", path, ": animation ",
              anim.name, " uses interpolation ", smp.interpolation, ", expected LINEAR or STEP");
  const int comps = ch.target_path == "rotation" ? 4 : 3;
  const auto times = readAccessor(m, smp.input, 1, path);
  const auto values = readAccessor(m, smp.output, comps, path);
  GAMMA_CHECK(!times.empty() && values.size() == times.size() * comps, path, ": animation ",
              anim.name, " has ", times.size(), " keys and ", values.size() / comps, " values");
  size_t k = std::upper_bound(times.begin(), times.end(), static_cast<float>(time)) - times.begin();
  k = k == 0 ? 0 : k - 1;
  const size_t k1 = std::min(k + 1, times.size() - 1);
  double u = 0;
  if (smp.interpolation == "LINEAR" && k1 != k && times[k1] > times[k])
    u = std::clamp((time - times[k]) / (times[k1] - times[k]), 0.0, 1.0);
  const float* a = &values[k * comps];
  const float* b = &values[k1 * comps];
  if (comps == 4) {
    Eigen::Quaterniond qa(a[3], a[0], a[1], a[2]), qb(b[3], b[0], b[1], b[2]);
    node.r = qa.normalized().slerp(u, qb.normalized());
  } else {
    Eigen::Vector3d va(a[0], a[1], a[2]), vb(b[0], b[1], b[2]);
    (ch.target_path == "translation" ? node.t : node.s) = (1 - u) * va + u * vb;
  }
  node.matrix = false;
}

}  // namespace

GlbSummary readGlbSummary(const std::string& path) {
  const tinygltf::Model m = loadGlb(path);
  GlbSummary s;
  s.meshes = static_cast<int>(m.meshes.size());
  s.skins = static_cast<int>(m.skins.size());
  s.animations = static_cast<int>(m.animations.size());
  s.nodes = static_cast<int>(m.nodes.size());
  for (const auto& sk : m.skins) s.joints_per_skin.push_back(static_cast<int>(sk.joints.size()));
  for (const auto& me : m.meshes) {
    GAMMA_CHECK(!me.primitives.empty() && me.primitives[0].attributes.count("POSITION"), path,
                ": mesh ", me.name, " has no POSITION");
    const int pa = me.primitives[0].attributes.at("POSITION");
    GAMMA_CHECK(pa >= 0 && pa < static_cast<int>(m.accessors.size()), path, ": mesh ", me.name,
                " names no accessor");
    s.vertices_per_mesh.push_back(static_cast<int>(m.accessors[pa].count));
  }
  for (const auto& a : m.animations)
    for (const auto& smp : a.samplers)
      if (smp.input >= 0 && smp.input < static_cast<int>(m.accessors.size()) &&
          !m.accessors[smp.input].maxValues.empty())
        s.duration = std::max(s.duration, m.accessors[smp.input].maxValues[0]);
  for (const auto& me : m.meshes) {
    const auto& at = me.primitives[0].attributes;
    if (!at.count("JOINTS_0") || !at.count("WEIGHTS_0")) continue;
    const auto j = readAccessor(m, at.at("JOINTS_0"), 4, path);
    const auto w = readAccessor(m, at.at("WEIGHTS_0"), 4, path);
    GAMMA_CHECK(j.size() == w.size(), path, ": mesh ", me.name, " has ", j.size() / 4,
                " joint and ", w.size() / 4, " weight quadruples");
    for (size_t i = 0; i < w.size(); ++i) {
      s.empty_slots += w[i] == 0.f;
      s.empty_slots_with_joint += w[i] == 0.f && j[i] != 0;
    }
  }
  return s;
}

std::vector<float> poseGlbMesh(const std::string& path, const std::string& node_name, double time) {
  const tinygltf::Model m = loadGlb(path);
  const int N = static_cast<int>(m.nodes.size());
  int mesh_node = -1;
  for (int i = 0; i < N; ++i)
    if (m.nodes[i].name == node_name && m.nodes[i].mesh >= 0 && m.nodes[i].skin >= 0) mesh_node = i;
  GAMMA_CHECK(mesh_node >= 0, path, ": no skinned mesh node named ", node_name);
  const auto& node = m.nodes[mesh_node];
  GAMMA_CHECK(
      node.mesh < static_cast<int>(m.meshes.size()) && node.skin < static_cast<int>(m.skins.size()),
      path, ": node ", node_name, " names a missing mesh or skin");

  // Local transforms: the nodes' own, then every animation's channels at `time`.
  std::vector<Trs> local(N);
  std::vector<int> parent(N, -1);
  for (int i = 0; i < N; ++i) {
    const auto& n = m.nodes[i];
    if (n.matrix.size() == 16) {
      local[i].matrix = true;
      for (int k = 0; k < 16; ++k) local[i].m(k % 4, k / 4) = n.matrix[k];
    }
    if (n.translation.size() == 3)
      local[i].t = {n.translation[0], n.translation[1], n.translation[2]};
    if (n.scale.size() == 3) local[i].s = {n.scale[0], n.scale[1], n.scale[2]};
    if (n.rotation.size() == 4)
      local[i].r = Eigen::Quaterniond(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);
    for (int c : n.children) {
      GAMMA_CHECK(c >= 0 && c < N && parent[c] < 0 && c != i, path, ": node ", i,
                  " has an invalid child ", c);
      parent[c] = i;
    }
  }
  for (const auto& anim : m.animations)
    for (const auto& ch : anim.channels) {
      if (ch.target_path == "weights") continue;
      GAMMA_CHECK(ch.target_node >= 0 && ch.target_node < N, path, ": animation ", anim.name,
                  " targets node ", ch.target_node, " of ", N);
      sampleChannel(m, anim, ch, time, local[ch.target_node], path);
    }
  std::vector<Eigen::Matrix4d> world(N);
  std::vector<char> done(N, 0);
  std::function<const Eigen::Matrix4d&(int, int)> global =
      [&](int i, int depth) -> const Eigen::Matrix4d& {
    GAMMA_CHECK(depth <= N, path, ": the node tree has a cycle");
    if (!done[i]) {
      world[i] = parent[i] < 0 ? local[i].local() : global(parent[i], depth + 1) * local[i].local();
      done[i] = 1;
    }
    return world[i];
  };

  // Joint matrices: world(joint) * inverse bind matrix (the mesh node's transform is
  // ignored for skinned meshes, as glTF specifies).
  const auto& skin = m.skins[node.skin];
  const int J = static_cast<int>(skin.joints.size());
  const auto ibm = readAccessor(m, skin.inverseBindMatrices, 16, path);
  GAMMA_CHECK(static_cast<int>(ibm.size()) == 16 * J, path, ": skin ", skin.name, " has ",
              ibm.size() / 16, " inverse bind matrices for ", J, " joints");
  std::vector<Eigen::Matrix4d> joint(J);
  for (int j = 0; j < J; ++j) {
    GAMMA_CHECK(skin.joints[j] >= 0 && skin.joints[j] < N, path, ": skin ", skin.name,
                " names node ", skin.joints[j], " of ", N);
    Eigen::Matrix4d inv;
    for (int k = 0; k < 16; ++k) inv(k % 4, k / 4) = ibm[16 * j + k];
    joint[j] = global(skin.joints[j], 0) * inv;
  }

  const auto& prim = m.meshes[node.mesh].primitives.at(0);
  GAMMA_CHECK(prim.attributes.count("POSITION") && prim.attributes.count("JOINTS_0") &&
                  prim.attributes.count("WEIGHTS_0"),
              path, ": mesh of ", node_name, " lacks POSITION, JOINTS_0 or WEIGHTS_0");
  const auto pos = readAccessor(m, prim.attributes.at("POSITION"), 3, path);
  const auto jid = readAccessor(m, prim.attributes.at("JOINTS_0"), 4, path);
  const auto wt = readAccessor(m, prim.attributes.at("WEIGHTS_0"), 4, path);
  const size_t V = pos.size() / 3;
  GAMMA_CHECK(jid.size() == 4 * V && wt.size() == 4 * V, path, ": mesh of ", node_name, " has ", V,
              " positions but ", jid.size() / 4, " joint and ", wt.size() / 4,
              " weight quadruples");
  std::vector<float> out(3 * V);
  for (size_t v = 0; v < V; ++v) {
    Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
    for (int k = 0; k < 4; ++k) {
      const int j = static_cast<int>(jid[4 * v + k]);
      GAMMA_CHECK(j < J, path, ": vertex ", v, " names joint ", j, " of ", J);
      M += wt[4 * v + k] * joint[j];
    }
    const Eigen::Vector4d p = M * Eigen::Vector4d(pos[3 * v], pos[3 * v + 1], pos[3 * v + 2], 1);
    for (int c = 0; c < 3; ++c) out[3 * v + c] = static_cast<float>(p[c]);
  }
  return out;
}

}  // namespace gm
