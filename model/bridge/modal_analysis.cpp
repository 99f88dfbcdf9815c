#include "model/bridge/modal_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <random>
#include <stdexcept>

#include <Eigen/SparseCholesky>
#include <Spectra/SymEigsShiftSolver.h>
#include <fmt/format.h>

#include "model/bridge/frame_element.hpp"

namespace monovbi {

std::string_view to_string(ModeKind kind) {
  switch (kind) {
    case ModeKind::vertical: return "vertical";
    case ModeKind::lateral: return "lateral";
    case ModeKind::torsional: return "torsional";
    case ModeKind::axial: return "axial";
    case ModeKind::pier: return "pier";
  }
  return "?";
}

namespace {

// The shift σ of the factorization, in (rad/s)²: just below zero, so that A − σI stays
// positive definite even for a free (zero-frequency) mode, and near the lowest bridge
// modes (ω² of a few s⁻² and up) so that Lanczos meets them first.
constexpr double kShift = -1.0;
// Spectra's relative residual tolerance; the eigenvalues converge to about its square.
constexpr double kTolerance = 1e-10;
constexpr Index kMaxRestarts = 1000;
// A mode above the highest returned one by less than this (relative to its distance from
// σ) counts as a tie: the Sturm count checks the modes up to there.
constexpr double kTieMargin = 1e-8;
constexpr int kMaxSturmRounds = 10;

using Factorization = Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower>;

// A Krylov basis of about twice the modes asked for would span most of a small model:
// there a dense solver is cheaper and exact.
bool dense_is_cheaper(Index unknowns, Index count) { return unknowns <= 2 * count + 40; }

// A fixed pseudo-random start: runs are repeatable, and no mode is orthogonal to it by
// the bridge's symmetry (as one of a constant vector would be).
Vector start_vector(Index n) {
  std::mt19937_64 bits(20261216);
  Vector v(n);
  for (double& x : v) x = static_cast<double>(bits() >> 11) * 0x1p-53 - 0.5;
  return v;
}

std::string_view to_string(Spectra::CompInfo info) {
  switch (info) {
    case Spectra::CompInfo::Successful: return "successful";
    case Spectra::CompInfo::NotComputed: return "not computed";
    case Spectra::CompInfo::NotConverging: return "not converging";
    case Spectra::CompInfo::NumericalIssue: return "numerical issue";
  }
  return "?";
}

// (A − σI)⁻¹ on the complement of the modes already found, y = P (A − σI)⁻¹ P x with
// P = I − X Xᵀ: the found modes map to 0, so Lanczos converges to the next ones.
class DeflatedShiftInvert {
 public:
  using Scalar = double;

  DeflatedShiftInvert(const Factorization& factor, const Eigen::MatrixXd& found, double shift)
      : factor_(factor), found_(found), shift_(shift) {}

  [[nodiscard]] Eigen::Index rows() const { return factor_.rows(); }
  [[nodiscard]] Eigen::Index cols() const { return factor_.cols(); }

  // The factorization belongs to one shift: Spectra only confirms it.
  void set_shift(double shift) const {
    if (shift != shift_) throw std::logic_error("modal analysis: the factorization is of another shift");
  }

  [[nodiscard]] Vector project(const Vector& v) const { return v - found_ * (found_.transpose() * v); }

  void perform_op(const double* x_in, double* y_out) const {
    const Eigen::Map<const Vector> x(x_in, rows());
    Eigen::Map<Vector>(y_out, rows()) = project(factor_.solve(project(x)));
  }

 private:
  const Factorization& factor_;
  const Eigen::MatrixXd& found_;
  double shift_;
};

void classify(const Bridge& bridge, Mode& mode) {
  const Vector& m = bridge.mass();
  for (Index i = 0; i < mode.shape.size(); ++i) {
    const double energy = m[i] * mode.shape[i] * mode.shape[i];
    if (bridge.is_substructure(i)) {
      mode.pier_share += energy;
      continue;
    }
    switch (bridge.nodal_dof(i)) {
      case kUz: case kRy: mode.vertical_share += energy; break;
      case kUy: case kRz: mode.lateral_share += energy; break;
      case kRx: mode.torsional_share += energy; break;
      default: mode.axial_share += energy; break;
    }
  }
  const std::array<std::pair<double, ModeKind>, 5> shares{
      {{mode.vertical_share, ModeKind::vertical}, {mode.lateral_share, ModeKind::lateral},
       {mode.torsional_share, ModeKind::torsional}, {mode.axial_share, ModeKind::axial},
       {mode.pier_share, ModeKind::pier}}};
  mode.kind = std::max_element(shares.begin(), shares.end())->second;
}

}  // namespace

struct LowestModes::Eigenproblem {
  Vector inv_sqrt_m;
  SparseMatrix A;              // M^-½ K M^-½: the standard symmetric problem A x = ω² x
  Factorization factor;        // of A − σI
  Vector values;               // ω² of the modes found so far, in the order found
  Eigen::MatrixXd vectors;     // their orthonormal x = M^½ φ, one column each
  Index verified = 0;          // the lowest `verified` of them are proven the lowest modes

  explicit Eigenproblem(const Bridge& bridge)
      : inv_sqrt_m(bridge.mass().cwiseSqrt().cwiseInverse()),
        A(inv_sqrt_m.asDiagonal() * bridge.stiffness() * inv_sqrt_m.asDiagonal()) {}

  [[nodiscard]] Index size() const { return A.rows(); }
  [[nodiscard]] Index found() const { return values.size(); }

  [[nodiscard]] SparseMatrix shifted(double shift) const {
    SparseMatrix identity(size(), size());
    identity.setIdentity();
    return A - shift * identity;
  }

  void solve_dense() {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver{Eigen::MatrixXd(A)};
    if (solver.info() != Eigen::Success) throw std::runtime_error("modal analysis: dense eigensolver failed");
    values = solver.eigenvalues();
    vectors = solver.eigenvectors();
    verified = size();
  }

  // The `more` modes nearest σ among those not found yet.
  void find(Index more) {
    if (factor.rows() == 0) {
      factor.compute(shifted(kShift));
      if (factor.info() != Eigen::Success)
        throw std::runtime_error(fmt::format("modal analysis: K − σM (σ = {} s⁻²) could not be factorized", kShift));
    }
    const Index ncv = std::min(size() - found(), 2 * more + 20);
    DeflatedShiftInvert op(factor, vectors, kShift);
    Spectra::SymEigsShiftSolver<DeflatedShiftInvert> lanczos(op, more, ncv, kShift);
    const Vector start = op.project(start_vector(size()));
    lanczos.init(start.data());
    lanczos.compute(Spectra::SortRule::LargestMagn, kMaxRestarts, kTolerance, Spectra::SortRule::SmallestAlge);
    if (lanczos.info() != Spectra::CompInfo::Successful)
      throw std::runtime_error(fmt::format("modal analysis: shift-invert Lanczos for {} modes of {} unknowns: {}",
                                           more, size(), to_string(lanczos.info())));
    const Index before = found();
    values.conservativeResize(before + more);
    values.tail(more) = lanczos.eigenvalues();
    vectors.conservativeResize(size(), before + more);
    vectors.rightCols(more) = lanczos.eigenvectors();
  }

  // Sturm: the number of negative pivots of LDLᵀ = A − μI (a congruence) is the number of
  // eigenvalues below μ.
  [[nodiscard]] Index count_below(double mu) const {
    const Factorization ldlt(shifted(mu));
    if (ldlt.info() != Eigen::Success)
      throw std::runtime_error(fmt::format("modal analysis: the Sturm count at {} s⁻² failed", mu));
    return (ldlt.vectorD().array() < 0.0).count();
  }

  void extend_to(Index count) {
    if (count <= verified) return;
    if (dense_is_cheaper(size() - found(), count - found())) return solve_dense();
    if (found() < count) find(count - found());
    for (int round = 0; round < kMaxSturmRounds; ++round) {
      std::vector<double> sorted(values.begin(), values.end());
      std::sort(sorted.begin(), sorted.end());
      const double highest = sorted[count - 1];
      const double mu = highest + kTieMargin * (highest - kShift);
      const Index missed = count_below(mu) - std::count_if(sorted.begin(), sorted.end(), [&](double v) { return v < mu; });
      if (missed <= 0) {
        verified = count;
        return;
      }
      if (dense_is_cheaper(size() - found(), missed)) return solve_dense();
      find(missed);  // repeated frequencies that one Krylov space holds only once
    }
    throw std::runtime_error(fmt::format("modal analysis: the lowest {} modes still miss some after {} Sturm checks",
                                         count, kMaxSturmRounds));
  }
};

LowestModes::LowestModes(const Bridge& bridge) : bridge_(bridge), problem_(std::make_unique<Eigenproblem>(bridge)) {}

LowestModes::~LowestModes() = default;

std::vector<Mode> LowestModes::lowest(int count) {
  Eigenproblem& p = *problem_;
  const Index wanted = std::min<Index>(std::max(count, 0), p.size());
  if (wanted > kMaxModes)
    throw ModeLimitError(fmt::format("modal analysis: {} modes asked for, more than the limit of {}", wanted, kMaxModes));
  p.extend_to(wanted);

  std::vector<Index> order(p.found());
  std::iota(order.begin(), order.end(), Index{0});
  std::stable_sort(order.begin(), order.end(), [&](Index a, Index b) { return p.values[a] < p.values[b]; });
  std::vector<Mode> modes;
  for (Index j = 0; j < wanted; ++j) {
    Vector x = p.vectors.col(order[j]);
    Index largest = 0;
    x.cwiseAbs().maxCoeff(&largest);
    if (x[largest] < 0) x = -x;  // a fixed sign: the largest component positive
    Mode mode;
    mode.frequency_hz = std::sqrt(std::max(p.values[order[j]], 0.0)) / (2 * std::numbers::pi);
    mode.shape = p.inv_sqrt_m.cwiseProduct(x);  // φᵀMφ = xᵀx = 1
    classify(bridge_, mode);
    modes.push_back(std::move(mode));
  }
  return modes;
}

std::vector<Mode> modal_analysis(const Bridge& bridge, int count) { return LowestModes(bridge).lowest(count); }

}  // namespace monovbi
