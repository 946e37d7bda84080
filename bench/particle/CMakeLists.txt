add_executable(bench_particle bench_particle.cpp)
target_link_libraries(bench_particle PRIVATE rheoband_particle rheoband_warnings fmt::fmt)
add_executable(bench_team bench_team.cpp)
target_link_libraries(bench_team PRIVATE rheoband_particle rheoband_warnings fmt::fmt)
