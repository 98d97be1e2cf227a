# `cmake --install` and the ratslam CMake package (find_package(ratslam) -> ratslam::ratslam).
#
# Installed layout (under CMAKE_INSTALL_PREFIX):
#   bin/ratslam                           the command-line program
#   lib/libratslam_{slam,io,frontends,...}.a, libratslam_engine*.a   one per layer
#   include/ratslam/host/{common,slam,io,pipeline,synth,eval,...}/*.hpp   host headers (not cli/, live_view/)
#   include/ratslam/engine/*.hpp          the engine's public headers
#   lib/cmake/ratslam/ratslamConfig.cmake, ratslamConfigVersion.cmake, ratslamTargets*.cmake
#
# Consumers include host headers exactly as this tree does ("slam/system.hpp": the targets'
# include directory is include/ratslam/host) and engine headers as "ratslam/engine/...".
# The Vulkan shaders are compiled into the engine library (embedded SPIR-V): nothing else is
# installed for them.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(RATSLAM_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/ratslam")

# Every library of this project that ratslam_host links, directly or not (the export set must
# hold them all, static libraries' private dependencies included).
function(_ratslam_collect_libraries target out_var)
  set(found ${${out_var}})
  if(NOT TARGET ${target} OR ${target} IN_LIST found)
    return()
  endif()
  get_target_property(imported ${target} IMPORTED)
  get_target_property(aliased ${target} ALIASED_TARGET)
  if(imported OR aliased)
    return()
  endif()
  list(APPEND found ${target})
  set(links "")
  foreach(property LINK_LIBRARIES INTERFACE_LINK_LIBRARIES)
    get_target_property(value ${target} ${property})
    if(value)
      list(APPEND links ${value})
    endif()
  endforeach()
  foreach(link ${links})
    string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" link "${link}")
    if(NOT link MATCHES "^\\$<" AND TARGET ${link})
      _ratslam_collect_libraries(${link} found)
    endif()
  endforeach()
  set(${out_var} ${found} PARENT_SCOPE)
endfunction()

set(RATSLAM_PACKAGE_LIBRARIES "")
_ratslam_collect_libraries(ratslam_host RATSLAM_PACKAGE_LIBRARIES)

# Include directories in the source tree hold for the build only; installed, they map to
# include/ratslam/host (host/; the layers' own include roots already say so) and include
# (engine/include/).
set(RATSLAM_PACKAGE_NEEDS_VULKAN OFF)
foreach(library ${RATSLAM_PACKAGE_LIBRARIES})
  get_target_property(dirs ${library} INTERFACE_INCLUDE_DIRECTORIES)
  if(dirs)
    set(rewritten "")
    foreach(dir ${dirs})
      if(dir MATCHES "^\\$<")
        list(APPEND rewritten "${dir}")
      elseif(dir STREQUAL "${PROJECT_SOURCE_DIR}/host")
        list(APPEND rewritten "$<BUILD_INTERFACE:${dir}>"
             "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/ratslam/host>")
      elseif(dir STREQUAL "${PROJECT_SOURCE_DIR}/engine/include")
        list(APPEND rewritten "$<BUILD_INTERFACE:${dir}>"
             "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
      else()  # another source or build folder: not part of the installed interface
        list(APPEND rewritten "$<BUILD_INTERFACE:${dir}>")
      endif()
    endforeach()
    set_property(TARGET ${library} PROPERTY INTERFACE_INCLUDE_DIRECTORIES "${rewritten}")
  endif()
  # ratslam_host -> ratslam::host, ratslam_engine -> ratslam::engine, ...
  string(REGEX REPLACE "^ratslam_" "" export_name "${library}")
  set_property(TARGET ${library} PROPERTY EXPORT_NAME "${export_name}")
  get_target_property(links ${library} LINK_LIBRARIES)
  if(links AND "Vulkan::Vulkan" IN_LIST links)
    set(RATSLAM_PACKAGE_NEEDS_VULKAN ON)
  endif()
endforeach()

# ratslam::ratslam: the one target consumers link (the host library and, through it, the
# engine and the third-party libraries). `ratslam` itself names the program.
add_library(ratslam_package INTERFACE)
target_link_libraries(ratslam_package INTERFACE ratslam_host)
set_property(TARGET ratslam_package PROPERTY EXPORT_NAME ratslam)
add_library(ratslam::ratslam ALIAS ratslam_package)

install(TARGETS ratslam RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
install(TARGETS ratslam_package ${RATSLAM_PACKAGE_LIBRARIES}
        EXPORT ratslamTargets
        ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}"
        LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}"
        RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
install(DIRECTORY "${PROJECT_SOURCE_DIR}/host/"
        DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/ratslam/host"
        FILES_MATCHING PATTERN "*.hpp"
        PATTERN "cli" EXCLUDE
        PATTERN "live_view" EXCLUDE)  # the program's window: its library is not in the package
install(DIRECTORY "${PROJECT_SOURCE_DIR}/engine/include/"
        DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}"
        FILES_MATCHING PATTERN "*.hpp")
install(FILES "${PROJECT_SOURCE_DIR}/LICENSE" DESTINATION "${CMAKE_INSTALL_DATAROOTDIR}/doc/ratslam")
install(EXPORT ratslamTargets
        NAMESPACE ratslam::
        DESTINATION "${RATSLAM_INSTALL_CMAKEDIR}")

configure_package_config_file("${CMAKE_CURRENT_LIST_DIR}/ratslamConfig.cmake.in"
                              "${CMAKE_CURRENT_BINARY_DIR}/ratslamConfig.cmake"
                              INSTALL_DESTINATION "${RATSLAM_INSTALL_CMAKEDIR}")
# 0.x: a minor version may break the interface.
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/ratslamConfigVersion.cmake"
                                 VERSION "${PROJECT_VERSION}"
                                 COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/ratslamConfig.cmake"
              "${CMAKE_CURRENT_BINARY_DIR}/ratslamConfigVersion.cmake"
        DESTINATION "${RATSLAM_INSTALL_CMAKEDIR}")
