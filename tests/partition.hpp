#pragma once
// A task with one controlled coordinate left to the dynamics again: the planar Section 6 task
// as the paper partitions it (x4 uncontrolled), beside the shipped one (x4 fixed with the
// swinging unit's other coordinates).
#include <stdexcept>

#include "underact/control/task.hpp"

namespace test {

inline underact::Task without_controlled(const underact::Task& task, int coordinate) {
  underact::Task t = task;
  int row = -1;
  for (size_t i = 0; i < task.controlled.size(); ++i)
    if (task.controlled[i] == coordinate) row = static_cast<int>(i);
  if (row < 0) throw std::invalid_argument("not a controlled coordinate");
  t.controlled.erase(t.controlled.begin() + row);
  const Eigen::Index n = task.C.rows() - 1;
  t.C.resize(n, task.C.cols());
  t.c0.resize(n);
  for (Eigen::Index i = 0, j = 0; i < task.C.rows(); ++i) {
    if (i == row) continue;
    t.C.row(j) = task.C.row(i);
    t.c0[j++] = task.c0[i];
  }
  return t;
}

}  // namespace test
