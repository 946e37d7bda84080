# Speed against error of the continuum solvers; prints JSON lines (docs/benchmarks.md).
add_executable(continuum_bench continuum_bench.cpp)
target_link_libraries(continuum_bench PRIVATE rheoband_continuum rheoband_warnings)
