add_executable(film_bench film_bench.cpp)
target_link_libraries(film_bench PRIVATE rayfilm_core benchmark::benchmark)
add_executable(ray_bench ray_bench.cpp)
target_link_libraries(ray_bench PRIVATE rayfilm_core benchmark::benchmark embree)
