// Dense linear algebra the fit needs (symmetric eigen-decomposition, linear solves), behind a
// plain std::vector interface so that Eigen's heavy solver templates are compiled in ONE
// translation unit (linalg.cpp) instead of every file that fits something.
#pragma once
#include <vector>

namespace blanch::fitting {

/// Eigen-decomposition of a symmetric n×n matrix (row-major). Eigenvalues in decreasing
/// order; vectors[k] is the unit eigenvector of values[k].
struct SymmetricEigen {
    std::vector<double> values;
    std::vector<std::vector<double>> vectors;
};
SymmetricEigen symmetric_eigen(const std::vector<double>& a, int n);

/// Solves A X = B for a square n×n A (row-major) and n×m right-hand sides B (row-major),
/// with full pivoting (the spline's saddle-point system is indefinite). Returns X
/// (row-major, n×m). Throws std::runtime_error if A is singular.
std::vector<double> solve_linear(const std::vector<double>& a, int n, const std::vector<double>& b,
                                 int m);

/// The inverse of a square n×n matrix (row-major), by LU with partial pivoting (the
/// leave-one-out residuals of a spline need its diagonal). Throws std::runtime_error if A is
/// singular.
std::vector<double> invert_matrix(const std::vector<double>& a, int n);

}  // namespace blanch::fitting
