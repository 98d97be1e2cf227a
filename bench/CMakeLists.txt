# Google Benchmark programs: one executable per bench/X_bench.cpp, always optimised (-O3,
# NDEBUG) whatever the build type, so figures are comparable between builds.
find_package(benchmark REQUIRED)

function(ratslam_add_benchmark source)
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ratslam_engine benchmark::benchmark)
  target_compile_options(${name} PRIVATE -O3)
  target_compile_definitions(${name} PRIVATE NDEBUG
      RATSLAM_SHARED_DATA_DIR="${RATSLAM_SHARED_DATA_DIR}")
  # Benchmarks of host stages (front ends) need the host library as well.
  if(TARGET ratslam_host)
    target_link_libraries(${name} PRIVATE ratslam_host)
  endif()
endfunction()

file(GLOB RATSLAM_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(bench_source ${RATSLAM_BENCH_SOURCES})
  ratslam_add_benchmark(${bench_source})
endforeach()

# The ROS 2 live path (docs/ros2.md): the program itself as a child process, the publisher on
# the ROS 2 layer, the tests' CDR writer and child-process helper.
if(TARGET ros2_latency_bench)
  target_link_libraries(ros2_latency_bench PRIVATE ratslam_ros2 fastcdr)
  target_include_directories(ros2_latency_bench PRIVATE ${CMAKE_SOURCE_DIR}/tests)
  add_dependencies(ros2_latency_bench ratslam)
endif()

# Not a benchmark: the retrieval recall of index designs on two real traversals
# (docs/results.md, "Indexed against exhaustive search").
if(TARGET ratslam_host)
  add_executable(sequence_index_recall sequence_index_recall.cpp)
  target_link_libraries(sequence_index_recall PRIVATE ratslam_host)
  target_compile_options(sequence_index_recall PRIVATE -O3)
endif()
