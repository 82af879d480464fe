# The Python module (docs/python.md): the package crushlab in ${CMAKE_BINARY_DIR}/python — its Python part
# (crushlab/*.py, copied), the extension crushlab/_crushlab*.so over crushlab_lib, and crushlab/bin/crushlab,
# a link to the executable, which the calibration tools start for their runs.
set(CRUSHLAB_PYTHON_DIR "${CMAKE_BINARY_DIR}/python/crushlab")
pybind11_add_module(crushlab_python MODULE NO_EXTRAS module.cpp simulation_binding.cpp)
target_link_libraries(crushlab_python PRIVATE crushlab_lib nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus)
set_target_properties(crushlab_python PROPERTIES OUTPUT_NAME _crushlab LIBRARY_OUTPUT_DIRECTORY "${CRUSHLAB_PYTHON_DIR}")
set(_py_sources __init__.py runs.py)
set(_py_outputs)
foreach(_f IN LISTS _py_sources)
  add_custom_command(OUTPUT "${CRUSHLAB_PYTHON_DIR}/${_f}"
    COMMAND ${CMAKE_COMMAND} -E copy "${CMAKE_CURRENT_SOURCE_DIR}/crushlab/${_f}" "${CRUSHLAB_PYTHON_DIR}/${_f}"
    DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/crushlab/${_f}")
  list(APPEND _py_outputs "${CRUSHLAB_PYTHON_DIR}/${_f}")
endforeach()
add_custom_target(crushlab_python_files ALL DEPENDS ${_py_outputs})
add_custom_command(TARGET crushlab_python POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E make_directory "${CRUSHLAB_PYTHON_DIR}/bin"
  COMMAND ${CMAKE_COMMAND} -E create_symlink "$<TARGET_FILE:crushlab>" "${CRUSHLAB_PYTHON_DIR}/bin/crushlab")
add_dependencies(crushlab_python crushlab crushlab_python_files)

# cmake --install build --prefix P: P/bin/crushlab and P/python/crushlab (export PYTHONPATH=P/python).
install(TARGETS crushlab_python LIBRARY DESTINATION python/crushlab)
install(FILES ${_py_outputs} DESTINATION python/crushlab)
