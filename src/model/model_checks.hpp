#pragma once
// Private: checks of a built model at its initial configuration.
#include <string>
#include <vector>

#include "underact/model/model.hpp"

namespace underact {

/// Checks, at the model's initial positions q0, that Phi_q(q0) has full row rank (independent
/// constraints) and that the constrained mass matrix [M Phi_q^T; Phi_q 0] is nonsingular (every
/// motion the constraints allow carries inertia). The coordinates are split into the blocks
/// that M and Phi_q(q0) couple and each block is factorised on its own, so a model of many small
/// parts is checked in time linear in their number. `owner[i]` names the element that defined
/// coordinate i and `body[i]` the rigid body whose points it moves, or "" (for the messages).
/// Throws underact::Error: field = the body's name, else the owning element's, for an
/// inertia-free motion; "initial" for dependent constraints; the element's name for a
/// constraint or an input that acts on nothing.
void check_initial_configuration(const Model& model, const std::vector<std::string>& owner,
                                 const std::vector<std::string>& body);

}  // namespace underact
