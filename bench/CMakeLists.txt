# glint_render_bench: frame times of the reference and of GL per shading mode (not a test).
add_executable(glint_render_bench render_bench.cpp)
target_link_libraries(glint_render_bench PRIVATE glint_suite CLI11::CLI11 glint_warnings)
