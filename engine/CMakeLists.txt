# The compute engine: one interface (include/ratslam/engine/backend.hpp), three backends.
# Kernels share a stem across folders: shaders/sad_match.comp <-> vulkan/sad_match.cpp <->
# cpu/sad_match.cpp <-> reference/sad_match.cpp.

# The Vulkan backend (vulkan/, the embedded shaders and kernel_params.cpp) is a library of its
# own, ratslam_engine_vulkan, that needs only Vulkan: see vulkan/CMakeLists.txt.
add_subdirectory(vulkan)
if(RATSLAM_ENGINE_ONLY)
  return()  # bench/gpu.sh: the Vulkan part alone
endif()

file(GLOB RATSLAM_ENGINE_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/reference/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/cpu/*.cpp)
list(REMOVE_ITEM RATSLAM_ENGINE_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/kernel_params.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/sad_pair.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/sequence_search_columns.cpp)
add_library(ratslam_engine STATIC ${RATSLAM_ENGINE_SOURCES})
target_include_directories(ratslam_engine
    PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ratslam_engine PUBLIC TBB::tbb ratslam_engine_vulkan PRIVATE spdlog::spdlog)
set_target_properties(ratslam_engine PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The cpu kernels are written for GCC's auto-vectoriser, which needs -O3's cost model (plain
# x86-64 baseline: SSE2 only, so the binary stays portable).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/cpu/sad_match.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/cpu/gist_distance.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/cpu/posecell_step.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/cpu/sequence_search.cpp
                            PROPERTIES COMPILE_OPTIONS "-O3")
# The enhancement's sqrt and division vectorise only when GCC may assume that they neither set
# errno nor trap (neither is used anywhere in the engine).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/cpu/contrast_enhancement.cpp
                            PROPERTIES COMPILE_OPTIONS "-O3;-fno-math-errno;-fno-trapping-math")
