# glint_render_bench: frame times of the reference renderer (not a test).
add_executable(glint_render_bench render_bench.cpp)
target_link_libraries(glint_render_bench PRIVATE glint_reference glint_warnings)
