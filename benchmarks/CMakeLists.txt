# Google Benchmark programs; one executable per benchmarks/bench_<topic>.cpp.
file(GLOB bench_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp")
foreach(source ${bench_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE pcl_mlwave benchmark::benchmark Threads::Threads)
  # Internals a benchmark measures directly, as the tests do (bench_fit's pose step: the fitter's own problem).
  target_include_directories(${name} PRIVATE "${PROJECT_SOURCE_DIR}/pcl_mlwave/src")
  get_filename_component(shared_dir "${PROJECT_SOURCE_DIR}/../shared" ABSOLUTE)
  target_compile_definitions(${name} PRIVATE MLW_ICT_DIR="${shared_dir}/data/ict-facekit" MLW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()

# Evidence for the wavelet's decorrelation and energy compaction (prints a report, not a benchmark).
add_executable(wavelet_evidence wavelet_evidence.cpp)
target_link_libraries(wavelet_evidence PRIVATE pcl_mlwave)
get_filename_component(mlw_bench_ict "${PROJECT_SOURCE_DIR}/../shared/data/ict-facekit" ABSOLUTE)
target_compile_definitions(wavelet_evidence PRIVATE MLW_ICT_DIR="${mlw_bench_ict}" MLW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
