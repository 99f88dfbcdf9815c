# The installed package: the monovbi command, the layers' static libraries and headers, the data
# files the command reads (found from the executable's place, docs/install.md), the docs, and
# monovbiConfig.cmake for find_package(monovbi), with the targets monovbi::core, ::model,
# ::solvers, ::analysis, ::app and ::monovbi (the command).
include(CMakePackageConfigHelpers)

get_property(monovbi_exported_targets GLOBAL PROPERTY MONOVBI_EXPORTED_TARGETS)
install(TARGETS ${monovbi_exported_targets} monovbi EXPORT monovbiTargets
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

set(MONOVBI_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/monovbi)
install(EXPORT monovbiTargets NAMESPACE monovbi:: DESTINATION ${MONOVBI_INSTALL_CMAKEDIR})

# find_dependency for every package whose targets the exported ones name (the static
# libraries carry their private dependencies as link-only entries).
get_target_property(monovbi_app_definitions monovbi_app INTERFACE_COMPILE_DEFINITIONS)
if("MONOVBI_MPI=1" IN_LIST monovbi_app_definitions)
  set(MONOVBI_PACKAGE_MPI ON)
else()
  set(MONOVBI_PACKAGE_MPI OFF)
endif()
if("MONOVBI_HDF5=1" IN_LIST monovbi_app_definitions)
  set(MONOVBI_PACKAGE_HDF5 ON)
else()
  set(MONOVBI_PACKAGE_HDF5 OFF)
endif()
configure_package_config_file(cmake/monovbiConfig.cmake.in ${PROJECT_BINARY_DIR}/monovbiConfig.cmake
                              INSTALL_DESTINATION ${MONOVBI_INSTALL_CMAKEDIR})
# Any later 0.x release is not promised to be compatible: the same minor version only.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/monovbiConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/monovbiConfig.cmake ${PROJECT_BINARY_DIR}/monovbiConfigVersion.cmake
        DESTINATION ${MONOVBI_INSTALL_CMAKEDIR})

# Data files, laid out as in the source tree under share/monovbi: the scenarios, the scripts
# the command runs, and the validation inputs (validation/example.toml names
# ../scenarios/jiaoxin.toml).
set(MONOVBI_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/monovbi)
install(DIRECTORY scenarios DESTINATION ${MONOVBI_INSTALL_DATADIR} FILES_MATCHING PATTERN "*.toml")
install(FILES scripts/plot_irregularity.py scripts/plot_validation.py scripts/plot_calibration.py scripts/quicklook.py scripts/read_results_h5.py
        DESTINATION ${MONOVBI_INSTALL_DATADIR}/scripts)
install(FILES validation/example.toml DESTINATION ${MONOVBI_INSTALL_DATADIR}/validation)
install(DIRECTORY validation/measured validation/history DESTINATION ${MONOVBI_INSTALL_DATADIR}/validation
        FILES_MATCHING PATTERN "*.csv")
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
