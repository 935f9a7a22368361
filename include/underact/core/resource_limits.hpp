#pragma once
/// \file core/resource_limits.hpp
/// The explicit bounds underact puts on what it reads and builds, so that no input, however
/// malformed or hostile, can crash it, hang it or exhaust the machine. Each is checked up front
/// and reported as an underact::Error naming the file, line and field; docs/reliability.md lists
/// them with the reasons for their values.

#include <cstddef>

namespace underact::limits {

/// Largest model, scenario or trajectory file read, bytes (the shipped examples are < 4 KiB).
inline constexpr std::size_t kMaxFileBytes = std::size_t{16} << 20;
/// Largest input CSV read, bytes.
inline constexpr std::size_t kMaxCsvBytes = std::size_t{256} << 20;
/// Deepest nesting of YAML mappings and lists in a file.
inline constexpr int kMaxYamlDepth = 64;
/// Most YAML nodes in a file, an alias counted at every use (an alias "bomb" is refused, not
/// expanded).
inline constexpr long kMaxYamlNodes = 1000000;
/// Deepest nesting of parentheses, signs and powers in a number or output expression.
inline constexpr int kMaxExpressionDepth = 200;
/// Longest expression text, characters.
inline constexpr std::size_t kMaxExpressionLength = 4096;
/// Longest chain of `model:` references (a file naming a file naming a file ...).
inline constexpr int kMaxModelChain = 16;
/// Most elements in a model.
inline constexpr int kMaxElements = 10000;
/// Most descriptor coordinates n. Models, solvers and simulators hold dense n x n matrices
/// (8 n^2 bytes each: 128 MB at the limit).
inline constexpr int kMaxCoordinates = 4000;
/// Largest magnitude of any number read from a file. Beyond it squares overflow long before a
/// physical figure of this field is reached.
inline constexpr double kMaxNumber = 1e12;
/// Largest magnitude of a position, length or velocity of a model (m, m/s): at 1e6 m a double
/// still resolves 1e-10 m, the constraint tolerance of the solvers.
inline constexpr double kMaxPosition = 1e6;
/// Most coefficients of a polynomial trajectory (degree 63: the rest-to-rest shapes need 13).
inline constexpr int kMaxPolynomialCoefficients = 64;
/// Most pieces of a `moves` trajectory or terms of a `sum`.
inline constexpr int kMaxTrajectoryParts = 10000;
/// Samples of a sampled reference (a spline fitted by least squares to them).
inline constexpr std::size_t kMaxReferenceSamples = 1000000;
/// RK4 substeps per sampling period.
inline constexpr int kMaxSubsteps = 10000;
/// Smallest tolerances of the adaptive integrator: relative (45 round-off units) and absolute
/// (m, m/s; ten decades below the solvers' constraint tolerance). Below them the 5(4) error
/// estimate is the round-off of its own stage sums and the step shrinks without end.
inline constexpr double kMinRelativeTolerance = 1e-14;
inline constexpr double kMinAbsoluteTolerance = 1e-20;
/// Default step budget of one advance of the adaptive integrator (accepted and rejected steps):
/// a mean step of 0.1 us over a 10 ms period, 0.9 s of one core for the spatial ACROBOTER.
inline constexpr int kDefaultMaxAdaptiveSteps = 100000;
/// Default bound on the rows one command writes to one table (`--max-rows`).
inline constexpr long kDefaultMaxRows = 1000000;
/// Default bound on the work one command does, in work units (`--max-work`; core/budget.hpp):
/// one unit is one evaluation of a model's dynamics or one controller step, about 0.5 us for the
/// planar ACROBOTER and 3 us for the spatial one on a 2-core machine of 2026, so that the
/// default is some 20 minutes to 2 hours of one core.
inline constexpr double kDefaultMaxWork = 2e9;
/// Default bound on the values (rows x columns) of one table (`--max-values`): some 100 MB of
/// CSV at about 20 characters a value, 40 MB as doubles in Python. The Section 6 closed loops
/// hold 5.8e4 (planar, 48 columns) and 1.5e5 (spatial, 122 columns) at 10 ms, the spatial one
/// 1.5e6 at 1 kHz.
inline constexpr double kDefaultMaxValues = 5e6;
/// Most feedforward steps the governed path's table may take when a scenario is read
/// (`controller.governor`: the task at each rate down to min_rate), some 10 to 60 s of one
/// core: the planar task at 1 ms needs 2.2e6 at most.
inline constexpr double kMaxGovernorSteps = 2e7;
/// Largest dense workspace a solver may allocate, bytes.
inline constexpr std::size_t kMaxWorkspaceBytes = std::size_t{2} << 30;
/// Longest piece of the input echoed in an error message, characters.
inline constexpr std::size_t kMaxEcho = 60;
/// The ranges of the gain design's options, for every front end (the CLI's design-gains options,
/// Python's design_gains arguments): every input's weight W_u (1/N^2), the noise weight, the
/// spectral radius bound's least value, the most iterations.
inline constexpr double kMinInputWeight = 1e-12, kMaxInputWeight = 1e12;
inline constexpr double kMaxNoiseWeight = 1e12;
inline constexpr double kMinSpectralRadius = 1e-6;
inline constexpr int kMaxDesignIterations = 10000;

}  // namespace underact::limits
