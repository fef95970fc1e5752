#include "body/synth_body.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>

#include "body/synth_design.h"
#include "core/error.h"
#include "core/fs.h"

namespace gm {
namespace {

using synth::Design;
using synth::Part;
using synth::Tube;
using synth::Vec3;
constexpr int kJ = 55;

// Vertex-count resolution, identical for every gender and shape so that all
// bodies share one topology.
struct Topology {
  std::vector<int> around;                // ring size per tube
  std::vector<std::vector<int>> between;  // extra rings between control points
  int cap_rings = 2;
};

// Nominal ring size at resolution r; the mesh uses it clamped to a minimum.
double nominalRing(Part p, double r) {
  switch (p) {
    case Part::Torso:
      return 56 * r;
    case Part::Leg:
    case Part::Arm:
      return 32 * r;
    case Part::Foot:
      return 24 * r;
    case Part::Palm:
      return 20 * r;
    case Part::Jaw:
      return 14 * r;
    default:
      return 9 * r;  // fingers, eyes
  }
}

int ringSize(Part p, double r) {
  const int lo = p == Part::Torso ? 6
                 : (p == Part::Leg || p == Part::Arm || p == Part::Foot)
                     ? 5
                     : (p == Part::Palm || p == Part::Jaw ? 4 : 3);
  return std::max(lo, static_cast<int>(std::lround(nominalRing(p, r))));
}

Topology makeTopology(const Design& d, double r) {
  Topology t;
  t.cap_rings = r < 0.5 ? 1 : 2;
  for (const Tube& tube : d.tubes) {
    t.around.push_back(ringSize(tube.part, r));
    // Rings about as far apart along the tube as vertices are around it.
    const double nominal = std::max(1e-3, nominalRing(tube.part, r));
    std::vector<int> b;
    for (size_t i = 0; i + 1 < tube.cps.size(); ++i) {
      double dist = (tube.cps[i + 1].pos - tube.cps[i].pos).norm();
      double spacing = 2 * M_PI * 0.5 * (tube.cps[i].ru + tube.cps[i].rw) / nominal;
      b.push_back(std::max(0, static_cast<int>(std::floor(dist / spacing))));
    }
    t.between.push_back(b);
  }
  return t;
}

struct Mesh {
  std::vector<Vec3> v;
  std::vector<std::array<int32_t, 3>> f;
  std::vector<std::array<double, kJ>> w;        // dense per-vertex weights
  std::vector<std::vector<int>> joint_ring;     // per joint: vertices of its ring
  std::vector<std::pair<int, int>> tube_range;  // [first, last) vertex per tube
};

struct Ring {
  Vec3 c;
  double ru, rw;
  std::array<double, kJ> w;
  int joint;
};

Mesh generate(const Design& d, const Topology& topo) {
  Mesh m;
  m.joint_ring.resize(kJ);
  for (size_t ti = 0; ti < d.tubes.size(); ++ti) {
    const Tube& t = d.tubes[ti];
    const int M = topo.around[ti];
    const Vec3 u = t.u, w = t.axis.cross(t.u);  // u x w = axis: faces point outwards
    auto dense = [](const synth::Weights& ws) {
      std::array<double, kJ> a{};
      for (auto& p : ws) a[p.first] += p.second;
      return a;
    };
    std::vector<Ring> rings;
    auto capRings = [&](const synth::ControlPoint& c, double dir, double factor) {
      const double len = factor * 0.5 * (c.ru + c.rw);
      std::vector<Ring> out;
      static const double f2[] = {0.45, 0.8}, f1[] = {0.6};
      const double* fr = topo.cap_rings == 2 ? f2 : f1;
      for (int i = 0; i < topo.cap_rings; ++i) {
        double s = std::sqrt(1 - fr[i] * fr[i]);
        out.push_back({c.pos + dir * fr[i] * len * t.axis, c.ru * s, c.rw * s, dense(c.w), -1});
      }
      return std::make_pair(out, c.pos + dir * len * t.axis);
    };
    auto [start_caps, start_pole] = capRings(t.cps.front(), -1.0, t.cap0);
    auto [end_caps, end_pole] = capRings(t.cps.back(), 1.0, t.cap1);
    for (auto it = start_caps.rbegin(); it != start_caps.rend(); ++it) rings.push_back(*it);
    for (size_t i = 0; i < t.cps.size(); ++i) {
      const auto& c = t.cps[i];
      rings.push_back({c.pos, c.ru, c.rw, dense(c.w), c.joint});
      if (i + 1 == t.cps.size()) break;
      const auto& n = t.cps[i + 1];
      const int extra = topo.between[ti][i];
      auto wc = dense(c.w), wn = dense(n.w);
      for (int k = 1; k <= extra; ++k) {
        double s = static_cast<double>(k) / (extra + 1);
        std::array<double, kJ> wi;
        for (int j = 0; j < kJ; ++j) wi[j] = (1 - s) * wc[j] + s * wn[j];
        rings.push_back({(1 - s) * c.pos + s * n.pos, (1 - s) * c.ru + s * n.ru,
                         (1 - s) * c.rw + s * n.rw, wi, -1});
      }
    }
    for (auto& r : end_caps) rings.push_back(r);

    const int first = static_cast<int>(m.v.size());
    const int pole0 = first;
    m.v.push_back(start_pole);
    m.w.push_back(dense(t.cps.front().w));
    for (const Ring& r : rings) {
      const int base = static_cast<int>(m.v.size());
      for (int k = 0; k < M; ++k) {
        double th = 2 * M_PI * k / M;
        m.v.push_back(r.c + r.ru * std::cos(th) * u + r.rw * std::sin(th) * w);
        m.w.push_back(r.w);
        if (r.joint >= 0) m.joint_ring[r.joint].push_back(base + k);
      }
    }
    const int pole1 = static_cast<int>(m.v.size());
    m.v.push_back(end_pole);
    m.w.push_back(dense(t.cps.back().w));
    const int nr = static_cast<int>(rings.size());
    auto at = [&](int ring, int k) { return first + 1 + ring * M + (k % M); };
    for (int k = 0; k < M; ++k) m.f.push_back({pole0, at(0, k + 1), at(0, k)});
    for (int r = 0; r + 1 < nr; ++r)
      for (int k = 0; k < M; ++k) {
        m.f.push_back({at(r, k), at(r, k + 1), at(r + 1, k)});
        m.f.push_back({at(r, k + 1), at(r + 1, k + 1), at(r + 1, k)});
      }
    for (int k = 0; k < M; ++k) m.f.push_back({at(nr - 1, k), at(nr - 1, k + 1), pole1});
    m.tube_range.push_back({first, static_cast<int>(m.v.size())});
  }
  return m;
}

int64_t countVertices(const Design& d, const Topology& t) {
  int64_t n = 0;
  for (size_t i = 0; i < d.tubes.size(); ++i) {
    int64_t rings = static_cast<int64_t>(d.tubes[i].cps.size()) + 2 * t.cap_rings;
    for (int b : t.between[i]) rings += b;
    n += 2 + rings * t.around[i];
  }
  return n;
}

// Bisection on the resolution so that the male body has about `target` vertices
// (counted, not generated, so this is instant).
Topology topologyFor(int target) {
  const Design base = synth::maleDesign();
  double lo = 0.05, hi = 1.0;
  while (countVertices(base, makeTopology(base, hi)) < target) hi *= 1.5;
  Topology best = makeTopology(base, hi);
  int64_t best_err = std::abs(countVertices(base, best) - target);
  for (int it = 0; it < 50; ++it) {
    double mid = 0.5 * (lo + hi);
    Topology t = makeTopology(base, mid);
    int64_t n = countVertices(base, t);
    if (std::abs(n - target) < best_err) {
      best_err = std::abs(n - target);
      best = t;
    }
    (n < target ? lo : hi) = mid;
  }
  return best;
}

// Gender and seed as shape edits on the male layout.
Design designFor(Gender g, uint64_t seed) {
  Design male = synth::maleDesign();
  Design d = male;
  // Female: shorter, narrower shoulders, wider hips, deeper chest, lighter limbs.
  const double female[synth::kNumShapeComponents] = {-1.4, -0.4, 0.2, -1.3, 1.3,
                                                     -0.2, 0.0,  1.0, -0.3, -0.8};
  double scale = g == Gender::Female ? 1.0 : (g == Gender::Neutral ? 0.5 : 0.0);
  for (int k = 0; k < synth::kNumShapeComponents; ++k)
    if (scale * female[k] != 0) synth::applyEdit(d, male, k, scale * female[k]);
  if (seed != 0) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-0.3, 0.3);
    Design ref = d;
    for (int k = 0; k < synth::kNumShapeComponents; ++k) synth::applyEdit(d, ref, k, u(rng));
  }
  return d;
}

// Orthonormal 45x45 hand PCA basis: curl, spread and thumb first, then completed.
void handPca(int side, std::vector<float>& comps, std::vector<float>& mean) {
  // Flexion axis: fingers along +X (left) bend towards -Y (palm down).
  const double flex = side > 0 ? -1.0 : 1.0;
  std::vector<std::vector<double>> rows;
  auto unit = [](std::vector<double> v) {
    double n = 0;
    for (double x : v) n += x * x;
    n = std::sqrt(n);
    for (double& x : v) x /= n;
    return v;
  };
  std::vector<double> curl(45, 0), spread(45, 0), thumb(45, 0), index(45, 0), pinky(45, 0);
  for (int j = 0; j < 15; ++j) {
    if (j < 12)
      curl[3 * j + 2] = flex;
    else
      thumb[3 * j + 2] = flex;
    if (j < 3) index[3 * j + 2] = flex;
    if (j >= 6 && j < 9) pinky[3 * j + 2] = flex;
  }
  const double spread_sign[4] = {1.0, 0.3, -1.0, -0.4};  // index, middle, pinky, ring
  for (int f = 0; f < 4; ++f) spread[3 * (3 * f) + 1] = spread_sign[f] * flex;
  rows = {unit(curl), unit(spread), unit(thumb), unit(index), unit(pinky)};
  // Gram-Schmidt the rest from the identity basis.
  for (int e = 0; e < 45 && rows.size() < 45; ++e) {
    std::vector<double> v(45, 0);
    v[e] = 1;
    for (const auto& r : rows) {
      double d = 0;
      for (int i = 0; i < 45; ++i) d += v[i] * r[i];
      for (int i = 0; i < 45; ++i) v[i] -= d * r[i];
    }
    double n = 0;
    for (double x : v) n += x * x;
    if (n > 1e-6) rows.push_back(unit(v));
  }
  comps.clear();
  for (const auto& r : rows)
    for (double x : r) comps.push_back(static_cast<float>(x));
  mean.assign(45, 0.f);
  for (int j = 0; j < 12; ++j) mean[3 * j + 2] = static_cast<float>(0.15 * flex);
}

constexpr int64_t kStaticLmk = 51, kDynRows = 79, kDynCols = 17;

struct FaceLandmarks {
  std::vector<int64_t> static_faces, dynamic_faces;
  std::vector<float> static_bary, dynamic_bary;
};

// Face indices and barycentric coordinates on the head, in the shapes of the official
// SMPL-X files: the 51 static landmarks are the most frontal head faces (model space: Y up,
// facing +Z); the 79 x 17 dynamic contour landmarks walk around the head by azimuth, one
// row per head yaw bin. Head faces are those whose vertices all follow the head, jaw or eyes.
FaceLandmarks faceLandmarks(const Mesh& m) {
  auto dominant = [&](int v) {
    return static_cast<int>(std::max_element(m.w[v].begin(), m.w[v].end()) - m.w[v].begin());
  };
  auto onHead = [&](int v) {
    const int j = dominant(v);
    return j == 15 || j == 22 || j == 23 || j == 24;
  };
  std::vector<int64_t> head;
  double cx = 0, cz = 0;
  for (size_t f = 0; f < m.f.size(); ++f) {
    const auto& t = m.f[f];
    if (!onHead(t[0]) || !onHead(t[1]) || !onHead(t[2])) continue;
    head.push_back(static_cast<int64_t>(f));
    for (int k = 0; k < 3; ++k) cx += m.v[t[k]][0] / 3, cz += m.v[t[k]][2] / 3;
  }
  GAMMA_CHECK(!head.empty(), "synthetic body: no head faces for the landmarks");
  cx /= head.size(), cz /= head.size();
  auto centroid = [&](int64_t f, int c) {
    const auto& t = m.f[f];
    return (m.v[t[0]][c] + m.v[t[1]][c] + m.v[t[2]][c]) / 3;
  };
  FaceLandmarks l;
  std::vector<int64_t> front = head;
  std::stable_sort(front.begin(), front.end(),
                   [&](int64_t a, int64_t b) { return centroid(a, 2) > centroid(b, 2); });
  for (int64_t i = 0; i < kStaticLmk; ++i) l.static_faces.push_back(front[i % front.size()]);
  std::vector<int64_t> around = head;
  auto azimuth = [&](int64_t f) { return std::atan2(centroid(f, 0) - cx, centroid(f, 2) - cz); };
  std::stable_sort(around.begin(), around.end(),
                   [&](int64_t a, int64_t b) { return azimuth(a) < azimuth(b); });
  const int64_t H = static_cast<int64_t>(around.size());
  for (int64_t r = 0; r < kDynRows; ++r)
    for (int64_t c = 0; c < kDynCols; ++c)
      l.dynamic_faces.push_back(around[(c * H / kDynCols + r * H / (4 * kDynRows)) % H]);
  l.static_bary.assign(kStaticLmk * 3, 1.f / 3);
  l.dynamic_bary.assign(kDynRows * kDynCols * 3, 1.f / 3);
  return l;
}

std::vector<float> flatten(const std::vector<Vec3>& v) {
  std::vector<float> out;
  out.reserve(v.size() * 3);
  for (const auto& p : v)
    for (int c = 0; c < 3; ++c) out.push_back(static_cast<float>(p[c]));
  return out;
}

}  // namespace

const std::vector<std::string>& synthShapeComponentNames() {
  static const std::vector<std::string> names = {
      "stature",    "girth",        "leg length",  "shoulder width", "hip width",
      "arm length", "torso length", "chest depth", "head size",      "limb muscularity"};
  return names;
}

SynthBody makeSynthBody(Gender g, const SynthBodyOptions& opts) {
  GAMMA_CHECK(opts.target_vertices >= 500 && opts.target_vertices <= 200000,
              "synthetic body: --vertices must be in [500, 200000], got ", opts.target_vertices);
  const Topology topo = topologyFor(opts.target_vertices);
  const Design d = designFor(g, opts.seed);
  const Mesh m = generate(d, topo);
  const int64_t V = static_cast<int64_t>(m.v.size());

  // Shape components: exact differences, since the mesh is linear in the design.
  constexpr int kShape = synth::kNumShapeComponents, kExpr = 10;
  std::vector<float> shapedirs(V * 3 * (kShape + kExpr), 0.f);
  for (int k = 0; k < kShape; ++k) {
    Design e = d;
    synth::applyEdit(e, d, k, 1.0);
    const Mesh me = generate(e, topo);
    for (int64_t i = 0; i < V; ++i)
      for (int c = 0; c < 3; ++c)
        shapedirs[(i * 3 + c) * (kShape + kExpr) + k] = static_cast<float>(me.v[i][c] - m.v[i][c]);
  }
  std::vector<float> jreg(kJ * V, 0.f), weights(V * kJ, 0.f);
  for (int j = 0; j < kJ; ++j) {
    GAMMA_CHECK(!m.joint_ring[j].empty(), "synthetic body: joint ", j, " has no ring");
    for (int vi : m.joint_ring[j])
      jreg[j * V + vi] = 1.0f / static_cast<float>(m.joint_ring[j].size());
  }
  for (int64_t i = 0; i < V; ++i) {
    double s = 0;
    for (int j = 0; j < kJ; ++j) s += m.w[i][j];
    for (int j = 0; j < kJ; ++j) weights[i * kJ + j] = static_cast<float>(m.w[i][j] / s);
  }
  std::vector<int32_t> faces;
  for (const auto& f : m.f) faces.insert(faces.end(), f.begin(), f.end());
  const int64_t parents[kJ] = {-1, 0,  0,  0,  1,  2,  3,  4,  5,  6,  7,  8,  9,  9,
                               9,  12, 13, 14, 16, 17, 18, 19, 15, 15, 15, 20, 25, 26,
                               20, 28, 29, 20, 31, 32, 20, 34, 35, 20, 37, 38, 21, 40,
                               41, 21, 43, 44, 21, 46, 47, 21, 49, 50, 21, 52, 53};
  std::vector<int64_t> kintree(2 * kJ);
  for (int j = 0; j < kJ; ++j) {
    kintree[j] = parents[j];
    kintree[kJ + j] = j;
  }
  std::vector<float> cl, ml, cr, mr;
  handPca(+1, cl, ml);
  handPca(-1, cr, mr);
  const FaceLandmarks lmk = faceLandmarks(m);

  SynthBody out;
  out.num_vertices = V;
  auto& a = out.arrays;
  a["v_template"] = NpyArray::fromFloats(flatten(m.v), {V, 3});
  a["f"] = NpyArray::fromInt32s(faces, {static_cast<int64_t>(m.f.size()), 3});
  a["shapedirs"] = NpyArray::fromFloats(shapedirs, {V, 3, kShape + kExpr});
  a["posedirs"] = NpyArray::fromFloats(std::vector<float>(V * 3 * 486, 0.f), {V, 3, 486});
  a["J_regressor"] = NpyArray::fromFloats(jreg, {kJ, V});
  a["weights"] = NpyArray::fromFloats(weights, {V, kJ});
  a["kintree_table"] = NpyArray::fromInt64s(kintree, {2, kJ});
  a["hands_componentsl"] = NpyArray::fromFloats(cl, {45, 45});
  a["hands_componentsr"] = NpyArray::fromFloats(cr, {45, 45});
  a["hands_meanl"] = NpyArray::fromFloats(ml, {45});
  a["hands_meanr"] = NpyArray::fromFloats(mr, {45});
  // The landmark arrays the reference `smplx` package requires (SMPL-X's FLAME-style
  // face landmarks): 51 static ones, 79 x 17 dynamic contour ones.
  a["lmk_faces_idx"] = NpyArray::fromInt64s(lmk.static_faces, {kStaticLmk});
  a["lmk_bary_coords"] = NpyArray::fromFloats(lmk.static_bary, {kStaticLmk, 3});
  a["dynamic_lmk_faces_idx"] = NpyArray::fromInt64s(lmk.dynamic_faces, {kDynRows, kDynCols});
  a["dynamic_lmk_bary_coords"] = NpyArray::fromFloats(lmk.dynamic_bary, {kDynRows, kDynCols, 3});
  return out;
}

MarkerSet synthMarkerSet(const SynthBodyOptions& opts) {
  const Topology topo = topologyFor(opts.target_vertices);
  const Design d = designFor(Gender::Neutral, opts.seed);
  const Mesh m = generate(d, topo);
  // Tube order in maleDesign(): torso, leg, foot, arm, palm, 4 fingers, thumb, jaw, eye
  // (left/centre), then the mirrored right tubes in the same order.
  enum { kTorso = 0, kLeg = 1, kFoot = 2, kArm = 3, kPalm = 4, kThumb = 9 };
  const int right_offset = 11;  // tube index of the first mirrored (right leg) tube, minus 1
  struct Place {
    const char* name;
    int tube;  // left/centre tube index
    Vec3 p;    // target point on the left (or centre) side, male layout
  };
  // SSM2 names at the same anatomical places (left side given; R* mirrored).
  static const std::vector<Place> left = {
      {"ANK", kLeg, {0.14, -1.22, -0.03}},     {"FWT", kTorso, {0.11, -0.30, 0.10}},
      {"BAK", kTorso, {0.09, 0.05, -0.12}},    {"BCEP", kArm, {0.30, 0.12, 0.05}},
      {"BSH", kArm, {0.13, 0.12, -0.07}},      {"BUM", kTorso, {0.08, -0.42, -0.12}},
      {"BUST", kTorso, {0.09, 0.05, 0.12}},    {"CHEECK", kTorso, {0.05, 0.29, 0.10}},
      {"ELB", kArm, {0.43, 0.12, -0.07}},      {"ELBIN", kArm, {0.43, 0.12, 0.04}},
      {"FIN", kPalm, {0.77, 0.14, 0.01}},      {"FRM2", kArm, {0.56, 0.16, -0.02}},
      {"FRM2IN", kArm, {0.56, 0.08, -0.02}},   {"FTHI", kLeg, {0.09, -0.55, 0.09}},
      {"FTHIIN", kLeg, {0.04, -0.62, 0.06}},   {"HEE", kFoot, {0.10, -1.29, -0.11}},
      {"IWR", kArm, {0.68, 0.12, 0.03}},       {"KNE", kLeg, {0.15, -0.83, 0.01}},
      {"KNI", kLeg, {0.045, -0.83, 0.0}},      {"MT1", kFoot, {0.07, -1.29, 0.10}},
      {"MT5", kFoot, {0.155, -1.29, 0.08}},    {"NWST", kTorso, {0.14, -0.18, 0.04}},
      {"OWR", kArm, {0.68, 0.12, -0.05}},      {"BWT", kTorso, {0.09, -0.30, -0.11}},
      {"RSTBEEF", kFoot, {0.14, -1.30, 0.02}}, {"SHO", kArm, {0.18, 0.17, -0.02}},
      {"THI", kLeg, {0.18, -0.62, 0.0}},       {"THMB", kThumb, {0.72, 0.11, 0.05}},
      {"TIB", kLeg, {0.10, -1.0, 0.05}},       {"TOE", kFoot, {0.11, -1.29, 0.19}},
      {"FHD", kTorso, {0.04, 0.38, 0.10}},     {"BHD", kTorso, {0.04, 0.37, -0.08}},
      {"BUSTLO", kTorso, {0.09, 0.0, 0.12}}};
  static const std::vector<Place> centre = {{"C7", kTorso, {0, 0.14, -0.10}},
                                            {"CLAV", kTorso, {0, 0.12, 0.10}},
                                            {"MBLLY", kTorso, {0, -0.2, 0.12}},
                                            {"STRN", kTorso, {0, 0.03, 0.13}},
                                            {"T8", kTorso, {0, 0.0, -0.12}}};
  // Nearest vertex of the tube not taken by an earlier marker (coarse meshes would
  // otherwise give two markers one vertex).
  std::vector<bool> taken(m.v.size(), false);
  auto nearest = [&](int tube, const Vec3& p) {
    auto [b, e] = m.tube_range[tube];
    int best = -1;
    for (int i = b; i < e; ++i)
      if (!taken[i] && (best < 0 || (m.v[i] - p).squaredNorm() < (m.v[best] - p).squaredNorm()))
        best = i;
    GAMMA_CHECK(best >= 0, "synthetic markers: no free vertex on tube ", tube);
    taken[best] = true;
    return static_cast<int64_t>(best);
  };
  auto find = [&](const std::string& name) -> int64_t {
    for (const auto& c : centre)
      if (name == c.name) return nearest(c.tube, c.p);
    const bool is_right = name[0] == 'R';
    const std::string rest = name.substr(1);
    for (const auto& l : left)
      if (rest == l.name) {
        int tube = l.tube;
        Vec3 p = l.p;
        if (is_right) {
          if (tube != kTorso) tube += right_offset;
          p.x() = -p.x();
        }
        return nearest(tube, p);
      }
    throw CheckError("synthetic markers: no placement for '" + name + "'");
  };
  static const char* ssm2[] = {
      "C7",    "CLAV",     "LANK",  "LFWT",   "LBAK",    "LBCEP", "LBSH",    "LBUM",
      "LBUST", "LCHEECK",  "LELB",  "LELBIN", "LFIN",    "LFRM2", "LFTHI",   "LFTHIIN",
      "LHEE",  "LIWR",     "LKNE",  "LKNI",   "LMT1",    "LMT5",  "LNWST",   "LOWR",
      "LBWT",  "LRSTBEEF", "LSHO",  "LTHI",   "LTHMB",   "LTIB",  "LTOE",    "MBLLY",
      "RANK",  "RFWT",     "RBAK",  "RBCEP",  "RBSH",    "RBUM",  "RBUSTLO", "RCHEECK",
      "RELB",  "RELBIN",   "RFIN",  "RFRM2",  "RFRM2IN", "RFTHI", "RFTHIIN", "RHEE",
      "RKNE",  "RKNI",     "RMT1",  "RMT5",   "RNWST",   "ROWR",  "RBWT",    "RRSTBEEF",
      "RSHO",  "RTHI",     "RTHMB", "RTIB",   "RTOE",    "STRN",  "T8",      "LFHD",
      "LBHD",  "RFHD",     "RBHD"};
  MarkerSet ms;
  for (const char* n : ssm2) {
    ms.names.push_back(n);
    ms.vertex_ids.push_back(find(n));
  }
  return ms;
}

void writeSynthBody(const std::string& dir, const SynthBodyOptions& opts) {
  ensureDirectory(dir);
  for (Gender g : {Gender::Male, Gender::Female, Gender::Neutral}) {
    SynthBody b = makeSynthBody(g, opts);
    writeNpz((std::filesystem::path(dir) / bodyModelFileName(g)).string(), b.arrays, true);
  }
  saveMarkerSet((std::filesystem::path(dir) / "markers_ssm2_67.json").string(),
                synthMarkerSet(opts));
}

}  // namespace gm
