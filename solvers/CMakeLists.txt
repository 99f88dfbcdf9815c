# Time integration only: no tyre, beam or curve in here.
add_library(monovbi_solvers
  integrator.cpp
  klu_solver.cpp
  generalized_alpha.cpp
  staggered_newmark.cpp
  sundials_handles.cpp
  newton_matrix.cpp
  segmented_output.cpp
  sundials_support.cpp
  second_order_newton.cpp
  ida_integrator.cpp
  arkode_integrator.cpp
)
monovbi_layer(monovbi_solvers solvers solvers)
# KLU through SUNDIALS' own target for it (its include directory and libraries), which the
# installed package then finds again through find_dependency(SUNDIALS).
target_link_libraries(monovbi_solvers
  PUBLIC monovbi_core Eigen3::Eigen
  PRIVATE fmt::fmt SUNDIALS::KLU
          SUNDIALS::idas SUNDIALS::arkode SUNDIALS::nvecserial
          SUNDIALS::sunmatrixsparse SUNDIALS::sunlinsolklu)
target_compile_options(monovbi_solvers PRIVATE ${MONOVBI_WARNINGS})
