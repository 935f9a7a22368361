#include "underact/studies/pendulum.hpp"

#include <cmath>
#include <functional>
#include <limits>

#include "underact/core/error.hpp"
#include "underact/model/builder.hpp"

namespace underact {
namespace {

Taylor nan_taylor() {
  Taylor r;
  r.c.fill(std::numeric_limits<double>::quiet_NaN());
  return r;
}

// A trajectory computed pointwise from the closed form (exact to derivative order 2).
class Computed final : public Trajectory {
 public:
  explicit Computed(std::function<Taylor(double, bool)> f) : f_(std::move(f)) {}
  Taylor expand(double t) const override { return f_(t, false); }
  Taylor expand_left(double t) const override { return f_(t, true); }
  // its path not kept, it cannot follow a governed one: not a number
  Taylor along(const Taylor&) const override { return nan_taylor(); }
  // a closed form of the path's derivatives, the path not kept: it cannot be played faster
  TrajectoryPtr rebuilt_at_speed(double, double) const override {
    throw Error("a pendulum's closed-form feedforward cannot be time-scaled: scale its path",
                "speed");
  }

 private:
  std::function<Taylor(double, bool)> f_;
};

}  // namespace

PendulumPath PathTrajectories::at(double t, bool left) const {
  auto e = [&](const TrajectoryPtr& p) { return left ? p->expand_left(t) : p->expand(t); };
  return {e(x), e(y), e(z), e(h_cc)};
}

PendulumFeedforward pendulum_feedforward(PendulumModel model, const PathTrajectories& path,
                                         double m_su, double m_cc, double g) {
  auto make = [=](int field) {
    return std::make_shared<Computed>([=](double t, bool left) {
      const PendulumPath p = path.at(t, left);
      if (model == PendulumModel::Single) {
        SinglePendulumSolution s;
        if (solve_single_pendulum(p, m_su, g, s) != Status::Ok) return nan_taylor();
        switch (field) {
          case 0:
            return s.x_cu;
          case 1:
            return s.y_cu;
          case 2:
            return s.l - p.h_cc;
          default:
            return p.h_cc;
        }
      }
      DoublePendulumSolution d;
      if (solve_double_pendulum(p, m_su, m_cc, g, d) != Status::Ok) return nan_taylor();
      switch (field) {
        case 0:
          return d.x_cu;
        case 1:
          return d.y_cu;
        case 2:
          return d.l1;
        default:
          return d.l2;
      }
    });
  };
  return {make(0), make(1), make(2), make(3)};
}

Model driven_double_pendulum(const PendulumFeedforward& ff, double m_cu, double m_cc, double m_su,
                             double g, double t0) {
  ModelBuilder b(3, "driven_double_pendulum");
  b.set_gravity(g);
  b.add_point("CU", {"xu", "yu", "zu"}, m_cu);
  b.add_point("CC", {"xc", "yc", "zc"}, m_cc);
  b.add_point("SU", {"xs", "ys", "zs"}, m_su);
  b.add_coordinate_drive("drive_x", "xu", ff.x_cu);
  b.add_coordinate_drive("drive_y", "yu", ff.y_cu);
  b.add_coordinate_drive("drive_z", "zu", constant(0.0));
  b.add_length_drive("cable_1", "CU", "CC", ff.l1);
  b.add_length_drive("cable_2", "CC", "SU", ff.l2);
  const double x = ff.x_cu->value(t0), y = ff.y_cu->value(t0);
  const double l1 = ff.l1->value(t0), l2 = ff.l2->value(t0);
  b.set_initial_position("xu", x).set_initial_position("yu", y);
  b.set_initial_position("xc", x).set_initial_position("yc", y).set_initial_position("zc", -l1);
  b.set_initial_position("xs", x).set_initial_position("ys", y);
  b.set_initial_position("zs", -l1 - l2);
  b.add_output("x", "SU.x").add_output("y", "SU.y").add_output("z", "SU.z");
  return b.build();
}

Model driven_single_pendulum(const PendulumFeedforward& ff, double m_cu, double m_su, double g,
                             double t0) {
  ModelBuilder b(3, "driven_single_pendulum");
  b.set_gravity(g);
  b.add_point("CU", {"xu", "yu", "zu"}, m_cu);
  b.add_point("SU", {"xs", "ys", "zs"}, m_su);
  b.add_coordinate_drive("drive_x", "xu", ff.x_cu);
  b.add_coordinate_drive("drive_y", "yu", ff.y_cu);
  b.add_coordinate_drive("drive_z", "zu", constant(0.0));
  b.add_length_drive("cable", "CU", "SU", sum({ff.l1, ff.l2}));
  const double x = ff.x_cu->value(t0), y = ff.y_cu->value(t0);
  b.set_initial_position("xu", x).set_initial_position("yu", y);
  b.set_initial_position("xs", x).set_initial_position("ys", y);
  b.set_initial_position("zs", -ff.l1->value(t0) - ff.l2->value(t0));
  b.add_output("x", "SU.x").add_output("y", "SU.y").add_output("z", "SU.z");
  return b.build();
}

}  // namespace underact
