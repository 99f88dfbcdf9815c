# Physics only: no SUNDIALS, no time stepping in here.
add_library(monovbi_model
  alignment.cpp
  frame_element.cpp
  bridge.cpp
  modal_analysis.cpp
  reduced_bridge.cpp
  force_recovery.cpp
  motion_law.cpp
  vehicle.cpp
  monorail.cpp
  csv.cpp
  spectra.cpp
  spectral_sampling.cpp
  measured_profiles.cpp
  irregularity.cpp
  coupled_system.cpp
)
monovbi_layer(monovbi_model model model)
target_include_directories(monovbi_model PRIVATE ${SPECTRA_INCLUDE_DIR})
target_link_libraries(monovbi_model PUBLIC monovbi_core Eigen3::Eigen PRIVATE fmt::fmt)
target_compile_options(monovbi_model PRIVATE ${MONOVBI_WARNINGS})
