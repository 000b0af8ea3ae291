// The one translation unit that instantiates Eigen's solvers (see linalg.h for why).
#include "fitting/linalg.h"

#include <Eigen/Dense>
#include <stdexcept>

namespace blanch::fitting {

SymmetricEigen symmetric_eigen(const std::vector<double>& a, int n) {
    Eigen::MatrixXd m(n, n);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) m(i, j) = 0.5 * (a[size_t(i) * n + j] + a[size_t(j) * n + i]);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(m);
    if (solver.info() != Eigen::Success)
        throw std::runtime_error("symmetric eigen-decomposition failed");
    SymmetricEigen out;
    // Eigen sorts increasingly; the fit wants the principal direction first.
    for (int k = n - 1; k >= 0; --k) {
        out.values.push_back(solver.eigenvalues()(k));
        std::vector<double> v(n);
        for (int i = 0; i < n; ++i) v[i] = solver.eigenvectors()(i, k);
        out.vectors.push_back(std::move(v));
    }
    return out;
}

std::vector<double> solve_linear(const std::vector<double>& a, int n, const std::vector<double>& b,
                                 int m) {
    Eigen::MatrixXd am(n, n), bm(n, m);
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) am(i, j) = a[size_t(i) * n + j];
        for (int j = 0; j < m; ++j) bm(i, j) = b[size_t(i) * m + j];
    }
    Eigen::FullPivLU<Eigen::MatrixXd> lu(am);
    if (!lu.isInvertible()) throw std::runtime_error("singular linear system");
    Eigen::MatrixXd x = lu.solve(bm);
    std::vector<double> out(size_t(n) * m);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < m; ++j) out[size_t(i) * m + j] = x(i, j);
    return out;
}

std::vector<double> invert_matrix(const std::vector<double>& a, int n) {
    Eigen::MatrixXd am(n, n);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) am(i, j) = a[size_t(i) * n + j];
    Eigen::FullPivLU<Eigen::MatrixXd> lu(am);
    if (!lu.isInvertible()) throw std::runtime_error("singular linear system");
    Eigen::MatrixXd inv = lu.inverse();
    std::vector<double> out(size_t(n) * n);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) out[size_t(i) * n + j] = inv(i, j);
    return out;
}

}  // namespace blanch::fitting
