find_package(benchmark REQUIRED)
add_executable(underact_bench bench_controller.cpp bench_runs.cpp bench_scaling.cpp
                             bench_model_check.cpp)
target_link_libraries(underact_bench PRIVATE underact::underact benchmark::benchmark)
target_compile_definitions(underact_bench PRIVATE UNDERACT_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
