# Google Benchmark targets: measurements, never pass/fail tests (CTest runs each once in a smoke mode).
add_executable(glint_frame_loop_benchmark frame_loop_benchmark.cpp)
target_link_libraries(glint_frame_loop_benchmark PRIVATE glint_render glint_loaders glint_warnings
                                                         benchmark::benchmark)

add_executable(glint_mipmap_benchmark mipmap_benchmark.cpp)
target_link_libraries(glint_mipmap_benchmark PRIVATE glint_gl glint_image glint_warnings benchmark::benchmark)

add_executable(glint_passes_benchmark passes_benchmark.cpp)
target_link_libraries(glint_passes_benchmark PRIVATE glint_render glint_loaders glint_warnings benchmark::benchmark)

add_executable(glint_png_encode_benchmark png_encode_benchmark.cpp)
target_link_libraries(glint_png_encode_benchmark PRIVATE glint_render glint_loaders glint_warnings benchmark::benchmark)
