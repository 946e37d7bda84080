# S(q): FFT path against the exact direct sum (speed and error); prints JSON.
add_executable(bench_structure_factor bench_structure_factor.cpp)
target_link_libraries(bench_structure_factor PRIVATE rheoband_particle rheoband_warnings)
