#pragma once
/// \file model/sketch.hpp
/// What a picture of the model needs beyond its point maps: which elements join which points,
/// which points make up a rigid body, where each input pushes. Recorded by ModelBuilder as it
/// adds the elements; the mechanics never reads it. scene_record() writes it, with every point
/// map, as the description a replay page draws from (docs/replay.md).

#include <string>
#include <vector>

#include "underact/core/record.hpp"
#include "underact/model/element_kind.hpp"
#include "underact/model/point_map.hpp"

namespace underact {

class Model;

/// An element drawn as a line between two named points: a distance, rope, length drive, cable,
/// link force, spring or elastic cable.
struct SketchLine {
  std::string name;
  ElementKind kind;
  std::string a, b;
};

/// A rigid body: the named points fixed on it (its basic points first, then its body points);
/// a spatial body also its frame: the CG's map, then its three body axes' unit vectors.
struct SketchBody {
  std::string name;
  ElementKind kind;
  std::vector<std::string> points;
  std::vector<PointMap> frame;
};

/// An input drawn as an arrow: at the point `at`, along the direction `along` (a map with no
/// offset for a body-fixed direction, only an offset for a fixed one); its length is the input's
/// value. A torque's arrow lies along its axis (right-hand rule).
struct SketchArrow {
  std::string input;
  ElementKind kind;
  PointMap at, along;
};

struct ModelSketch {
  std::vector<SketchLine> lines;
  std::vector<SketchBody> bodies;
  std::vector<SketchArrow> arrows;
};

/// Outputs that together are the position of one point: the outputs whose value moves by 1 m
/// when every point of the model is translated by 1 m along one axis, grouped when they weigh
/// the model's points alike (x = (x3 + x4)/2 and z = (z3 + z4)/2; SU.cg.x, .y and .z). Only a
/// group with an output for every axis of the model is an output point.
struct OutputPoint {
  std::string name;                  ///< its outputs' names joined by ','
  std::vector<std::string> outputs;  ///< one per axis (x, z; or x, y, z)
};
std::vector<OutputPoint> output_points(const Model& model);

/// The model as a picture: its dimension, the columns of its coordinates, every named point map,
/// the point masses, bodies, lines, arrows and output points (docs/replay.md lists the fields).
Record scene_record(const Model& model);

}  // namespace underact
