#pragma once
// Primitive-geom construction of the everyday objects (internal to domo::sim). Each object's frame
// has z along its long axis (up for containers and bottles standing on a table), origin at the
// geometric centre; tools have their working tip at +z.
#include <string>
#include <vector>

#include "domo/core/types.hpp"
#include "domo/sim/scenario.hpp"

namespace domo::sim::detail {

struct GeomDef {
  enum class Type { box, cylinder, capsule, sphere, ellipsoid };
  Type type = Type::box;
  // MJCF size: box half extents; cylinder/capsule radius, half length; sphere/ellipsoid radii
  Vec3 size = Vec3::Zero();
  Vec3 pos = Vec3::Zero();  // in the body frame
  Quat quat = Quat::Identity();
  Vec3 rgb = Vec3::Ones();
  double mass = -1.0;  // [kg]; < 0: let MuJoCo use density
};

double geomVolume(const GeomDef& g);
const char* mjcfTypeName(GeomDef::Type t);

/// The geoms of one object, with its total mass split by volume.
std::vector<GeomDef> objectGeoms(const ObjectSpec& spec);

/// The local point of an object that its skill cares about: a tool's tip, a container's opening
/// centre, a bottle's top; the centre for boxes.
Vec3 objectFeaturePoint(const ObjectSpec& spec);

/// Radius of a sphere around the object frame that bounds it (for placement checks).
double objectBoundingRadius(const ObjectSpec& spec);

}  // namespace domo::sim::detail
