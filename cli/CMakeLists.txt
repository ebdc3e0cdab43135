file(GLOB GLINT_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(glint ${GLINT_CLI_SOURCES})
target_link_libraries(glint PRIVATE glint_batch glint_render glint_reference glint_loaders glint_compare glint_warnings CLI11::CLI11)
set_target_properties(glint PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# `glint tradeoff --plot` runs tools/plot_tradeoff.py from beside the executable.
configure_file(${PROJECT_SOURCE_DIR}/tools/plot_tradeoff.py ${PROJECT_BINARY_DIR}/plot_tradeoff.py COPYONLY)
