# The Python module amlfc (docs/PYTHON.md): build/python/amlfc/ holds the package, the compiled
# part _amlfc and the Python wrapper around it, so that PYTHONPATH=build/python imports it;
# build/python/pyproject.toml lets pip install that directory without the network.
set(AMLFC_PYTHON_DIR ${PROJECT_BINARY_DIR}/python)
file(GLOB AMLFC_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
pybind11_add_module(amlfc_python MODULE ${AMLFC_PYTHON_SOURCES})
target_link_libraries(amlfc_python PRIVATE amlfc::sim amlfc::fis nlohmann_json::nlohmann_json)
target_compile_options(amlfc_python PRIVATE ${AMLFC_WARNINGS})
set_target_properties(amlfc_python PROPERTIES OUTPUT_NAME _amlfc LIBRARY_OUTPUT_DIRECTORY ${AMLFC_PYTHON_DIR}/amlfc)

# The pure-Python files, copied beside the module whenever they change.
file(GLOB AMLFC_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/amlfc/*.py)
set(copied)
foreach(f ${AMLFC_PYTHON_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/pyproject.toml)
  file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR} ${f})
  add_custom_command(OUTPUT ${AMLFC_PYTHON_DIR}/${rel} COMMAND ${CMAKE_COMMAND} -E copy ${f} ${AMLFC_PYTHON_DIR}/${rel}
                     DEPENDS ${f} VERBATIM)
  list(APPEND copied ${AMLFC_PYTHON_DIR}/${rel})
endforeach()
add_custom_target(amlfc_python_files ALL DEPENDS ${copied})
add_dependencies(amlfc_python amlfc_python_files)
