add_executable(ray_bench ray_bench.cpp)
target_link_libraries(ray_bench PRIVATE rayfilm_core benchmark::benchmark embree)
