#include "scene/navmesh.h"

#include <DetourAlloc.h>
#include <DetourCommon.h>
#include <DetourNavMesh.h>
#include <DetourNavMeshBuilder.h>
#include <DetourNavMeshQuery.h>
#include <Recast.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>

#include "core/error.h"
#include "core/fs.h"
#include "scene/scene_mesh.h"

namespace gm {

namespace {

void toRc(const float* w, float* r) {
  toDetour(w, r);
}
void fromRc(const float* r, float* w) {
  fromDetour(r, w);
}

constexpr char kMagic[8] = {'G', 'M', 'N', 'A', 'V', '0', '0', '1'};
constexpr unsigned short kWalkable = 1;
thread_local std::mt19937_64* g_rng = nullptr;
float frand() {
  return std::uniform_real_distribution<float>(0.f, 1.f)(*g_rng);
}

// Detour trusts a tile's counts and indices (it reads them as offsets without a check), so
// a saved tile is checked against the layout dtNavMesh::addTile reads before Detour sees
// it: sizes that add up to the data, and every vertex, neighbour, detail and tree index
// in range. gamma's tiles hold no off-mesh connections. Returns "" or what is wrong.
std::string tileProblem(const unsigned char* data, int size) {
  if (size < static_cast<int>(sizeof(dtMeshHeader))) return "shorter than a tile header";
  dtMeshHeader h;
  std::memcpy(&h, data, sizeof(h));
  if (h.magic != DT_NAVMESH_MAGIC || h.version != DT_NAVMESH_VERSION)
    return "not a Detour tile of version " + std::to_string(DT_NAVMESH_VERSION);
  const int counts[] = {h.polyCount,       h.vertCount,      h.maxLinkCount, h.detailMeshCount,
                        h.detailVertCount, h.detailTriCount, h.bvNodeCount};
  for (int c : counts)
    if (c < 0 || c > (1 << 24)) return "a count out of range";
  if (h.polyCount < 1 || h.vertCount < 3 || h.maxLinkCount < 1) return "an empty tile";
  if (h.offMeshConCount != 0 || h.offMeshBase != h.polyCount)
    return "off-mesh connections (gamma writes none)";
  if (h.detailMeshCount != h.polyCount) return "not one detail mesh per polygon";
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(h.bmin[k]) || !std::isfinite(h.bmax[k]) || !(h.bmax[k] >= h.bmin[k]) ||
        h.bmax[k] - h.bmin[k] > 1e6f)
      return "bounds that are not finite and ordered";
  if (!(h.bmax[0] > h.bmin[0]) || !(h.bmax[2] > h.bmin[2])) return "a tile of no area";
  if (!std::isfinite(h.bvQuantFactor) || h.bvQuantFactor <= 0) return "a bad tree quantisation";
  // The layout of dtNavMesh::addTile (counts are at most 2^24, so every part fits an int).
  auto part = [](size_t item, int count) { return dtAlign4(static_cast<int>(item) * count); };
  const int64_t header = part(sizeof(dtMeshHeader), 1), verts = part(12, h.vertCount),
                polys = part(sizeof(dtPoly), h.polyCount),
                links = part(sizeof(dtLink), h.maxLinkCount),
                dmeshes = part(sizeof(dtPolyDetail), h.detailMeshCount),
                dverts = part(12, h.detailVertCount), dtris = part(4, h.detailTriCount),
                bv = part(sizeof(dtBVNode), h.bvNodeCount);
  if (header + verts + polys + links + dmeshes + dverts + dtris + bv != size)
    return "sizes that do not add up to the " + std::to_string(size) + " bytes of data";
  const unsigned char* p = data + header + verts;
  for (int i = 0; i < h.polyCount; ++i) {
    dtPoly poly;
    std::memcpy(&poly, p + i * sizeof(dtPoly), sizeof(poly));
    if (poly.vertCount < 3 || poly.vertCount > DT_VERTS_PER_POLYGON ||
        poly.getType() != DT_POLYTYPE_GROUND)
      return "polygon " + std::to_string(i) + " has a bad vertex count or type";
    for (int j = 0; j < poly.vertCount; ++j) {
      if (poly.verts[j] >= h.vertCount)
        return "polygon " + std::to_string(i) + " names a missing vertex";
      const unsigned short n = poly.neis[j];
      if (n && !(n & DT_EXT_LINK) && n - 1 >= h.polyCount)
        return "polygon " + std::to_string(i) + " names a missing neighbour";
    }
  }
  p = data + header + verts + polys + links;
  const unsigned char* tris = data + header + verts + polys + links + dmeshes + dverts;
  for (int i = 0; i < h.detailMeshCount; ++i) {
    dtPolyDetail d;
    std::memcpy(&d, p + i * sizeof(dtPolyDetail), sizeof(d));
    dtPoly poly;
    std::memcpy(&poly, data + header + verts + i * sizeof(dtPoly), sizeof(poly));
    if (int64_t{d.vertBase} + d.vertCount > h.detailVertCount ||
        int64_t{d.triBase} + d.triCount > h.detailTriCount)
      return "detail mesh " + std::to_string(i) + " reaches past the detail data";
    for (int t = 0; t < d.triCount; ++t)
      for (int k = 0; k < 3; ++k)
        if (tris[4 * (int64_t{d.triBase} + t) + k] >= poly.vertCount + d.vertCount)
          return "detail mesh " + std::to_string(i) + " names a missing vertex";
  }
  p = data + header + verts + polys + links + dmeshes + dverts + dtris;
  for (int i = 0; i < h.bvNodeCount; ++i) {
    dtBVNode n;
    std::memcpy(&n, p + i * sizeof(dtBVNode), sizeof(n));
    if (n.i >= h.polyCount || n.i < -h.bvNodeCount)
      return "tree node " + std::to_string(i) + " names a missing polygon";
  }
  return "";
}
}  // namespace

void toDetour(const float* w, float* r) {
  r[0] = w[0];
  r[1] = w[2];
  r[2] = -w[1];
}
void fromDetour(const float* r, float* w) {
  w[0] = r[0];
  w[1] = -r[2];
  w[2] = r[1];
}

struct NavMesh::Impl {
  dtNavMesh* mesh = nullptr;
  dtNavMeshQuery* query = nullptr;
  std::vector<unsigned char> data;  // a copy for save()
  dtQueryFilter filter;
  ~Impl() {
    if (query) dtFreeNavMeshQuery(query);
    if (mesh) dtFreeNavMesh(mesh);
  }
};

const char* pathStatusName(PathStatus s) {
  return s == PathStatus::Ok ? "ok" : s == PathStatus::Partial ? "partial" : "no path";
}

double NavPath::length() const {
  double l = 0;
  for (size_t i = 3; i + 2 < points.size(); i += 3)
    l += std::sqrt(std::pow(points[i] - points[i - 3], 2) +
                   std::pow(points[i + 1] - points[i - 2], 2) +
                   std::pow(points[i + 2] - points[i - 1], 2));
  return l;
}

dtNavMesh* NavMesh::detour() const {
  return impl_->mesh;
}

NavMesh::NavMesh() : impl_(std::make_unique<Impl>()) {}
NavMesh::NavMesh(NavMesh&&) noexcept = default;
NavMesh& NavMesh::operator=(NavMesh&&) noexcept = default;
NavMesh::~NavMesh() = default;

void NavMesh::initFromData(unsigned char* data, int size) {
  impl_->data.assign(data, data + size);
  impl_->mesh = dtAllocNavMesh();
  // The navmesh frees `data` with the tile (DT_TILE_FREE_DATA).
  if (!impl_->mesh || dtStatusFailed(impl_->mesh->init(data, size, DT_TILE_FREE_DATA))) {
    dtFree(data);
    throw IoError("navmesh: Detour could not initialise the baked data");
  }
  impl_->query = dtAllocNavMeshQuery();
  if (!impl_->query || dtStatusFailed(impl_->query->init(impl_->mesh, 4096)))
    throw IoError("navmesh: Detour could not create a query");
  impl_->filter.setIncludeFlags(0xffff);
  impl_->filter.setExcludeFlags(0);
  min_height_ = 1e30;
  for (const auto& o : polygonOutlines())
    for (size_t i = 2; i < o.size(); i += 3) min_height_ = std::min<double>(min_height_, o[i]);
}

NavMesh NavMesh::bake(const SceneMesh& scene, const NavmeshConfig& c) {
  const auto t0 = std::chrono::steady_clock::now();
  validateScene(scene);
  const int nv = static_cast<int>(scene.vertices.size() / 3);
  const int nt = static_cast<int>(scene.triangles.size() / 3);
  std::vector<float> v(scene.vertices.size());
  for (int i = 0; i < nv; ++i) toRc(&scene.vertices[3 * i], &v[3 * i]);
  rcConfig cfg;
  std::memset(&cfg, 0, sizeof(cfg));
  cfg.cs = static_cast<float>(c.cell_size);
  cfg.ch = static_cast<float>(c.cell_height);
  cfg.walkableSlopeAngle = static_cast<float>(c.max_slope);
  cfg.walkableHeight = static_cast<int>(std::ceil(c.agent_height / c.cell_height));
  cfg.walkableClimb = static_cast<int>(std::floor(c.max_climb / c.cell_height));
  cfg.walkableRadius = static_cast<int>(std::ceil(c.agent_radius / c.cell_size));
  cfg.maxEdgeLen = static_cast<int>(12 / c.cell_size);
  cfg.maxSimplificationError = 1.3f;
  cfg.minRegionArea = static_cast<int>(c.min_region / (c.cell_size * c.cell_size));
  cfg.mergeRegionArea = static_cast<int>(20 / (c.cell_size * c.cell_size) / 10);
  cfg.maxVertsPerPoly = 6;
  cfg.detailSampleDist = static_cast<float>(6 * c.cell_size);
  cfg.detailSampleMaxError = static_cast<float>(c.cell_height);
  rcCalcBounds(v.data(), nv, cfg.bmin, cfg.bmax);
  rcCalcGridSize(cfg.bmin, cfg.bmax, cfg.cs, &cfg.width, &cfg.height);
  if (static_cast<int64_t>(cfg.width) * cfg.height > 400000000LL)
    throw ConfigError("key 'scene.bake.cell_size': " + scene.source + " needs a " +
                      std::to_string(cfg.width) + " x " + std::to_string(cfg.height) +
                      " grid at this cell size; use larger cells");

  rcContext ctx(false);
  auto fail = [&](const char* what) {
    throw IoError(scene.source + ": navmesh bake failed at " + what);
  };
  std::unique_ptr<rcHeightfield, void (*)(rcHeightfield*)> hf(rcAllocHeightfield(),
                                                              rcFreeHeightField);
  if (!rcCreateHeightfield(&ctx, *hf, cfg.width, cfg.height, cfg.bmin, cfg.bmax, cfg.cs, cfg.ch))
    fail("heightfield");
  std::vector<unsigned char> areas(nt, 0);
  rcMarkWalkableTriangles(&ctx, cfg.walkableSlopeAngle, v.data(), nv, scene.triangles.data(), nt,
                          areas.data());
  if (!rcRasterizeTriangles(&ctx, v.data(), nv, scene.triangles.data(), areas.data(), nt, *hf,
                            cfg.walkableClimb))
    fail("rasterization");
  rcFilterLowHangingWalkableObstacles(&ctx, cfg.walkableClimb, *hf);
  rcFilterLedgeSpans(&ctx, cfg.walkableHeight, cfg.walkableClimb, *hf);
  rcFilterWalkableLowHeightSpans(&ctx, cfg.walkableHeight, *hf);
  std::unique_ptr<rcCompactHeightfield, void (*)(rcCompactHeightfield*)> chf(
      rcAllocCompactHeightfield(), rcFreeCompactHeightfield);
  if (!rcBuildCompactHeightfield(&ctx, cfg.walkableHeight, cfg.walkableClimb, *hf, *chf))
    fail("compact heightfield");
  if (!rcErodeWalkableArea(&ctx, cfg.walkableRadius, *chf)) fail("erosion");
  if (!rcBuildDistanceField(&ctx, *chf)) fail("distance field");
  if (!rcBuildRegions(&ctx, *chf, 0, cfg.minRegionArea, cfg.mergeRegionArea)) fail("regions");
  std::unique_ptr<rcContourSet, void (*)(rcContourSet*)> cset(rcAllocContourSet(),
                                                              rcFreeContourSet);
  if (!rcBuildContours(&ctx, *chf, cfg.maxSimplificationError, cfg.maxEdgeLen, *cset))
    fail("contours");
  std::unique_ptr<rcPolyMesh, void (*)(rcPolyMesh*)> pm(rcAllocPolyMesh(), rcFreePolyMesh);
  if (!rcBuildPolyMesh(&ctx, *cset, cfg.maxVertsPerPoly, *pm)) fail("polygon mesh");
  std::unique_ptr<rcPolyMeshDetail, void (*)(rcPolyMeshDetail*)> dm(rcAllocPolyMeshDetail(),
                                                                    rcFreePolyMeshDetail);
  if (!rcBuildPolyMeshDetail(&ctx, *pm, *chf, cfg.detailSampleDist, cfg.detailSampleMaxError, *dm))
    fail("detail mesh");
  if (pm->npolys == 0)
    throw IoError(scene.source +
                  ": navmesh is empty: no walkable area left (floor too small for the agent "
                  "radius, or too steep / too low headroom)");
  for (int i = 0; i < pm->npolys; ++i) pm->flags[i] = kWalkable;

  dtNavMeshCreateParams p;
  std::memset(&p, 0, sizeof(p));
  p.verts = pm->verts;
  p.vertCount = pm->nverts;
  p.polys = pm->polys;
  p.polyAreas = pm->areas;
  p.polyFlags = pm->flags;
  p.polyCount = pm->npolys;
  p.nvp = pm->nvp;
  p.detailMeshes = dm->meshes;
  p.detailVerts = dm->verts;
  p.detailVertsCount = dm->nverts;
  p.detailTris = dm->tris;
  p.detailTriCount = dm->ntris;
  p.walkableHeight = static_cast<float>(c.agent_height);
  p.walkableRadius = static_cast<float>(c.agent_radius);
  p.walkableClimb = static_cast<float>(c.max_climb);
  rcVcopy(p.bmin, pm->bmin);
  rcVcopy(p.bmax, pm->bmax);
  p.cs = cfg.cs;
  p.ch = cfg.ch;
  p.buildBvTree = true;
  unsigned char* data = nullptr;
  int size = 0;
  if (!dtCreateNavMeshData(&p, &data, &size)) fail("Detour data");
  NavMesh n;
  n.initFromData(data, size);
  n.bake_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return n;
}

void NavMesh::save(const std::string& path) const {
  std::string s(kMagic, sizeof(kMagic));
  const int32_t n = static_cast<int32_t>(impl_->data.size());
  s.append(reinterpret_cast<const char*>(&n), sizeof(n));
  s.append(reinterpret_cast<const char*>(impl_->data.data()), impl_->data.size());
  writeFileAtomic(path, s);
}

NavMesh NavMesh::load(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw IoError(path + ": navmesh file not found");
  char magic[sizeof(kMagic)];
  int32_t n = 0;
  f.read(magic, sizeof(magic));
  f.read(reinterpret_cast<char*>(&n), sizeof(n));
  if (!f || std::memcmp(magic, kMagic, sizeof(kMagic)) != 0 || n <= 0 || n > (1 << 30))
    throw IoError(path + ": not a gamma navmesh file (expected header GMNAV001)");
  const std::streamoff start = f.tellg();
  f.seekg(0, std::ios::end);
  const int64_t tile_bytes = static_cast<int64_t>(f.tellg() - start);
  if (tile_bytes != n)
    throw IoError(path + ": navmesh file holds " + std::to_string(tile_bytes) +
                  " bytes of tile data, its header says " + std::to_string(n));
  f.seekg(start);
  auto* data = static_cast<unsigned char*>(dtAlloc(n, DT_ALLOC_PERM));
  f.read(reinterpret_cast<char*>(data), n);
  if (!f) {
    dtFree(data);
    throw IoError(path + ": navmesh file is truncated");
  }
  if (const std::string problem = tileProblem(data, n); !problem.empty()) {
    dtFree(data);
    throw IoError(path + ": damaged navmesh tile: " + problem);
  }
  NavMesh m;
  try {
    m.initFromData(data, n);
  } catch (const IoError& e) {
    throw IoError(path + ": " + e.what());
  }
  return m;
}

NavPath NavMesh::findPath(const float start[3], const float goal[3]) const {
  NavPath out;
  float s[3], g[3], ext[3] = {0.5f, 2.0f, 0.5f};
  toRc(start, s);
  toRc(goal, g);
  dtPolyRef sr = 0, gr = 0;
  float sn[3], gn[3];
  impl_->query->findNearestPoly(s, ext, &impl_->filter, &sr, sn);
  impl_->query->findNearestPoly(g, ext, &impl_->filter, &gr, gn);
  if (!sr || !gr) {
    out.message = !sr ? "start is not on the navmesh" : "goal is not on the navmesh";
    return out;
  }
  constexpr int kMax = 2048;
  std::vector<dtPolyRef> polys(kMax);
  int np = 0;
  const dtStatus st =
      impl_->query->findPath(sr, gr, sn, gn, &impl_->filter, polys.data(), &np, kMax);
  if (dtStatusFailed(st) || np == 0) {
    out.message = "Detour found no path";
    return out;
  }
  float end[3];
  rcVcopy(end, gn);
  const bool partial = polys[np - 1] != gr || dtStatusDetail(st, DT_PARTIAL_RESULT);
  if (partial) impl_->query->closestPointOnPoly(polys[np - 1], gn, end, nullptr);
  std::vector<float> pts(3 * kMax);
  int ns = 0;
  impl_->query->findStraightPath(sn, end, polys.data(), np, pts.data(), nullptr, nullptr, &ns,
                                 kMax);
  for (int i = 0; i < ns; ++i) {
    float w[3];
    fromRc(&pts[3 * i], w);
    out.points.insert(out.points.end(), w, w + 3);
  }
  out.status = partial ? PathStatus::Partial : PathStatus::Ok;
  if (partial) out.message = "the goal is not reachable; the path ends at the closest point";
  return out;
}

bool NavMesh::randomPoint(std::mt19937_64& rng, float out[3], double max_height) const {
  g_rng = &rng;
  for (int tries = 0; tries < 1000; ++tries) {
    dtPolyRef ref = 0;
    float p[3];
    if (dtStatusFailed(impl_->query->findRandomPoint(&impl_->filter, frand, &ref, p)) || !ref)
      continue;
    fromRc(p, out);
    if (out[2] <= min_height_ + max_height) return true;
  }
  return false;
}

bool NavMesh::heightAt(float x, float y, float* z, float tol) const {
  const float w[3] = {x, y, static_cast<float>(min_height_) + 0.3f};
  float r[3], ext[3] = {tol, 3.0f, tol}, nearest[3];
  toRc(w, r);
  dtPolyRef ref = 0;
  impl_->query->findNearestPoly(r, ext, &impl_->filter, &ref, nearest);
  if (!ref) return false;
  if (std::abs(nearest[0] - r[0]) > tol || std::abs(nearest[2] - r[2]) > tol) return false;
  float h = nearest[1];
  impl_->query->getPolyHeight(ref, nearest, &h);
  *z = h;
  return true;
}

float NavMesh::distanceOff(float x, float y, float far) const {
  const float w[3] = {x, y, static_cast<float>(min_height_) + 0.3f};
  float r[3], ext[3] = {2.f, 3.f, 2.f}, nearest[3];
  toRc(w, r);
  dtPolyRef ref = 0;
  impl_->query->findNearestPoly(r, ext, &impl_->filter, &ref, nearest);
  if (!ref) return far;
  return std::hypot(nearest[0] - r[0], nearest[2] - r[2]);
}

bool NavMesh::lineOfWalk(const float from[3], const float to[3]) const {
  float s[3], g[3], ext[3] = {1.f, 2.f, 1.f}, sn[3];
  toRc(from, s);
  toRc(to, g);
  dtPolyRef sr = 0;
  impl_->query->findNearestPoly(s, ext, &impl_->filter, &sr, sn);
  if (!sr) return false;
  g[1] = sn[1];
  float t = 0, normal[3];
  dtPolyRef polys[256];
  int np = 0;
  if (dtStatusFailed(impl_->query->raycast(sr, sn, g, &impl_->filter, &t, normal, polys, &np, 256)))
    return false;
  return t >= 1.f;  // FLT_MAX when the ray reaches `to`
}

bool NavMesh::bakedFor(const NavmeshConfig& c) const {
  const dtNavMesh* m = impl_->mesh;
  for (int i = 0; i < m->getMaxTiles(); ++i) {
    const dtMeshTile* t = m->getTile(i);
    if (!t || !t->header) continue;
    const dtMeshHeader& h = *t->header;
    return std::abs(h.walkableRadius - c.agent_radius) < 1e-4 &&
           std::abs(h.walkableHeight - c.agent_height) < 1e-4 &&
           std::abs(h.walkableClimb - c.max_climb) < 1e-4;
  }
  return false;
}

int NavMesh::numPolygons() const {
  const dtNavMesh* m = impl_->mesh;
  int n = 0;
  for (int i = 0; i < m->getMaxTiles(); ++i) {
    const dtMeshTile* t = m->getTile(i);
    if (t && t->header) n += t->header->polyCount;
  }
  return n;
}

std::vector<std::vector<float>> NavMesh::polygonOutlines() const {
  std::vector<std::vector<float>> out;
  const dtNavMesh* m = impl_->mesh;
  for (int i = 0; i < m->getMaxTiles(); ++i) {
    const dtMeshTile* t = m->getTile(i);
    if (!t || !t->header) continue;
    for (int p = 0; p < t->header->polyCount; ++p) {
      const dtPoly& poly = t->polys[p];
      std::vector<float> loop;
      for (int k = 0; k < poly.vertCount; ++k) {
        float w[3];
        fromRc(&t->verts[3 * poly.verts[k]], w);
        loop.insert(loop.end(), w, w + 3);
      }
      out.push_back(loop);
    }
  }
  return out;
}

}  // namespace gm
