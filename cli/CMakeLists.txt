file(GLOB GLINT_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(glint ${GLINT_CLI_SOURCES})
target_link_libraries(glint PRIVATE glint_render glint_reference glint_loaders glint_compare glint_warnings CLI11::CLI11)
set_target_properties(glint PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
