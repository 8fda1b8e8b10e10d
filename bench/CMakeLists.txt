# Benchmarks: glint against Mesa's llvmpipe, and micro-benchmarks of the kernels.
add_executable(make_bench_meshes make_bench_meshes.cpp)
target_link_libraries(make_bench_meshes PRIVATE glint_core)

add_executable(glint_vs_mesa glint_vs_mesa.cpp)
target_link_libraries(glint_vs_mesa PRIVATE glint_gl_reference TBB::tbb)

find_package(benchmark REQUIRED)
add_executable(glint_kernels_bench kernels_bench.cpp)
target_include_directories(glint_kernels_bench PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(glint_kernels_bench PRIVATE glint_core benchmark::benchmark_main)

add_executable(glint_growth growth.cpp)
target_include_directories(glint_growth PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(glint_growth PRIVATE glint_gl_reference TBB::tbb)
