#include "infer/glb.h"

#include <tiny_gltf.h>
#include <torch/torch.h>

#include <cmath>
#include <cstring>

#include "body/body_model.h"
#include "core/error.h"
#include "core/fs.h"
#include "core/rotation.h"

namespace gm {

namespace {

// Appends raw bytes to the single buffer and makes a view + accessor for them.
class Packer {
 public:
  explicit Packer(tinygltf::Model& m) : m_(m) {
    if (m_.buffers.empty()) m_.buffers.emplace_back();
  }
  int add(const void* data, size_t bytes, int component, int type, size_t count, int target,
          const std::vector<double>& mn = {}, const std::vector<double>& mx = {}) {
    auto& buf = m_.buffers[0].data;
    while (buf.size() % 4) buf.push_back(0);
    tinygltf::BufferView v;
    v.buffer = 0;
    v.byteOffset = buf.size();
    v.byteLength = bytes;
    if (target) v.target = target;
    const auto* p = static_cast<const unsigned char*>(data);
    buf.insert(buf.end(), p, p + bytes);
    m_.bufferViews.push_back(v);
    tinygltf::Accessor a;
    a.bufferView = static_cast<int>(m_.bufferViews.size()) - 1;
    a.componentType = component;
    a.type = type;
    a.count = count;
    a.minValues = mn;
    a.maxValues = mx;
    m_.accessors.push_back(a);
    return static_cast<int>(m_.accessors.size()) - 1;
  }

 private:
  tinygltf::Model& m_;
};

void bounds(const std::vector<float>& xyz, std::vector<double>& mn, std::vector<double>& mx) {
  mn.assign(3, 1e30);
  mx.assign(3, -1e30);
  for (size_t i = 0; i < xyz.size(); ++i) {
    mn[i % 3] = std::min<double>(mn[i % 3], xyz[i]);
    mx[i % 3] = std::max<double>(mx[i % 3], xyz[i]);
  }
}

std::vector<float> vertexNormals(const std::vector<float>& v, const std::vector<uint32_t>& f) {
  std::vector<float> n(v.size(), 0.f);
  for (size_t t = 0; t + 2 < f.size(); t += 3) {
    const float* a = &v[3 * f[t]];
    const float* b = &v[3 * f[t + 1]];
    const float* c = &v[3 * f[t + 2]];
    float e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    float e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    float cr[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                   e1[0] * e2[1] - e1[1] * e2[0]};
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 3; ++j) n[3 * f[t + k] + j] += cr[j];
  }
  for (size_t i = 0; i < n.size(); i += 3) {
    float l = std::sqrt(n[i] * n[i] + n[i + 1] * n[i + 1] + n[i + 2] * n[i + 2]);
    if (l > 0)
      for (int j = 0; j < 3; ++j) n[i + j] /= l;
    else
      n[i + 2] = 1;
  }
  return n;
}

int addMaterial(tinygltf::Model& m, const float rgba[4], const std::string& name) {
  tinygltf::Material mat;
  mat.name = name;
  mat.pbrMetallicRoughness.baseColorFactor = {rgba[0], rgba[1], rgba[2], rgba[3]};
  mat.pbrMetallicRoughness.metallicFactor = 0;
  mat.pbrMetallicRoughness.roughnessFactor = 0.8;
  mat.doubleSided = true;
  m.materials.push_back(mat);
  return static_cast<int>(m.materials.size()) - 1;
}

int addMesh(tinygltf::Model& m, Packer& pk, const std::vector<float>& v,
            const std::vector<uint32_t>& f, int material, const std::string& name,
            tinygltf::Primitive* out = nullptr) {
  std::vector<double> mn, mx;
  bounds(v, mn, mx);
  tinygltf::Primitive prim;
  prim.attributes["POSITION"] =
      pk.add(v.data(), v.size() * 4, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3,
             v.size() / 3, TINYGLTF_TARGET_ARRAY_BUFFER, mn, mx);
  auto n = vertexNormals(v, f);
  prim.attributes["NORMAL"] =
      pk.add(n.data(), n.size() * 4, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3,
             n.size() / 3, TINYGLTF_TARGET_ARRAY_BUFFER);
  prim.indices = pk.add(f.data(), f.size() * 4, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
                        TINYGLTF_TYPE_SCALAR, f.size(), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  prim.material = material;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  if (out) *out = prim;
  tinygltf::Mesh mesh;
  mesh.name = name;
  mesh.primitives.push_back(prim);
  m.meshes.push_back(mesh);
  return static_cast<int>(m.meshes.size()) - 1;
}

template <typename T>
std::vector<T> toVector(const at::Tensor& t) {
  auto c = t.contiguous();
  return std::vector<T>(c.data_ptr<T>(), c.data_ptr<T>() + c.numel());
}

// One animated body: its skeleton under `root`, its mesh node one of the scene's roots.
void addBody(tinygltf::Model& m, Packer& pk, const GlbBody& b, double fps, int root, int body_index,
             std::vector<int>& scene_roots) {
  torch::NoGradGuard ng;
  const BodyModel& bm = *b.model;
  const int64_t T = b.params.size(0), J = bm.numJoints();
  BodyShape shape{b.betas.reshape({1, -1}).to(at::kFloat), {}};
  auto joints = bm.restJoints(shape)[0];  // [J,3]
  auto verts = toVector<float>(bm.restVertices(shape)[0]);
  auto faces64 = toVector<int64_t>(bm.faces().to(at::kLong));
  std::vector<uint32_t> faces(faces64.begin(), faces64.end());

  // Four strongest skinning weights per vertex, renormalised.
  auto w = bm.skinningWeights();
  auto top = w.topk(4, 1);
  auto tw = std::get<0>(top);
  tw = tw / tw.sum(1, true).clamp_min(1e-12);
  auto wv = toVector<float>(tw);
  auto jv = toVector<int64_t>(std::get<1>(top));
  std::vector<uint16_t> j16(jv.begin(), jv.end());
  // A slot without weight names joint 0 (glTF: unused slots carry index 0; the Khronos
  // validator warns ACCESSOR_JOINTS_USED_ZERO_WEIGHT otherwise).
  for (size_t i = 0; i < j16.size(); ++i)
    if (wv[i] == 0.f) j16[i] = 0;

  const float rgba[4] = {0.55f + 0.1f * (body_index % 4), 0.6f, 0.75f - 0.1f * (body_index % 3),
                         1.f};
  tinygltf::Primitive prim;
  const int mesh = addMesh(m, pk, verts, faces, addMaterial(m, rgba, b.name), b.name, &prim);
  m.meshes[mesh].primitives[0].attributes["JOINTS_0"] =
      pk.add(j16.data(), j16.size() * 2, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_VEC4,
             j16.size() / 4, TINYGLTF_TARGET_ARRAY_BUFFER);
  m.meshes[mesh].primitives[0].attributes["WEIGHTS_0"] =
      pk.add(wv.data(), wv.size() * 4, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4,
             wv.size() / 4, TINYGLTF_TARGET_ARRAY_BUFFER);

  // Skeleton: node per joint, translation = rest offset from the parent.
  auto jr = toVector<float>(joints);
  const auto& parents = bm.parents();
  const int first = static_cast<int>(m.nodes.size());
  for (int64_t j = 0; j < J; ++j) {
    tinygltf::Node n;
    n.name = b.name + "_joint" + std::to_string(j);
    const int64_t p = parents[j];
    for (int k = 0; k < 3; ++k)
      n.translation.push_back(jr[3 * j + k] - (p >= 0 ? jr[3 * p + k] : 0));
    m.nodes.push_back(n);
  }
  for (int64_t j = 0; j < J; ++j) {
    const int64_t p = parents[j];
    if (p >= 0) m.nodes[first + p].children.push_back(first + static_cast<int>(j));
  }
  m.nodes[root].children.push_back(first);
  std::vector<float> ibm(J * 16, 0.f);
  for (int64_t j = 0; j < J; ++j) {
    float* M = &ibm[16 * j];  // column-major
    M[0] = M[5] = M[10] = M[15] = 1.f;
    for (int k = 0; k < 3; ++k) M[12 + k] = -jr[3 * j + k];
  }
  tinygltf::Skin skin;
  skin.name = b.name + "_skin";
  skin.skeleton = first;
  for (int64_t j = 0; j < J; ++j) skin.joints.push_back(first + static_cast<int>(j));
  skin.inverseBindMatrices =
      pk.add(ibm.data(), ibm.size() * 4, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_MAT4, J, 0);
  m.skins.push_back(skin);
  // A skinned mesh node's own transform is ignored (the joints place the vertices), so
  // glTF wants it at the scene root: the Z-up turn reaches the body through its skeleton.
  tinygltf::Node mesh_node;
  mesh_node.name = b.name;
  mesh_node.mesh = mesh;
  mesh_node.skin = static_cast<int>(m.skins.size()) - 1;
  m.nodes.push_back(mesh_node);
  scene_roots.push_back(static_cast<int>(m.nodes.size()) - 1);

  // Animation: per-joint local rotations, root translation = rest pelvis + transl.
  auto p = b.params.to(at::kFloat);
  auto aa = bm.fullPose(BodyPose::fromParams93(p), T);  // [T,J,3]
  auto q = rot::aaToQuat(aa);                           // (w,x,y,z)
  q = at::cat({q.narrow(-1, 1, 3), q.narrow(-1, 0, 1)}, -1);
  auto rootT = toVector<float>(p.narrow(1, 0, 3) + joints[0]);
  std::vector<float> times(T);
  for (int64_t t = 0; t < T; ++t) times[t] = static_cast<float>(t / fps);
  tinygltf::Animation anim;
  anim.name = b.name + "_motion";
  const int input = pk.add(times.data(), times.size() * 4, TINYGLTF_COMPONENT_TYPE_FLOAT,
                           TINYGLTF_TYPE_SCALAR, T, 0, {0.0}, {times.empty() ? 0.0 : times.back()});
  auto addTrack = [&](int node, const std::string& path, const std::vector<float>& values, int type,
                      size_t count) {
    tinygltf::AnimationSampler s;
    s.input = input;
    s.output =
        pk.add(values.data(), values.size() * 4, TINYGLTF_COMPONENT_TYPE_FLOAT, type, count, 0);
    s.interpolation = "LINEAR";
    anim.samplers.push_back(s);
    tinygltf::AnimationChannel c;
    c.sampler = static_cast<int>(anim.samplers.size()) - 1;
    c.target_node = node;
    c.target_path = path;
    anim.channels.push_back(c);
  };
  addTrack(first, "translation", rootT, TINYGLTF_TYPE_VEC3, T);
  auto qt = q.transpose(0, 1).contiguous();  // [J,T,4]
  for (int64_t j = 0; j < J; ++j)
    addTrack(first + static_cast<int>(j), "rotation", toVector<float>(qt[j]), TINYGLTF_TYPE_VEC4,
             T);
  m.animations.push_back(anim);
}

}  // namespace

void writeGlb(const std::string& path, const std::vector<GlbBody>& bodies,
              const std::vector<GlbMesh>& meshes, double fps) {
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.asset.generator = "gamma (C++ GAMMA)";
  Packer pk(m);
  tinygltf::Node root;
  root.name = "world_z_up";
  const double s = std::sqrt(0.5);
  root.rotation = {-s, 0, 0, s};  // -90 deg about x: Z-up -> Y-up
  m.nodes.push_back(root);
  for (const auto& mesh : meshes) {
    GAMMA_CHECK(mesh.vertices.size() % 3 == 0 && mesh.faces.size() % 3 == 0, "writeGlb: mesh ",
                mesh.name, " is not a triangle mesh");
    tinygltf::Node n;
    n.name = mesh.name;
    n.mesh =
        addMesh(m, pk, mesh.vertices, mesh.faces, addMaterial(m, mesh.rgba, mesh.name), mesh.name);
    m.nodes.push_back(n);
    m.nodes[0].children.push_back(static_cast<int>(m.nodes.size()) - 1);
  }
  tinygltf::Scene scene;
  scene.nodes = {0};
  for (size_t i = 0; i < bodies.size(); ++i)
    addBody(m, pk, bodies[i], fps, 0, static_cast<int>(i), scene.nodes);
  m.scenes.push_back(scene);
  m.defaultScene = 0;

  tinygltf::TinyGLTF io;
  const std::string tmp = temporaryNameFor(path);
  if (!io.WriteGltfSceneToFile(&m, tmp, false, true, false, true))
    throw IoError(path + ": cannot write GLB");
  commitTemporary(tmp, path);
}

}  // namespace gm
