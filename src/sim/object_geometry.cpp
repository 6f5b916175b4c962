#include "object_geometry.hpp"

#include <algorithm>
#include <cmath>

namespace domo::sim::detail {
namespace {

GeomDef makeGeom(GeomDef::Type t, const Vec3& size, const Vec3& pos, const Quat& q, const Vec3& rgb) {
  GeomDef g;
  g.type = t;
  g.size = size;
  g.pos = pos;
  g.quat = q;
  g.rgb = rgb;
  return g;
}

Quat axisAngle(double angle, const Vec3& axis) { return Quat(Eigen::AngleAxisd(angle, axis.normalized())); }

/// Rotation taking local z to direction d.
Quat zTo(const Vec3& d) { return Quat::FromTwoVectors(Vec3::UnitZ(), d.normalized()); }

/// An open container: a bottom disk and `n` wall panels; the wall leans outward by `flare` [rad]
/// (a cup or a bowl). Outer radius r_top at the rim, height h, wall thickness t.
void container(std::vector<GeomDef>& gs, double r_top, double r_bottom, double h, double t, int n, const Vec3& rgb) {
  // The bottom is a thin square plate inscribed in the base circle (box-box contacts are analytic:
  // four contacts with a table instead of libccd's one), and the walls start on top of it, so only
  // the plate touches a surface the container stands on.
  const double tb = std::max(t, 0.004);
  const double half_side = r_bottom / std::sqrt(2.0);
  gs.push_back(makeGeom(GeomDef::Type::box, Vec3(half_side, half_side, 0.5 * tb), Vec3(0, 0, -0.5 * h + 0.5 * tb),
                        Quat::Identity(), rgb));
  const double wall_h = h - tb;
  const double flare = std::atan2(r_top - r_bottom, wall_h);
  const double slant = std::hypot(r_top - r_bottom, wall_h);
  const double r_mid = 0.5 * (r_top + r_bottom) - 0.5 * t;
  const double chord = 2.0 * (0.5 * (r_top + r_bottom)) * std::tan(M_PI / n) * 1.08;  // overlap closes the gaps
  for (int i = 0; i < n; ++i) {
    const double phi = 2.0 * M_PI * i / n;
    const Vec3 radial(std::cos(phi), std::sin(phi), 0.0);
    // Panel frame: local x radial (thickness), y tangential (chord), z along the slant.
    const Quat yaw = axisAngle(phi, Vec3::UnitZ());
    const Quat tilt = axisAngle(flare, Vec3::UnitY());  // lean the top outward (about the tangent)
    gs.push_back(makeGeom(GeomDef::Type::box, Vec3(0.5 * t, 0.5 * chord, 0.5 * slant),
                          r_mid * radial + Vec3(0, 0, 0.5 * tb), yaw * tilt, rgb));
  }
}

}  // namespace

double geomVolume(const GeomDef& g) {
  switch (g.type) {
    case GeomDef::Type::box: return 8.0 * g.size.x() * g.size.y() * g.size.z();
    case GeomDef::Type::cylinder: return M_PI * g.size.x() * g.size.x() * 2.0 * g.size.y();
    case GeomDef::Type::capsule:
      return M_PI * g.size.x() * g.size.x() * 2.0 * g.size.y() + 4.0 / 3.0 * M_PI * std::pow(g.size.x(), 3);
    case GeomDef::Type::sphere: return 4.0 / 3.0 * M_PI * std::pow(g.size.x(), 3);
    case GeomDef::Type::ellipsoid: return 4.0 / 3.0 * M_PI * g.size.x() * g.size.y() * g.size.z();
  }
  return 0.0;
}

const char* mjcfTypeName(GeomDef::Type t) {
  switch (t) {
    case GeomDef::Type::box: return "box";
    case GeomDef::Type::cylinder: return "cylinder";
    case GeomDef::Type::capsule: return "capsule";
    case GeomDef::Type::sphere: return "sphere";
    case GeomDef::Type::ellipsoid: return "ellipsoid";
  }
  return "box";
}

std::vector<GeomDef> objectGeoms(const ObjectSpec& s) {
  std::vector<GeomDef> gs;
  const Vec3 c = s.color;
  const double r = 0.5 * s.diameter;
  const double L = s.length;
  using T = GeomDef::Type;
  switch (s.kind) {
    case ObjectKind::bottle: {
      // Body 80 % of the length, a narrower neck and cap on top.
      const double body = 0.8 * L;
      gs.push_back(
          makeGeom(T::cylinder, Vec3(r, 0.5 * body, 0), Vec3(0, 0, -0.5 * L + 0.5 * body), Quat::Identity(), c));
      gs.push_back(makeGeom(T::cylinder, Vec3(0.45 * r, 0.1 * L, 0), Vec3(0, 0, 0.5 * L - 0.1 * L), Quat::Identity(),
                            Vec3(0.9, 0.9, 0.92)));
      break;
    }
    case ObjectKind::paper_cup: container(gs, r, 0.7 * r, L, 0.003, 12, c); break;
    case ObjectKind::bowl: container(gs, r, 0.55 * r, L, 0.006, 14, c); break;
    case ObjectKind::jar: container(gs, r, r, L, 0.006, 12, c); break;
    case ObjectKind::mug: {
      container(gs, r, r, L, 0.006, 12, c);
      // Handle: a C of three capsules on the +x side.
      const double hr = 0.006, hx = r + 0.02, hz = 0.3 * L;
      gs.push_back(makeGeom(T::capsule, Vec3(hr, hz, 0), Vec3(hx, 0, 0), Quat::Identity(), c));
      gs.push_back(
          makeGeom(T::capsule, Vec3(hr, 0.5 * (hx - r), 0), Vec3(0.5 * (hx + r), 0, hz), zTo(Vec3::UnitX()), c));
      gs.push_back(
          makeGeom(T::capsule, Vec3(hr, 0.5 * (hx - r), 0), Vec3(0.5 * (hx + r), 0, -hz), zTo(Vec3::UnitX()), c));
      break;
    }
    case ObjectKind::mixing_spoon:
    case ObjectKind::small_spoon: {
      // Handle from −L/2 to the bowl; the bowl (an ellipsoid) at the +z end.
      const double bowl_len = s.kind == ObjectKind::mixing_spoon ? 0.07 : 0.045;
      const double bowl_w = s.kind == ObjectKind::mixing_spoon ? 0.045 : 0.03;
      const double handle = L - bowl_len;
      gs.push_back(
          makeGeom(T::capsule, Vec3(r, 0.5 * handle - r, 0), Vec3(0, 0, -0.5 * L + 0.5 * handle), Quat::Identity(), c));
      gs.push_back(makeGeom(T::ellipsoid, Vec3(0.5 * bowl_w, 0.008, 0.5 * bowl_len),
                            Vec3(0, 0, 0.5 * L - 0.5 * bowl_len), Quat::Identity(), c));
      break;
    }
    case ObjectKind::paint_brush: {
      // Handle (70 %), metal ferrule, bristles at the +z end.
      const double handle = 0.62 * L, ferrule = 0.14 * L, bristle = 0.24 * L;
      gs.push_back(
          makeGeom(T::capsule, Vec3(r, 0.5 * handle - r, 0), Vec3(0, 0, -0.5 * L + 0.5 * handle), Quat::Identity(), c));
      gs.push_back(makeGeom(T::cylinder, Vec3(1.3 * r, 0.5 * ferrule, 0), Vec3(0, 0, -0.5 * L + handle + 0.5 * ferrule),
                            Quat::Identity(), Vec3(0.75, 0.75, 0.78)));
      gs.push_back(makeGeom(T::box, Vec3(2.2 * r, 0.8 * r, 0.5 * bristle), Vec3(0, 0, 0.5 * L - 0.5 * bristle),
                            Quat::Identity(), Vec3(0.15, 0.12, 0.1)));
      break;
    }
    case ObjectKind::paint_roller: {
      // Handle along z, a wire frame, and the roller across the top (axis x).
      const double handle = 0.45 * L, frame = 0.4 * L, roller_r = 0.024, roller_w = 0.1;
      gs.push_back(
          makeGeom(T::capsule, Vec3(r, 0.5 * handle - r, 0), Vec3(0, 0, -0.5 * L + 0.5 * handle), Quat::Identity(), c));
      gs.push_back(makeGeom(T::capsule, Vec3(0.004, 0.5 * frame, 0), Vec3(0, 0, -0.5 * L + handle + 0.5 * frame),
                            Quat::Identity(), Vec3(0.7, 0.7, 0.72)));
      gs.push_back(makeGeom(T::cylinder, Vec3(roller_r, 0.5 * roller_w, 0), Vec3(0, 0, 0.5 * L - roller_r),
                            zTo(Vec3::UnitX()), Vec3(0.95, 0.93, 0.85)));
      break;
    }
    case ObjectKind::hose: {
      // Two straight segments of length L/2 with a bend of s.bend degrees at z = +L/4 (the grasped
      // segment is centred on the origin; 0: a straight hose).
      const double seg = 0.5 * L;
      gs.push_back(makeGeom(T::capsule, Vec3(r, 0.5 * seg, 0), Vec3::Zero(), Quat::Identity(), c));
      const double bend = s.bend * M_PI / 180.0;
      const Vec3 dir(std::sin(bend), 0.0, std::cos(bend));
      const Vec3 start(0, 0, 0.5 * seg);
      gs.push_back(makeGeom(T::capsule, Vec3(r, 0.5 * seg, 0), start + 0.5 * seg * dir, zTo(dir), c));
      break;
    }
    case ObjectKind::box:
    case ObjectKind::cracker_box:
      gs.push_back(makeGeom(T::box, 0.5 * s.size, Vec3::Zero(), Quat::Identity(), c));
      break;
  }
  double volume = 0.0;
  for (const GeomDef& g : gs) volume += geomVolume(g);
  for (GeomDef& g : gs) g.mass = s.mass * geomVolume(g) / volume;
  return gs;
}

Vec3 objectFeaturePoint(const ObjectSpec& s) {
  switch (s.kind) {
    case ObjectKind::bottle:
    case ObjectKind::paper_cup:
    case ObjectKind::bowl:
    case ObjectKind::jar:
    case ObjectKind::mug: return Vec3(0, 0, 0.5 * s.length);  // top / centre of the opening
    case ObjectKind::mixing_spoon:
    case ObjectKind::small_spoon:
    case ObjectKind::paint_brush: return Vec3(0, 0, 0.5 * s.length);           // the tool tip
    case ObjectKind::paint_roller: return Vec3(0, 0, 0.5 * s.length - 0.024);  // roller centre
    case ObjectKind::hose: {
      const double bend = s.bend * M_PI / 180.0;
      return Vec3(0, 0, 0.25 * s.length) + 0.5 * s.length * Vec3(std::sin(bend), 0.0, std::cos(bend));
    }
    case ObjectKind::box:
    case ObjectKind::cracker_box: return Vec3::Zero();
  }
  return Vec3::Zero();
}

double objectBoundingRadius(const ObjectSpec& s) {
  double r = 0.0;
  for (const GeomDef& g : objectGeoms(s)) r = std::max(r, g.pos.norm() + g.size.norm());
  return r;
}

}  // namespace domo::sim::detail
