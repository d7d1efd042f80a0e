// Embree 3 on rays that carry their own intervals: the shadow rays of a render end at the
// light, which the ray files of ../shared/bench (origin and direction, t in [0, +inf)) cannot
// say. Written for `snell bench render --floor` (src/bench/floor.rs writes the files).
//
//   embree_bounded MESH.ply RAYS.rays8 THREADS REPS QUALITY API...
//
// MESH.ply: binary little-endian, `element vertex` float x, y, z, `element face` list uchar
// int (always 3). RAYS.rays8: float32 records [ox oy oz dx dy dz tnear tfar], 32 bytes a ray.
// QUALITY: medium or high (the BVH's build quality). API: o1, o4, o8, o16 (occlusion) or i1,
// i4, i8, i16 (closest hit), consecutive rays as packets of that width.
//
// Prints one line per API:
//   BOUNDED API THREADS NRAYS WALL_MRAYS_MEDIAN HITS
// with the median of REPS timed passes after one warm-up pass, the rays split into THREADS
// contiguous parts traced in parallel.
#include <embree3/rtcore.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

static void die(const std::string& m) {
  fprintf(stderr, "embree_bounded: %s\n", m.c_str());
  exit(1);
}

struct Mesh {
  std::vector<float> v;     // x y z per vertex
  std::vector<unsigned> f;  // three indices per face
};

static Mesh read_ply(const char* path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) die(std::string("cannot open ") + path);
  std::string line;
  size_t nv = 0, nf = 0;
  while (std::getline(in, line) && line != "end_header") {
    std::istringstream ss(line);
    std::string a, b;
    size_t n;
    if (ss >> a >> b >> n && a == "element") (b == "vertex" ? nv : nf) = n;
  }
  Mesh m;
  m.v.resize(nv * 3);
  in.read(reinterpret_cast<char*>(m.v.data()), nv * 12);
  m.f.resize(nf * 3);
  for (size_t i = 0; i < nf; i++) {
    unsigned char c = 0;
    in.read(reinterpret_cast<char*>(&c), 1);
    if (c != 3) die("faces must be triangles");
    in.read(reinterpret_cast<char*>(&m.f[i * 3]), 12);
  }
  if (!in) die(std::string("truncated ") + path);
  return m;
}

static std::vector<float> read_rays(const char* path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) die(std::string("cannot open ") + path);
  size_t bytes = in.tellg();
  if (bytes % 32) die("a ray file holds 32-byte records");
  std::vector<float> r(bytes / 4);
  in.seekg(0);
  in.read(reinterpret_cast<char*>(r.data()), bytes);
  return r;
}

// Traces rays [begin, end) with packets of width N (1: the one-ray API) and returns the
// number of rays that hit something.
template <int N>
static size_t trace(RTCScene scene, const float* rays, size_t begin, size_t end, bool occlusion) {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  size_t hits = 0;
  for (size_t i = begin; i < end; i += N) {
    size_t n = std::min<size_t>(N, end - i);
    if (N == 1) {
      const float* r = rays + i * 8;
      RTCRayHit rh;
      rh.ray.org_x = r[0]; rh.ray.org_y = r[1]; rh.ray.org_z = r[2];
      rh.ray.dir_x = r[3]; rh.ray.dir_y = r[4]; rh.ray.dir_z = r[5];
      rh.ray.tnear = r[6]; rh.ray.tfar = r[7];
      rh.ray.mask = 0xFFFFFFFFu; rh.ray.id = 0; rh.ray.flags = 0; rh.ray.time = 0.f;
      if (occlusion) {
        rtcOccluded1(scene, &ctx, &rh.ray);
        hits += rh.ray.tfar < 0.f;
      } else {
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(scene, &ctx, &rh);
        hits += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
      }
      continue;
    }
    alignas(64) int valid[16];
    alignas(64) RTCRayHitNt<N> rh;
    for (int k = 0; k < N; k++) {
      valid[k] = size_t(k) < n ? -1 : 0;
      const float* r = rays + (i + std::min<size_t>(k, n - 1)) * 8;
      rh.ray.org_x[k] = r[0]; rh.ray.org_y[k] = r[1]; rh.ray.org_z[k] = r[2];
      rh.ray.dir_x[k] = r[3]; rh.ray.dir_y[k] = r[4]; rh.ray.dir_z[k] = r[5];
      rh.ray.tnear[k] = r[6]; rh.ray.tfar[k] = r[7];
      rh.ray.mask[k] = 0xFFFFFFFFu; rh.ray.id[k] = 0; rh.ray.flags[k] = 0; rh.ray.time[k] = 0.f;
      rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
    }
    if (occlusion) {
      if (N == 4) rtcOccluded4(valid, scene, &ctx, reinterpret_cast<RTCRay4*>(&rh.ray));
      if (N == 8) rtcOccluded8(valid, scene, &ctx, reinterpret_cast<RTCRay8*>(&rh.ray));
      if (N == 16) rtcOccluded16(valid, scene, &ctx, reinterpret_cast<RTCRay16*>(&rh.ray));
      for (size_t k = 0; k < n; k++) hits += rh.ray.tfar[k] < 0.f;
    } else {
      if (N == 4) rtcIntersect4(valid, scene, &ctx, reinterpret_cast<RTCRayHit4*>(&rh));
      if (N == 8) rtcIntersect8(valid, scene, &ctx, reinterpret_cast<RTCRayHit8*>(&rh));
      if (N == 16) rtcIntersect16(valid, scene, &ctx, reinterpret_cast<RTCRayHit16*>(&rh));
      for (size_t k = 0; k < n; k++) hits += rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID;
    }
  }
  return hits;
}

using Kernel = size_t (*)(RTCScene, const float*, size_t, size_t, bool);

int main(int argc, char** argv) {
  if (argc < 7) die("usage: embree_bounded MESH.ply RAYS.rays8 THREADS REPS QUALITY API...");
  Mesh m = read_ply(argv[1]);
  std::vector<float> rays = read_rays(argv[2]);
  int threads = std::max(1, atoi(argv[3]));
  int reps = std::max(1, atoi(argv[4]));
  std::string quality = argv[5];
  size_t n = rays.size() / 8;

  RTCDevice dev = rtcNewDevice(nullptr);
  RTCScene scene = rtcNewScene(dev);
  rtcSetSceneBuildQuality(scene, quality == "high" ? RTC_BUILD_QUALITY_HIGH : RTC_BUILD_QUALITY_MEDIUM);
  RTCGeometry g = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_TRIANGLE);
  float* vb = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          12, m.v.size() / 3));
  std::memcpy(vb, m.v.data(), m.v.size() * 4);
  unsigned* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                12, m.f.size() / 3));
  std::memcpy(ib, m.f.data(), m.f.size() * 4);
  rtcCommitGeometry(g);
  rtcAttachGeometry(scene, g);
  rtcReleaseGeometry(g);
  rtcCommitScene(scene);

  for (int a = 6; a < argc; a++) {
    std::string api = argv[a];
    bool occlusion = api[0] == 'o';
    int width = atoi(api.c_str() + 1);
    Kernel k = width == 1 ? trace<1> : width == 4 ? trace<4> : width == 8 ? trace<8> : width == 16 ? trace<16> : nullptr;
    if (!k || (api[0] != 'o' && api[0] != 'i')) die("unknown API " + api);
    std::vector<double> rates;
    size_t hits = 0;
    for (int r = 0; r <= reps; r++) {
      std::vector<size_t> part(threads);
      auto start = std::chrono::steady_clock::now();
      std::vector<std::thread> pool;
      for (int t = 0; t < threads; t++) {
        // contiguous parts on packet boundaries
        size_t b = (n * t / threads) / 16 * 16, e = t + 1 == threads ? n : (n * (t + 1) / threads) / 16 * 16;
        pool.emplace_back([&, t, b, e] { part[t] = k(scene, rays.data(), b, e, occlusion); });
      }
      for (auto& th : pool) th.join();
      double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      hits = 0;
      for (size_t h : part) hits += h;
      if (r > 0) rates.push_back(n / s / 1e6);
    }
    std::sort(rates.begin(), rates.end());
    printf("BOUNDED\t%s\t%d\t%zu\t%.3f\t%zu\n", api.c_str(), threads, n, rates[rates.size() / 2], hits);
    fflush(stdout);
  }
  rtcReleaseScene(scene);
  rtcReleaseDevice(dev);
  return 0;
}
