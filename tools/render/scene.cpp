#include "scene.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace brdfbake::render {

V3 normalized(V3 a) {
  const double l = std::sqrt(dot(a, a));
  return l > 0 ? (1 / l) * a : V3{0, 0, 1};
}

namespace {

constexpr double kNoHit = 1e300, kMinDistance = 1e-7;

// A frame about n whose t follows the azimuthal direction about `axis` (the jar's or the
// sphere's vertical), so anisotropic materials brush along the circles of latitude.
Frame frame_about(V3 n, V3 axis) {
  V3 t = cross(axis, n);
  if (dot(t, t) < 1e-12) t = std::fabs(n.x) < 0.9 ? cross(V3{1, 0, 0}, n) : cross(V3{0, 1, 0}, n);
  t = normalized(t);
  return {t, cross(n, t), n};
}

// Nearest root > kMinDistance of a t² + 2 b t + c = 0, or kNoHit.
double nearest_root(double a, double b, double c) {
  const double disc = b * b - a * c;
  if (disc < 0 || a == 0) return kNoHit;
  const double s = std::sqrt(disc);
  const double t0 = (-b - s) / a, t1 = (-b + s) / a;
  if (t0 > kMinDistance) return t0;
  return t1 > kMinDistance ? t1 : kNoHit;
}

double hit_sphere(const Object& o, const Ray& r, V3* normal) {
  const V3 oc = r.origin - o.center;
  const double t = nearest_root(1, dot(oc, r.dir), dot(oc, oc) - o.radius * o.radius);
  if (t < kNoHit) *normal = (1 / o.radius) * (r.origin + t * r.dir - o.center);
  return t;
}

// A jar: the side of a vertical cylinder from its base up to `height`, closed by a top disc.
double hit_jar(const Object& o, const Ray& r, V3* normal) {
  double best = kNoHit;
  const V3 oc = r.origin - o.center;
  const double a = r.dir.x * r.dir.x + r.dir.y * r.dir.y, b = oc.x * r.dir.x + oc.y * r.dir.y;
  const double c = oc.x * oc.x + oc.y * oc.y - o.radius * o.radius;
  const double disc = b * b - a * c;
  if (a > 0 && disc >= 0) {
    const double s = std::sqrt(disc);
    for (double t : {(-b - s) / a, (-b + s) / a}) {
      const double z = oc.z + t * r.dir.z;
      if (t > kMinDistance && z >= 0 && z <= o.height) {
        best = t;
        *normal = normalized(V3{oc.x + t * r.dir.x, oc.y + t * r.dir.y, 0});
        break;
      }
    }
  }
  if (r.dir.z != 0) {
    const double t = (o.height - oc.z) / r.dir.z;
    const double x = oc.x + t * r.dir.x, y = oc.y + t * r.dir.y;
    if (t > kMinDistance && t < best && x * x + y * y <= o.radius * o.radius) best = t, *normal = {0, 0, 1};
  }
  return best;
}

double hit_light(const AreaLight& l, const Ray& r) {
  const V3 n = cross(l.edge_u, l.edge_v);
  const double denom = dot(n, r.dir);
  if (denom == 0) return kNoHit;
  const double t = dot(n, l.corner - r.origin) / denom;
  if (t <= kMinDistance) return kNoHit;
  const V3 p = r.origin + t * r.dir - l.corner;
  const double u = dot(p, l.edge_u) / dot(l.edge_u, l.edge_u), v = dot(p, l.edge_v) / dot(l.edge_v, l.edge_v);
  return u >= 0 && u <= 1 && v >= 0 && v <= 1 ? t : kNoHit;
}

}  // namespace

std::optional<Hit> Scene::intersect(const Ray& ray) const {
  Hit hit;
  hit.distance = hit_light(light, ray);
  V3 normal, best_normal;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const double t = objects[i].shape == Shape::sphere ? hit_sphere(objects[i], ray, &normal) : hit_jar(objects[i], ray, &normal);
    if (t < hit.distance) hit.distance = t, hit.object = int(i), best_normal = normal;
  }
  if (hit.distance >= kNoHit) return std::nullopt;
  hit.point = ray.origin + hit.distance * ray.dir;
  if (hit.object >= 0) {
    if (dot(best_normal, ray.dir) > 0) best_normal = -1.0 * best_normal;
    hit.frame = frame_about(best_normal, {0, 0, 1});
  }
  return hit;
}

// A studio sky: blue at the zenith, pale at the horizon, a dark ground below, and eight bright
// strips 6° wide every 45° of azimuth from the horizon up to 50°, so that glossy lobes reflect
// edges everywhere on an object rather than a smooth gradient.
Rgb Scene::sky(V3 d) const {
  if (uniform_sky) return *uniform_sky;
  if (d.z < 0) return {0.05f, 0.045f, 0.04f};
  const double azimuth = std::atan2(d.y, d.x) * (180 / 3.14159265358979323846) + 360;
  if (d.z < 0.766 && std::fmod(azimuth + 3, 45.0) < 6) return {2.5f, 2.5f, 2.4f};
  const double h = std::pow(1 - d.z, 3);
  return {float(0.10 + 0.60 * h), float(0.18 + 0.52 * h), float(0.45 + 0.20 * h)};
}

Ray Scene::camera_ray(double x, double y, int width, int height) const {
  const V3 forward = normalized(look_at - eye), right = normalized(cross(forward, up)), upward = cross(right, forward);
  const double half = std::tan(vertical_fov_deg * 3.14159265358979323846 / 360);
  const double sx = (2 * x / width - 1) * half * width / height, sy = (1 - 2 * y / height) * half;
  return {eye, normalized(forward + sx * right + sy * upward)};
}

Scene make_scene(const std::string& kind, int count) {
  if (count < 1) throw std::runtime_error("a scene needs at least one material");
  Scene s;
  double half_width, half_height;
  if (kind == "spheres") {
    const int columns = int(std::ceil(std::sqrt(double(count)))), rows = (count + columns - 1) / columns;
    for (int i = 0; i < count; ++i) {
      const int c = i % columns, r = i / columns;
      s.objects.push_back({Shape::sphere, {(c - (columns - 1) / 2.0) * 2.4, 0, ((rows - 1) / 2.0 - r) * 2.4}, 1, 0});
    }
    half_width = columns * 1.2, half_height = rows * 1.2;
  } else if (kind == "jars") {
    for (int i = 0; i < count; ++i) s.objects.push_back({Shape::jar, {(i - (count - 1) / 2.0) * 2.2, 0, -1}, 0.8, 2.0});
    half_width = count * 1.1, half_height = 1.4;
  } else {
    throw std::runtime_error("unknown scene '" + kind + "' (spheres, jars)");
  }
  const double extent = std::max(half_width, half_height) + 0.2;
  const double distance = extent / std::tan(s.vertical_fov_deg * 3.14159265358979323846 / 360);
  s.eye = {0, -distance, 0.35 * extent};
  s.look_at = {0, 0, 0};
  // A square light of side 0.8 · extent above and behind the camera, to its left: objects show
  // its highlight facing the viewer.
  const double side = 0.8 * extent;
  s.light = {{-0.6 * extent - side / 2, -1.3 * distance - side / 2, 1.2 * extent}, {side, 0, 0}, {0, side, 0}, {8, 7.7, 7.2}};
  return s;
}

}  // namespace brdfbake::render
