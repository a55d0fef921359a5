# glint_render_bench: frame times of the reference and of GL per shading mode (not a test).
add_executable(glint_render_bench render_bench.cpp)
target_link_libraries(glint_render_bench PRIVATE glint_suite CLI11::CLI11 glint_warnings)

# glint_refimage_digest: a hash of every part of the reference's RefImage per scene and
# configuration, to diff before and after a change meant to preserve behaviour (not a test).
add_executable(glint_refimage_digest refimage_digest.cpp)
target_link_libraries(glint_refimage_digest PRIVATE glint_suite CLI11::CLI11 glint_warnings)
