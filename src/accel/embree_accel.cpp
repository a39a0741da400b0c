#include "accel/embree_accel.h"

#include <embree3/rtcore.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace whitted {

namespace {

constexpr unsigned kTriangleGeom = 0, kSphereGeom = 1, kQuadricGeom = 2;

std::atomic<int64_t> g_device_bytes{0};

bool track_memory(void*, ssize_t bytes, bool) {
  g_device_bytes += bytes;
  return true;
}

void check(RTCDevice device, const char* what) {
  RTCError e = rtcGetDeviceError(device);
  if (e != RTC_ERROR_NONE)
    throw std::runtime_error(std::string("Embree: ") + what + " failed (error " +
                             std::to_string(e) + ")");
}

Ray to_ray(const RTCRay& r) {
  return {{r.org_x, r.org_y, r.org_z}, {r.dir_x, r.dir_y, r.dir_z}, r.tnear, r.tfar};
}

void user_bounds(const RTCBoundsFunctionArguments* args) {
  const auto* ud = static_cast<const EmbreeAccel::UserData*>(args->geometryUserPtr);
  const Aabb& b = ud->boxes[args->primID];
  *args->bounds_o = {b.lo.x, b.lo.y, b.lo.z, 0.f, b.hi.x, b.hi.y, b.hi.z, 0.f};
}

/// The intersection context of a query that must not return one object's
/// primitives (Hit::skip_object): Embree's context filter drops them among its
/// triangles and native spheres, and our user geometry reads it here.
struct SkipContext {
  RTCIntersectContext base;
  const Geometry* geometry;
  const uint32_t* first_prim;  ///< global id of primID 0, per geometry id
  uint32_t object;
};

void skip_filter(const RTCFilterFunctionNArguments* args) {
  const auto* ctx = reinterpret_cast<const SkipContext*>(args->context);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0) continue;
    const unsigned geom = RTCHitN_geomID(args->hit, args->N, i);
    const uint32_t prim = ctx->first_prim[geom] + RTCHitN_primID(args->hit, args->N, i);
    if (ctx->geometry->object_of(prim) == ctx->object) args->valid[i] = 0;
  }
}

void user_intersect(const RTCIntersectFunctionNArguments* args) {
  if (!args->valid[0]) return;  // rtcIntersect1 only: N == 1
  const auto* ud = static_cast<const EmbreeAccel::UserData*>(args->geometryUserPtr);
  auto* rh = reinterpret_cast<RTCRayHit*>(args->rayhit);
  const Ray ray = to_ray(rh->ray);
  Hit h{rh->ray.tfar};
  if (args->context->filter == skip_filter)
    h.skip_object = reinterpret_cast<const SkipContext*>(args->context)->object;
  if (!ud->geometry->intersect(ud->first_prim + args->primID, ray, h)) return;
  rh->ray.tfar = h.t;
  rh->hit.u = rh->hit.v = 0.f;
  rh->hit.Ng_x = rh->hit.Ng_y = 0.f;
  rh->hit.Ng_z = 1.f;
  rh->hit.primID = args->primID;
  rh->hit.geomID = args->geomID;
  rh->hit.instID[0] = args->context->instID[0];
}

void user_occluded(const RTCOccludedFunctionNArguments* args) {
  if (!args->valid[0]) return;
  const auto* ud = static_cast<const EmbreeAccel::UserData*>(args->geometryUserPtr);
  auto* r = reinterpret_cast<RTCRay*>(args->ray);
  const Ray ray = to_ray(*r);
  Hit h{r->tfar};
  if (ud->geometry->intersect(ud->first_prim + args->primID, ray, h)) r->tfar = -kInfinity;
}

RTCBuildQuality quality_of(EmbreeAccel::Config::Quality q) {
  switch (q) {
    case EmbreeAccel::Config::Quality::kLow:
      return RTC_BUILD_QUALITY_LOW;
    case EmbreeAccel::Config::Quality::kMedium:
      return RTC_BUILD_QUALITY_MEDIUM;
    case EmbreeAccel::Config::Quality::kHigh:
      return RTC_BUILD_QUALITY_HIGH;
  }
  return RTC_BUILD_QUALITY_MEDIUM;
}

}  // namespace

EmbreeAccel::Config EmbreeAccel::Config::from(const AccelOptions& o) {
  Config c;
  c.spheres = o.get_choice(kName, "spheres", "native", {"native", "user"}) == "user"
                  ? Spheres::kUser
                  : Spheres::kNative;
  const std::string q = o.get_choice(kName, "quality", "high", {"low", "medium", "high"});
  c.quality = q == "low" ? Quality::kLow : q == "medium" ? Quality::kMedium : Quality::kHigh;
  c.robust = o.get_bool(kName, "robust", false);
  c.self_epsilon = o.get_double(kName, "self_epsilon", c.self_epsilon, 0.0, 1e-2);
  o.reject_unread(kName);
  return c;
}

EmbreeAccel::EmbreeAccel(EmbreeAccel&& o) noexcept {
  *this = std::move(o);
}

EmbreeAccel& EmbreeAccel::operator=(EmbreeAccel&& o) noexcept {
  if (this == &o) return *this;
  release();
  config_ = o.config_;
  device_ = std::exchange(o.device_, nullptr);
  scene_ = std::exchange(o.scene_, nullptr);
  for (int i = 0; i < 3; ++i) geom_first_prim_[i] = o.geom_first_prim_[i];
  geometry_ = o.geometry_;
  boxes_ = std::move(o.boxes_);
  sphere_buffer_ = std::move(o.sphere_buffer_);
  user_data_ = std::move(o.user_data_);
  stats_ = std::move(o.stats_);
  return *this;
}

EmbreeAccel::~EmbreeAccel() {
  release();
}

void EmbreeAccel::release() {
  if (scene_) rtcReleaseScene(scene_);
  if (device_) rtcReleaseDevice(device_);
  scene_ = nullptr;
  device_ = nullptr;
}

void EmbreeAccel::build(const Geometry& g, std::span<const Aabb> boxes,
                        std::span<const Vec3> centres) {
  (void)centres;
  const auto t0 = std::chrono::steady_clock::now();
  release();
  stats_ = {};
  stats_.name = kName;
  stats_.primitives = boxes.size();
  boxes_.assign(boxes.begin(), boxes.end());
  user_data_ = std::make_unique<UserData[]>(3);

  device_ = rtcNewDevice(nullptr);
  if (!device_) throw std::runtime_error("Embree: rtcNewDevice failed");
  rtcSetDeviceMemoryMonitorFunction(device_, track_memory, nullptr);
  const int64_t bytes_before = g_device_bytes.load();
  scene_ = rtcNewScene(device_);
  const RTCBuildQuality quality = quality_of(config_.quality);
  rtcSetSceneBuildQuality(scene_, quality);
  // The context filter serves only the interface queries (Hit::skip); Embree
  // calls it only when a context carries one, so other rays pay nothing for it.
  rtcSetSceneFlags(scene_, (config_.robust ? RTC_SCENE_FLAG_ROBUST : RTC_SCENE_FLAG_NONE) |
                               RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION);

  if (g.triangle_count() > 0) {
    RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
    // The scene's own buffers; SceneBuilder keeps one spare element of capacity
    // behind the positions because Embree reads each vertex as 16 bytes.
    rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                               g.positions.data(), 0, sizeof(Vec3), g.positions.size());
    rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                               g.tri_indices.data(), 0, sizeof(glm::uvec3), g.tri_indices.size());
    rtcSetGeometryBuildQuality(geom, quality);
    rtcCommitGeometry(geom);
    rtcAttachGeometryByID(scene_, geom, kTriangleGeom);
    rtcReleaseGeometry(geom);
  }
  auto attach_user = [&](unsigned id, uint32_t first, uint32_t count) {
    user_data_[id] = {&g, first, boxes_.data() + first};
    geom_first_prim_[id] = first;
    RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(geom, count);
    rtcSetGeometryUserData(geom, &user_data_[id]);
    rtcSetGeometryBoundsFunction(geom, user_bounds, &user_data_[id]);
    rtcSetGeometryIntersectFunction(geom, user_intersect);
    rtcSetGeometryOccludedFunction(geom, user_occluded);
    rtcSetGeometryBuildQuality(geom, quality);
    rtcCommitGeometry(geom);
    rtcAttachGeometryByID(scene_, geom, id);
    rtcReleaseGeometry(geom);
  };
  geometry_ = &g;
  const uint32_t spheres = g.quadric_begin() - g.sphere_begin();
  if (spheres > 0) {
    geom_first_prim_[kSphereGeom] = g.sphere_begin();
    if (config_.spheres == Config::Spheres::kUser) {
      attach_user(kSphereGeom, g.sphere_begin(), spheres);
    } else {
      sphere_buffer_.resize(4 * spheres);
      for (uint32_t i = 0; i < spheres; ++i) {
        sphere_buffer_[4 * i + 0] = g.sphere_centre[i].x;
        sphere_buffer_[4 * i + 1] = g.sphere_centre[i].y;
        sphere_buffer_[4 * i + 2] = g.sphere_centre[i].z;
        sphere_buffer_[4 * i + 3] = g.sphere_radius[i];
      }
      RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_SPHERE_POINT);
      rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4,
                                 sphere_buffer_.data(), 0, 4 * sizeof(float), spheres);
      rtcSetGeometryBuildQuality(geom, quality);
      rtcCommitGeometry(geom);
      rtcAttachGeometryByID(scene_, geom, kSphereGeom);
      rtcReleaseGeometry(geom);
    }
  }
  const uint32_t quadrics = g.bounded_count() - g.quadric_begin();
  if (quadrics > 0) attach_user(kQuadricGeom, g.quadric_begin(), quadrics);
  rtcCommitScene(scene_);
  check(device_, "rtcCommitScene");
  stats_.bytes = static_cast<size_t>(std::max<int64_t>(0, g_device_bytes.load() - bytes_before));
  stats_.build_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

namespace {

/// Embree asserts (and aborts: Debian builds it with assertions) on a ray
/// outside its RayK::valid(): a NaN or infinite component, or an origin or
/// direction component beyond FLT_LARGE (kMaxCoordinate). Such rays are misses
/// here, as untraceable rays are for every in-house structure.
bool embree_can_trace(const Ray& ray) {
  return is_traceable(ray) && !(max_component(abs(ray.org)) > kMaxCoordinate) &&
         !(max_component(abs(ray.dir)) > kMaxCoordinate) && !std::isnan(ray.tmin) &&
         !std::isnan(ray.tmax);
}

}  // namespace

float EmbreeAccel::start(const Ray& ray) const {
  // Our rays are open at tmin (a walk past a surface continues from its t);
  // Embree's tnear is inclusive, so a positive tmin starts one float later.
  const float tmin = ray.tmin > 0.f ? next_float_up(ray.tmin) : ray.tmin;
  if (config_.self_epsilon <= 0) return tmin;
  const float reach = static_cast<float>(config_.self_epsilon) * max_component(abs(ray.org));
  return std::max(tmin, reach / glm::length(ray.dir));
}

bool EmbreeAccel::intersect(const Ray& ray, Hit& hit) const {
  if (!scene_ || !embree_can_trace(ray) || std::isnan(hit.t)) return false;
  SkipContext ctx{};
  rtcInitIntersectContext(&ctx.base);
  if (hit.skip_object != kNoPrimitive) {
    ctx.base.filter = skip_filter;
    ctx.geometry = geometry_;
    ctx.first_prim = geom_first_prim_;
    ctx.object = hit.skip_object;
  }
  RTCRayHit rh;
  rh.ray = {ray.org.x, ray.org.y, ray.org.z, start(ray), ray.dir.x, ray.dir.y,
            ray.dir.z, 0.f,       hit.t,     ~0u,        0u,        0u};
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(scene_, &ctx.base, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
  hit.t = rh.ray.tfar;
  hit.prim = geom_first_prim_[rh.hit.geomID] + rh.hit.primID;
  hit.b1 = rh.hit.geomID == kTriangleGeom ? rh.hit.u : 0.f;
  hit.b2 = rh.hit.geomID == kTriangleGeom ? rh.hit.v : 0.f;
  return true;
}

bool EmbreeAccel::occluded(const Ray& ray) const {
  if (!scene_ || !embree_can_trace(ray)) return false;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRay r{ray.org.x, ray.org.y, ray.org.z, start(ray), ray.dir.x, ray.dir.y,
           ray.dir.z, 0.f,       ray.tmax,  ~0u,        0u,        0u};
  rtcOccluded1(scene_, &ctx, &r);
  return r.tfar == -kInfinity;
}

}  // namespace whitted
