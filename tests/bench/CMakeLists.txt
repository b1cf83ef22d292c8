# Benchmarks: they measure and print; none of them is a test.
add_executable(headway_bench_orb orb_features.cpp)
target_link_libraries(headway_bench_orb PRIVATE headway::io ${OpenCV_LIBS} headway_settings)
add_executable(headway_preview preview.cpp)
target_link_libraries(headway_preview PRIVATE headway::io ${OpenCV_LIBS} headway_settings)
add_executable(headway_map_check map_check.cpp)
target_link_libraries(headway_map_check PRIVATE headway_map_truth headway_settings)
