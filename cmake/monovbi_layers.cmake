# Targets of the layers (core, model, solvers, analysis, app) and the include paths that keep
# their boundaries real.
#
# Each layer folder gets an include root of its own in the build tree, holding a single link
# named after the folder that points at its sources: build/include_roots/model/model ->
# model/. A target sees a layer's headers only through that root, so `#include "model/…"`
# compiles where monovbi_model is linked and fails to compile everywhere else (in solvers/,
# say), whatever the relative placement of the folders in the source tree. Installed, every
# header lives under one root, include/monovbi (tests/CMakeLists.txt checks both).

include(GNUInstallDirs)

# The directory that installed headers are found under, `#include "model/bridge/bridge.hpp"`.
set(MONOVBI_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/monovbi)

# monovbi_layer(<target> <folder> <export-name>)
#   <folder>/'s headers on <target>'s include path and on that of whatever links it, and
#   nothing else of the source tree; its headers installed under include/monovbi/<folder>;
#   the target aliased and exported as monovbi::<export-name>.
function(monovbi_layer target folder export_name)
  set(root ${PROJECT_BINARY_DIR}/include_roots/${folder})
  if(NOT IS_SYMLINK ${root}/${folder})
    file(MAKE_DIRECTORY ${root})
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${folder} ${root}/${folder} SYMBOLIC)
  endif()
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "INTERFACE_LIBRARY")
    set(scope INTERFACE)
  else()
    set(scope PUBLIC)
  endif()
  target_include_directories(${target} ${scope}
    $<BUILD_INTERFACE:${root}> $<INSTALL_INTERFACE:${MONOVBI_INSTALL_INCLUDEDIR}>)
  add_library(monovbi::${export_name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${export_name})
  set_property(GLOBAL APPEND PROPERTY MONOVBI_EXPORTED_TARGETS ${target})
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${folder}/ DESTINATION ${MONOVBI_INSTALL_INCLUDEDIR}/${folder}
          FILES_MATCHING PATTERN "*.hpp")
endfunction()
