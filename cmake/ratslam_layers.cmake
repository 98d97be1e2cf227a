# The host as layers: one library per folder of host/ (ratslam_<folder>), each linked only to the
# layers below it, so that an upward #include does not compile (docs/architecture.md, "Layers").
#
# How an upward include fails: every layer's headers are reached as "<folder>/x.hpp" through an
# include root of its own, <build>/layer_include/<folder>/, which holds a single symbolic link
# <folder> -> host/<folder>. That root is the layer's PUBLIC include directory, so a file sees the
# headers of its own layer and of the layers it links (directly or through them), and no others:
# nothing puts host/ itself on an include path. (A quoted include is looked up beside the
# including file first, host/<folder>/, which holds no <other folder>/ of its own.)
# tests/layering/ checks that an upward include fails to compile.
include(GNUInstallDirs)

set(RATSLAM_LAYER_INCLUDE_DIR "${CMAKE_BINARY_DIR}/layer_include")

# The include root of host/<folder> (made, or remade after a move of the tree, at configure time).
function(ratslam_layer_include_root folder out_var)
  set(root "${RATSLAM_LAYER_INCLUDE_DIR}/${folder}")
  file(MAKE_DIRECTORY "${root}")
  file(REMOVE "${root}/${folder}")
  file(CREATE_LINK "${CMAKE_SOURCE_DIR}/host/${folder}" "${root}/${folder}" SYMBOLIC)
  set(${out_var} "${root}" PARENT_SCOPE)
endfunction()

# ratslam_add_layer(<folder> [LINKS <target>...]): ratslam_<folder> from host/<folder>/*.cpp (an
# INTERFACE library when the folder holds headers only), PUBLIC-linked to LINKS: the layers right
# below it (those further down come through them) and third-party libraries. The static ones are listed in the
# global property RATSLAM_LAYER_LIBRARIES (tests/fuzz/ adds its coverage flag to each).
function(ratslam_add_layer folder)
  cmake_parse_arguments(PARSE_ARGV 1 layer "" "" "LINKS")
  set(target ratslam_${folder})
  ratslam_layer_include_root(${folder} root)
  file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/host/${folder}/*.cpp")
  if(sources)
    add_library(${target} STATIC ${sources})
    set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    set_property(GLOBAL APPEND PROPERTY RATSLAM_LAYER_LIBRARIES ${target})
    set(scope PUBLIC)
  else()
    add_library(${target} INTERFACE)
    set(scope INTERFACE)
  endif()
  # Installed, every layer's headers sit under include/ratslam/host/<folder>/.
  target_include_directories(${target} ${scope} "$<BUILD_INTERFACE:${root}>"
                             "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/ratslam/host>")
  target_link_libraries(${target} ${scope} ${layer_LINKS})
endfunction()
