# glint_imageio: every use of OpenImageIO, as a module that glint_suite opens with dlopen on the
# first image read or write (see glint/suite/detail/imageio_module.h for why). It uses the
# reference's Image type from its header only, so it links no glint library.
add_library(glint_imageio MODULE oiio_image_io.cpp oiio_image_diff.cpp)
target_include_directories(glint_imageio PRIVATE ${PROJECT_SOURCE_DIR}/suite/include
                                                 ${PROJECT_SOURCE_DIR}/reference/include)
target_link_libraries(glint_imageio PRIVATE glm::glm PkgConfig::OIIO fmt::fmt glint_warnings)
