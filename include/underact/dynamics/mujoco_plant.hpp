#pragma once
/// \file dynamics/mujoco_plant.hpp
/// A MuJoCo model as the plant (a scenario's `plant.mujoco`; docs/control.md, "MuJoCo as a
/// plant"): an independent model of the same robot in MuJoCo's minimal coordinates, read from
/// its XML file. Each mapped point of the underact model is a MuJoCo site and each input an
/// actuator; q and q' come from the sites' positions and velocities by the points' affine maps,
/// and a state set on the plant is reached by solving the sites onto the points' positions
/// (Gauss-Newton on the joints). Built when Debian's libmujoco-dev is present
/// (mujoco_available()); without it the factory throws.

#include <string>
#include <utility>
#include <vector>

#include "underact/dynamics/plant.hpp"

namespace underact {

/// What maps the underact model onto the MuJoCo model.
struct MujocoPlantSpec {
  std::string file;  ///< the MuJoCo XML model
  /// underact point -> MuJoCo site; together they must determine every coordinate
  std::vector<std::pair<std::string, std::string>> points;
  /// underact input -> MuJoCo actuator (every input; a cable's actuator pulls for u > 0)
  std::vector<std::pair<std::string, std::string>> inputs;
  /// MuJoCo body -> the underact points whose coordinates carry its mass: the body's mass is set
  /// from the plant model (its mass matrix along a uniform translation of the points) and its
  /// inertia scaled with it, so that a sweep's draw of a mass reaches the MuJoCo model too.
  std::vector<std::pair<std::string, std::vector<std::string>>> bodies;
  /// underact force element -> MuJoCo joint (a slide or hinge) or spatial tendon: the element's
  /// stiffness, damping and Coulomb friction become the joint's stiffness, damping and
  /// frictionloss (the tendon's), its rest its spring reference (qpos_spring, from the
  /// configuration at each reset; a tendon's lengthspring), so that a sweep's draw of a spring
  /// reaches the MuJoCo model too. MuJoCo's frictionloss is a dry friction of its solver, not the
  /// element's regularised tanh: the plants differ where the motion reverses. An elastic cable
  /// (tension only) has no MuJoCo 2.2 counterpart and is refused.
  std::vector<std::pair<std::string, std::string>> forces;
  bool empty() const { return file.empty(); }
};

/// Whether this build has the MuJoCo adapter.
bool mujoco_available();

/// The plants of a MuJoCo model for the spec, one per call (each its own copy of the MuJoCo
/// model, masses from the plant model it is made for). The XML is read once, here; the
/// integrator is the XML's, with `substeps` (SimulatorSettings) equal steps per sampling period.
/// Throws underact::Error naming the field (plant.mujoco...) when the file, a site, an actuator
/// or a body is missing, when the mapped points leave a coordinate undetermined, or when the
/// build has no MuJoCo.
PlantFactory mujoco_plant_factory(const MujocoPlantSpec& spec);

}  // namespace underact
