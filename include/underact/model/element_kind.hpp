#pragma once
/// \file model/element_kind.hpp
/// The kinds of element a model is made of, named as the model format (docs/model_format.md),
/// the builder's reports and the Python module name them. The YAML reader's table of each kind's
/// keys (io/model_yaml.hpp, element_schemas) and the format's documentation follow this list.

#include <utility>

#include "underact/core/names.hpp"

namespace underact {

enum class ElementKind {
  Point,             ///< a point with its own coordinates, optionally a point mass
  Anchor,            ///< a fixed point
  Carriage,          ///< a scalar coordinate along a rail, with mass
  Drum,              ///< a winch drum: an angle coordinate with rotary inertia
  RigidBody2D,       ///< a planar rigid body on two basic points
  BodyPoint,         ///< a point fixed on a rigid body
  Distance,          ///< a fixed distance between two points
  Rope,              ///< a winch rope: distance = offset + radius * drum angle
  Cable,             ///< an input: a tension cable between two points
  Force,             ///< an input: a force on a coordinate, or along a fixed direction at a point
  CoordinateDrive,   ///< prescribed motion of a coordinate
  LengthDrive,       ///< prescribed distance of two points
  PlanePoint,        ///< a point moving in a plane (3D)
  RigidBody3D,       ///< a spatial rigid body on four basic points (3D)
  BodyVector,        ///< a unit vector fixed on a spatial body (3D)
  BodyForce,         ///< an input: a body-fixed force at a body-fixed point (3D)
  BodyTorque,        ///< an input: a torque about a body-fixed axis (3D)
  JointTorque,       ///< an input: a revolute joint's torque
  LinkForce,         ///< an input: a signed force along the line of two points
  Vector,            ///< a unit vector with its own coordinates
  Spring,            ///< a force element: a spring-damper between two points
  ElasticCable,      ///< a force element: a tension-only spring-damper between two points
  CoordinateSpring,  ///< a force element: a spring-damper on a scalar coordinate
  TorsionSpring,     ///< a force element: a torsion spring-damper at a revolute joint
  Friction,          ///< a force element: viscous and Coulomb friction on a coordinate or joint
  Winch,             ///< an input: a winch motor's rope tension, a torque on its drum
  PointOnLine,       ///< a point on a line through two points or fixed on a body
  PointOnPlane,      ///< a point on a plane fixed on a body (3D)
  Angle,             ///< a constant angle between two vectors
  RevoluteJoint,     ///< two points coincide (and, in space, two axes stay parallel)
  PrismaticJoint,    ///< a slider between two spatial bodies along parallel axes (3D)
};

template <>
struct NameTable<ElementKind> {
  static constexpr std::pair<ElementKind, const char*> entries[] = {
      {ElementKind::Point, "point"},
      {ElementKind::Anchor, "anchor"},
      {ElementKind::Carriage, "carriage"},
      {ElementKind::Drum, "drum"},
      {ElementKind::RigidBody2D, "rigid_body_2d"},
      {ElementKind::BodyPoint, "body_point"},
      {ElementKind::Distance, "distance"},
      {ElementKind::Rope, "rope"},
      {ElementKind::Cable, "cable"},
      {ElementKind::Force, "force"},
      {ElementKind::CoordinateDrive, "coordinate_drive"},
      {ElementKind::LengthDrive, "length_drive"},
      {ElementKind::PlanePoint, "plane_point"},
      {ElementKind::RigidBody3D, "rigid_body_3d"},
      {ElementKind::BodyVector, "body_vector"},
      {ElementKind::BodyForce, "body_force"},
      {ElementKind::BodyTorque, "body_torque"},
      {ElementKind::JointTorque, "joint_torque"},
      {ElementKind::LinkForce, "link_force"},
      {ElementKind::Vector, "vector"},
      {ElementKind::Spring, "spring"},
      {ElementKind::ElasticCable, "elastic_cable"},
      {ElementKind::CoordinateSpring, "coordinate_spring"},
      {ElementKind::TorsionSpring, "torsion_spring"},
      {ElementKind::Friction, "friction"},
      {ElementKind::Winch, "winch"},
      {ElementKind::PointOnLine, "point_on_line"},
      {ElementKind::PointOnPlane, "point_on_plane"},
      {ElementKind::Angle, "angle"},
      {ElementKind::RevoluteJoint, "revolute_joint"},
      {ElementKind::PrismaticJoint, "prismatic_joint"}};
};

}  // namespace underact
