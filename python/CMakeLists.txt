# The Python package `alhazen` (docs/python.md): the pybind11 extension
# alhazen._core plus the pure-Python files, assembled in
# <build>/python/alhazen/ so that PYTHONPATH=<build>/python works, and
# installed by cmake --install under ALHAZEN_PYTHON_INSTALL_DIR.
set(ALHAZEN_PY_DIR ${PROJECT_BINARY_DIR}/python/alhazen)

pybind11_add_module(alhazen_python MODULE src/module.cpp)
set_target_properties(alhazen_python PROPERTIES OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${ALHAZEN_PY_DIR}
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(alhazen_python PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(alhazen_python PRIVATE alhazen alhazen_options PkgConfig::MPFR PkgConfig::GMP Threads::Threads)

set(ALHAZEN_PY_FILES __init__.py dask.py __init__.pyi dask.pyi py.typed)
set(_outs)
foreach(f IN LISTS ALHAZEN_PY_FILES)
  add_custom_command(OUTPUT ${ALHAZEN_PY_DIR}/${f}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/alhazen/${f} ${ALHAZEN_PY_DIR}/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/alhazen/${f})
  list(APPEND _outs ${ALHAZEN_PY_DIR}/${f})
endforeach()
add_custom_target(alhazen_python_files ALL DEPENDS ${_outs})
add_dependencies(alhazen_python alhazen_python_files)

# Relative to the prefix: lib/pythonX.Y/site-packages (the standard prefix
# scheme; with a non-system prefix put it on PYTHONPATH).
set(ALHAZEN_PYTHON_INSTALL_DIR lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages
  CACHE STRING "Where cmake --install puts the alhazen package (relative to the prefix)")
install(TARGETS alhazen_python LIBRARY DESTINATION ${ALHAZEN_PYTHON_INSTALL_DIR}/alhazen)
foreach(f IN LISTS ALHAZEN_PY_FILES)
  install(FILES alhazen/${f} DESTINATION ${ALHAZEN_PYTHON_INSTALL_DIR}/alhazen)
endforeach()

# --- pytest, one CTest entry per tests/python/test_*.py -----------------------
# A missing dependency (pytest, dask, distributed) fails the test: it is never skipped.
if(ALHAZEN_BUILD_TESTS)
  enable_testing()
  file(GLOB _pytests CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/python/test_*.py)
  foreach(t IN LISTS _pytests)
    get_filename_component(name ${t} NAME_WE)
    add_test(NAME python.${name}
      COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider -W error::pytest.PytestUnraisableExceptionWarning ${t}
      WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
    set_tests_properties(python.${name} PROPERTIES LABELS python TIMEOUT 600
      ENVIRONMENT "ALHAZEN_BUILD_DIR=${PROJECT_BINARY_DIR};ALHAZEN_CLI=$<TARGET_FILE:alhazen_cli>;PYTHONDONTWRITEBYTECODE=1")
  endforeach()
endif()
