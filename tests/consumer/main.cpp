// Builds a simple pendulum with the installed library and checks its dimensions.
#include <underact/model/builder.hpp>

int main() {
  underact::ModelBuilder b(2, "pendulum");
  underact::SpatialVector origin(2);
  origin << 0.0, 0.0;
  b.add_anchor("O", origin);
  b.add_point("P", {"x", "z"}, 1.0);
  b.add_distance("rod", "O", "P", 1.0);
  b.set_initial_position("z", -1.0);
  const underact::Model m = b.build();
  return (m.n() == 2 && m.m() == 1 && m.dof() == 1) ? 0 : 1;
}
