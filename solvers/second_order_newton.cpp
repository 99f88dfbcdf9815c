#include "solvers/second_order_newton.hpp"

#include <algorithm>
#include <optional>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include "solvers/klu_solver.hpp"
#include "solvers/sundials_support.hpp"

namespace monovbi::sundials_support {

namespace {

/// A SUNMatrix of the block form: its coefficients over the shared tangent blocks.
struct BlockMatrix {
  TangentStore* store;
  BlockForm form;
  std::uint64_t version = 0;  ///< the store's version when the blocks were written for it
};

BlockMatrix& content_of(SUNMatrix A) { return *static_cast<BlockMatrix*>(A->content); }

void destroy_matrix(SUNMatrix A) {
  if (A == nullptr) return;
  delete static_cast<BlockMatrix*>(A->content);
  A->content = nullptr;
  SUNMatFreeEmpty(A);
}

SUNMatrix new_block_matrix(TangentStore& store, SUNContext context);

SUNMatrix clone_matrix(SUNMatrix A) {
  SUNMatrix B = new_block_matrix(*content_of(A).store, A->sunctx);
  return B;
}

int zero_matrix(SUNMatrix A) {
  content_of(A).form = BlockForm{.rows = content_of(A).form.rows};
  return SUNMAT_SUCCESS;
}

int copy_matrix(SUNMatrix A, SUNMatrix B) {
  if (content_of(A).store != content_of(B).store) return SUNMAT_ILL_INPUT;
  content_of(B).form = content_of(A).form;
  content_of(B).version = content_of(A).version;
  return SUNMAT_SUCCESS;
}

/// A ← c·A + I. The identity's lower block is L⁻¹·M·I, so it needs L = M.
int scale_add_identity(double c, SUNMatrix A) {
  BlockForm& f = content_of(A).form;
  if (f.rows != BlockForm::RowScale::mass) return SUNMAT_OPERATION_FAIL;
  f = {c * f.a + 1.0, c * f.b, c * f.k, c * f.c, c * f.m + 1.0, f.rows};
  return SUNMAT_SUCCESS;
}

/// y = A x: [a·x₁ + b·x₂; L⁻¹(k·∂r/∂u·x₁ + c·∂r/∂v·x₂ + m·M·x₂)].
int multiply_matrix(SUNMatrix A, N_Vector x, N_Vector y) {
  const BlockMatrix& matrix = content_of(A);
  const TangentStore& store = *matrix.store;
  const BlockForm& f = matrix.form;
  const Vector& mass = store.system->mass_diagonal();
  const Index n = mass.size();
  const auto x1 = view(x).head(n), x2 = view(x).tail(n);
  Vector lower = f.k * (store.by_u * x1) + f.c * (store.by_v * x2) + f.m * mass.cwiseProduct(x2);
  if (f.rows == BlockForm::RowScale::mass) lower = lower.cwiseQuotient(mass);
  view(y).head(n) = f.a * x1 + f.b * x2;
  view(y).tail(n) = lower;
  return SUNMAT_SUCCESS;
}

SUNMatrix new_block_matrix(TangentStore& store, SUNContext context) {
  SUNMatrix A = require(SUNMatNewEmpty(context), "SUNMatNewEmpty");
  A->content = new BlockMatrix{.store = &store, .form = {}};
  A->ops->getid = [](SUNMatrix) { return SUNMATRIX_CUSTOM; };
  A->ops->clone = clone_matrix;
  A->ops->destroy = destroy_matrix;
  A->ops->zero = zero_matrix;
  A->ops->copy = copy_matrix;
  A->ops->scaleaddi = scale_add_identity;
  A->ops->matvec = multiply_matrix;
  return A;
}

}  // namespace

/// The linear solver's state: S on the tangent's pattern, its KLU factors, scratch.
struct SchurSolver {
  SchurSolver(TangentStore& tangents, CallbackGuard& errors) : store(&tangents), guard(&errors) {}

  TangentStore* store;
  CallbackGuard* guard;
  KluSolver klu;
  SparseMatrix S;
  std::vector<Index> diagonal;  // position of S(j, j) in S's values
  std::optional<std::uint64_t> analyzed_epoch;
  Vector rhs;
  long setups = 0;
  long solves = 0;
  int last_flag = SUNLS_SUCCESS;

  /// S takes the blocks' common pattern and KLU analyses it.
  void adopt_pattern() {
    const SparseMatrix &K = store->by_u, &C = store->by_v;
    const Index n = K.cols();
    const bool same = K.isCompressed() && C.isCompressed() && C.cols() == n && C.nonZeros() == K.nonZeros() &&
                      std::equal(K.outerIndexPtr(), K.outerIndexPtr() + n + 1, C.outerIndexPtr()) &&
                      std::equal(K.innerIndexPtr(), K.innerIndexPtr() + K.nonZeros(), C.innerIndexPtr());
    if (!same) throw std::logic_error("tangent_blocks: ∂r/∂u and ∂r/∂v have different patterns");
    S = K;
    diagonal.resize(static_cast<std::size_t>(n));
    for (Index j = 0; j < n; ++j) {
      const Index* begin = S.innerIndexPtr() + S.outerIndexPtr()[j];
      const Index* end = S.innerIndexPtr() + S.outerIndexPtr()[j + 1];
      const Index* found = std::lower_bound(begin, end, j);
      if (found == end || *found != j)
        throw std::logic_error(fmt::format("tangent: diagonal entry {} not stored", j));
      diagonal[static_cast<std::size_t>(j)] = found - S.innerIndexPtr();
    }
    klu.analyze(S);
    analyzed_epoch = store->epoch;
  }

  /// S = a·m·M + a·c·∂r/∂v − b·k·∂r/∂u, factored.
  void setup(const BlockMatrix& A) {
    const BlockForm& f = A.form;
    if (A.version != store->version) throw std::logic_error("Newton matrix refers to an older tangent");
    if (f.a == 0.0) throw std::logic_error("Newton matrix without its identity block");
    if (!analyzed_epoch || *analyzed_epoch != store->epoch || S.nonZeros() != store->by_u.nonZeros())
      adopt_pattern();
    const double* K = store->by_u.valuePtr();
    const double* C = store->by_v.valuePtr();
    double* s = S.valuePtr();
    const double by_u = -f.b * f.k, by_v = f.a * f.c, by_mass = f.a * f.m;
    for (Index e = 0; e < S.nonZeros(); ++e) s[e] = by_v * C[e] + by_u * K[e];
    const Vector& mass = store->system->mass_diagonal();
    for (std::size_t j = 0; j < diagonal.size(); ++j) s[diagonal[j]] += by_mass * mass[static_cast<Index>(j)];
    ++setups;
    klu.factor(S);
  }

  /// y = S⁻¹(a·L·g − k·∂r/∂u·f), x = (f − b·y)/a.
  void solve(const BlockMatrix& A, N_Vector x, N_Vector b) {
    const BlockForm& f = A.form;
    const Vector& mass = store->system->mass_diagonal();
    const Index n = mass.size();
    const auto top = view(b).head(n), bottom = view(b).tail(n);
    rhs.resize(n);
    rhs.noalias() = store->by_u * top;
    if (f.rows == BlockForm::RowScale::mass)
      rhs = f.a * mass.cwiseProduct(bottom) - f.k * rhs;
    else
      rhs = f.a * bottom - f.k * rhs;
    klu.solve(rhs);
    view(x).head(n) = (top - f.b * rhs) / f.a;  // before x's tail, in case x is b
    view(x).tail(n) = rhs;
    ++solves;
  }
};

namespace {

SchurSolver& solver_of(SUNLinearSolver S) { return *static_cast<SchurSolver*>(S->content); }

/// Runs body; a singular S is a recoverable failure (the integrator retries with a smaller
/// step), anything else unrecoverable, kept by the guard for the SolverError.
template <class Body>
int run_reporting(SchurSolver& solver, Body&& body) {
  try {
    body();
    solver.last_flag = SUNLS_SUCCESS;
  } catch (const KluError& error) {
    solver.last_flag = error.status == 1 ? SUNLS_LUFACT_FAIL : SUNLS_PACKAGE_FAIL_UNREC;
    if (solver.last_flag < 0) solver.guard->keep(std::current_exception());
  } catch (...) {
    solver.last_flag = SUNLS_PACKAGE_FAIL_UNREC;
    solver.guard->keep(std::current_exception());
  }
  return solver.last_flag;
}

}  // namespace

SecondOrderNewton::SecondOrderNewton(const SecondOrderSystem& system, SUNContext context,
                                     CallbackGuard& guard)
    : schur_(std::make_unique<SchurSolver>(store_, guard)), matrix_(new_block_matrix(store_, context)) {
  store_.system = &system;
  SUNLinearSolver linear = require(SUNLinSolNewEmpty(context), "SUNLinSolNewEmpty");
  linear->content = schur_.get();  // not owned
  SUNLinearSolver_Ops ops = linear->ops;
  ops->gettype = [](SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; };
  ops->getid = [](SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; };
  // The analysis and factors stay valid across a restart: KLU analyses again only when the
  // tangent's pattern changes.
  ops->initialize = [](SUNLinearSolver) { return static_cast<int>(SUNLS_SUCCESS); };
  ops->setup = [](SUNLinearSolver self, SUNMatrix A) {
    SchurSolver& solver = solver_of(self);
    return run_reporting(solver, [&] { solver.setup(content_of(A)); });
  };
  ops->solve = [](SUNLinearSolver self, SUNMatrix A, N_Vector x, N_Vector b, realtype) {
    SchurSolver& solver = solver_of(self);
    return run_reporting(solver, [&] { solver.solve(content_of(A), x, b); });
  };
  ops->lastflag = [](SUNLinearSolver self) { return static_cast<sunindextype>(solver_of(self).last_flag); };
  ops->free = [](SUNLinearSolver self) {
    self->content = nullptr;
    SUNLinSolFreeEmpty(self);
    return static_cast<int>(SUNLS_SUCCESS);
  };
  solver_.reset(linear);
}

SecondOrderNewton::~SecondOrderNewton() = default;

void SecondOrderNewton::MatrixDeleter::operator()(SUNMatrix A) const noexcept { SUNMatDestroy(A); }
void SecondOrderNewton::SolverDeleter::operator()(SUNLinearSolver S) const noexcept { SUNLinSolFree(S); }

void SecondOrderNewton::write(SUNMatrix J, double te, const Vector& u, const Vector& v,
                              const BlockForm& form) {
  BlockMatrix& matrix = content_of(J);
  if (matrix.store != &store_) throw std::logic_error("Newton matrix of another solver");
  store_.system->tangent_blocks(te, u, v, store_.by_u, store_.by_v);
  store_.epoch = store_.system->pattern_epoch(te);
  matrix.form = form;
  matrix.version = ++store_.version;
}

long SecondOrderNewton::factorizations() const { return schur_->setups; }
long SecondOrderNewton::symbolic_analyses() const { return schur_->klu.symbolic_analyses(); }
long SecondOrderNewton::solves() const { return schur_->solves; }

const BlockForm& SecondOrderNewton::form_of(SUNMatrix A) { return content_of(A).form; }

}  // namespace monovbi::sundials_support
