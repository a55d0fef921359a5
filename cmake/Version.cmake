# The reference version recorded in goldens and printed by --version: `git describe` at configure
# time, or the project version outside a git checkout.
execute_process(COMMAND git describe --always --dirty --tags
                WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE GLINT_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET RESULT_VARIABLE _glint_git_rc)
if(NOT _glint_git_rc EQUAL 0 OR GLINT_GIT_DESCRIBE STREQUAL "")
  set(GLINT_GIT_DESCRIBE "v${PROJECT_VERSION}")
endif()
