# Physics only: no SUNDIALS, no time stepping in here.
add_library(monovbi_model
  # The track: the alignment's curve and cant, and the irregularity along it.
  track/alignment.cpp
  track/csv.cpp
  track/spectra.cpp
  track/spectral_sampling.cpp
  track/measured_profiles.cpp
  track/irregularity.cpp
  # The bridge: its elements, piers and bearings, its modes and its reduced form.
  bridge/frame_element.cpp
  bridge/bridge.cpp
  bridge/modal_analysis.cpp
  bridge/reduced_bridge.cpp
  # The vehicles: the monorail train, the validation vehicles and the motion along the track.
  vehicle/motion_law.cpp
  vehicle/vehicle.cpp
  vehicle/monorail.cpp
  vehicle/vehicle_modes.cpp
  # Where they meet: the coupled system and the bridge's forces recovered from it.
  coupled_system.cpp
  force_recovery.cpp
)
monovbi_layer(monovbi_model model model)
target_include_directories(monovbi_model PRIVATE ${SPECTRA_INCLUDE_DIR})
target_link_libraries(monovbi_model PUBLIC monovbi_core Eigen3::Eigen PRIVATE fmt::fmt)
target_compile_options(monovbi_model PRIVATE ${MONOVBI_WARNINGS})
