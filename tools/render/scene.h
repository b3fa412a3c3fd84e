// The test renderer's scenes: spheres or jars (capped cylinders) in a row or grid, one object a
// material, under a rectangular area light and a procedural sky (issue 30, paper §4.1–4.3).
// World frame: z up, the camera on −y looking along +y. Everything is double precision; the
// samplers see float directions in each hit's shading frame, as a renderer hands them out.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "brdfbake/vec.h"

namespace brdfbake::render {

struct V3 {
  double x = 0, y = 0, z = 0;
};
inline V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline V3 operator*(double s, V3 a) { return {s * a.x, s * a.y, s * a.z}; }
inline double dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline V3 cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
V3 normalized(V3 a);

struct Ray {
  V3 origin, dir;  // dir unit length
};

// An orthonormal shading frame: t (the material's x axis), b, n (its z axis, the normal).
struct Frame {
  V3 t, b, n;
  Vec3 to_local(V3 w) const { return {float(dot(w, t)), float(dot(w, b)), float(dot(w, n))}; }
  V3 to_world(Vec3 w) const { return double(w.x) * t + double(w.y) * b + double(w.z) * n; }
};

struct Hit {
  double distance = 0;
  int object = -1;   // index into Scene::objects, or -1 for the light
  V3 point;
  Frame frame;       // n faces the side the ray came from (every object is two-sided)
};

enum class Shape { sphere, jar };

struct Object {
  Shape shape = Shape::sphere;
  V3 center;        // a sphere's centre; a jar's base centre
  double radius = 1, height = 0;  // height: a jar's
};

// A two-sided rectangle of constant radiance.
struct AreaLight {
  V3 corner, edge_u, edge_v;
  Rgb radiance;
};

struct Scene {
  std::vector<Object> objects;
  AreaLight light;
  // Pinhole camera.
  V3 eye, look_at, up{0, 0, 1};
  double vertical_fov_deg = 30;
  // A sky of this radiance everywhere instead of the procedural one (a furnace, for tests).
  std::optional<Rgb> uniform_sky;

  std::optional<Hit> intersect(const Ray& ray) const;
  // Radiance arriving along `dir` from the sky (nothing hit).
  Rgb sky(V3 dir) const;
  Ray camera_ray(double x, double y, int width, int height) const;  // x, y in pixels
};

// `count` spheres in a grid (the `spheres` scene) or jars in a row (`jars`), framed by the
// camera, with the light above and in front. Throws on an unknown kind.
Scene make_scene(const std::string& kind, int count);

}  // namespace brdfbake::render
