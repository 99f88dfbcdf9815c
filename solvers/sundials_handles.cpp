#include "solvers/sundials_handles.hpp"

#include <cmath>
#include <cstdlib>

#include <arkode/arkode_arkstep.h>
#include <fmt/format.h>
#include <idas/idas.h>
#include <idas/idas_ls.h>
#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include "solvers/integrator.hpp"

namespace monovbi::sundials_support {

// ---------------------------------------------------------------------------------------------
// Return codes

namespace {

/// The *GetReturnFlagName functions return a malloc'ed string that the caller must free.
std::string take_c_string(char* name) {
  if (name == nullptr) return {};
  std::string copy(name);
  std::free(name);
  return copy;
}

std::string linear_solver_flag_name(int flag) {
  switch (flag) {
    case SUNLS_SUCCESS: return "SUNLS_SUCCESS";
    case SUNLS_MEM_NULL: return "SUNLS_MEM_NULL";
    case SUNLS_ILL_INPUT: return "SUNLS_ILL_INPUT";
    case SUNLS_MEM_FAIL: return "SUNLS_MEM_FAIL";
    case SUNLS_PACKAGE_FAIL_UNREC: return "SUNLS_PACKAGE_FAIL_UNREC";
    case SUNLS_PACKAGE_FAIL_REC: return "SUNLS_PACKAGE_FAIL_REC";
    case SUNLS_LUFACT_FAIL: return "SUNLS_LUFACT_FAIL";
    default: return fmt::format("SUNLS_{}", flag);
  }
}

std::string matrix_flag_name(int flag) {
  switch (flag) {
    case SUNMAT_SUCCESS: return "SUNMAT_SUCCESS";
    case SUNMAT_ILL_INPUT: return "SUNMAT_ILL_INPUT";
    case SUNMAT_MEM_FAIL: return "SUNMAT_MEM_FAIL";
    case SUNMAT_OPERATION_FAIL: return "SUNMAT_OPERATION_FAIL";
    default: return fmt::format("SUNMAT_{}", flag);
  }
}

std::string describe(const char* call, const std::string& flag, const FailureSite& site) {
  std::string what = fmt::format("{} failed with {}", call, flag);
  if (!std::isnan(site.time)) what += fmt::format(" at t = {:.9g} s", site.time);
  if (!site.component.empty()) what += fmt::format(" (largest local error: {})", site.component);
  if (!site.detail.empty()) what += ": " + site.detail;
  return what;
}

}  // namespace

std::string flag_name(Module module, int flag) {
  switch (module) {
    case Module::ida: return take_c_string(IDAGetReturnFlagName(flag));
    case Module::ida_linear_solver: return take_c_string(IDAGetLinReturnFlagName(flag));
    case Module::arkode: return take_c_string(ARKStepGetReturnFlagName(flag));
    case Module::arkode_linear_solver: return take_c_string(ARKStepGetLinReturnFlagName(flag));
    case Module::linear_solver: return linear_solver_flag_name(flag);
    case Module::matrix: return matrix_flag_name(flag);
  }
  return fmt::format("FLAG_{}", flag);
}

void throw_failure(int flag, const char* call, Module module, const FailureSite& site) {
  const std::string name = flag_name(module, flag);
  throw SolverError(site.time, site.component, name, describe(call, name, site));
}

int check(int flag, const char* call, Module module, const FailureSite& site) {
  if (flag < 0) throw_failure(flag, call, module, site);
  return flag;
}

void throw_creation_failure(const char* call) {
  const std::string flag = "CREATE_FAILED";
  FailureSite site;
  site.detail = "returned NULL";
  throw SolverError(site.time, "", flag, describe(call, flag, site));
}

void MessageLog::handler(int error_code, const char* module, const char* function, char* message,
                         void* user_data) {
  if (error_code >= 0) return;  // warnings: the integrator carries on
  auto& log = *static_cast<MessageLog*>(user_data);
  log.last_error_ = fmt::format("[{} {}] {}", module ? module : "", function ? function : "",
                                message ? message : "");
}

// ---------------------------------------------------------------------------------------------
// Owning handles

Context::Context() {
  if (SUNContext_Create(nullptr, &context_) != 0) throw_creation_failure("SUNContext_Create");
}

Context::~Context() { SUNContext_Free(&context_); }

void VectorDeleter::operator()(N_Vector v) const noexcept { N_VDestroy(v); }
void MatrixDeleter::operator()(SUNMatrix m) const noexcept { SUNMatDestroy(m); }
void LinearSolverDeleter::operator()(SUNLinearSolver s) const noexcept { SUNLinSolFree(s); }

OwnedVector make_vector(Index length, SUNContext context) {
  OwnedVector v(require(N_VNew_Serial(length, context), "N_VNew_Serial"));
  N_VConst(0.0, v.get());
  return v;
}

// ---------------------------------------------------------------------------------------------
// Eigen views

Eigen::Map<Vector> view(N_Vector v) {
  return Eigen::Map<Vector>(N_VGetArrayPointer(v), N_VGetLength(v));
}

void join(const Vector& first, const Vector& second, N_Vector y) {
  auto all = view(y);
  all.head(first.size()) = first;
  all.tail(second.size()) = second;
}

void split(N_Vector y, Vector& first, Vector& second) {
  const auto all = view(y);
  first = all.head(first.size());
  second = all.tail(second.size());
}

}  // namespace monovbi::sundials_support
