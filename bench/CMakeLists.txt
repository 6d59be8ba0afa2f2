# Benchmarks (Google Benchmark): built with the project, run by hand, never by CTest.
find_package(benchmark REQUIRED)
add_executable(bake_bench bake_bench.cpp)
target_compile_definitions(bake_bench PRIVATE SKINBAKE_SHARED_ASSETS="${PROJECT_SOURCE_DIR}/../shared/assets")
target_link_libraries(bake_bench PRIVATE skinbake_lib benchmark::benchmark)

add_executable(render_bench render_bench.cpp)
target_compile_definitions(render_bench PRIVATE SKINBAKE_SHARED_ASSETS="${PROJECT_SOURCE_DIR}/../shared/assets")
target_link_libraries(render_bench PRIVATE skinbake_lib benchmark::benchmark)

add_executable(skinner_bench skinner_bench.cpp)
target_compile_definitions(skinner_bench PRIVATE SKINBAKE_SHARED_ASSETS="${PROJECT_SOURCE_DIR}/../shared/assets")
target_link_libraries(skinner_bench PRIVATE skinbake_lib benchmark::benchmark)
