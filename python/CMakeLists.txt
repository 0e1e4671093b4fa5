# The Python module `import ird` (docs/python.md): pybind11 over the same library, no second
# implementation. The package is laid out in the build tree as it is installed, so
#   PYTHONPATH=build/python python3 -c "import ird"
# works after a build, and `cmake --install --prefix P` puts it in P/lib/python3/dist-packages.
# It links every layer but the studio (the domain-free core and the built-in domains), as the
# CLI does.
# NO_EXTRAS: no LTO and no strip (the layers are not LTO objects; a faster build).
pybind11_add_module(ird_python MODULE NO_EXTRAS module.cpp bind_worlds.cpp bind_inference.cpp bind_studies.cpp
                    settings_kwargs.cpp)
set_target_properties(ird_python PROPERTIES OUTPUT_NAME _ird LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/ird)
target_link_libraries(ird_python PRIVATE ird_core ird_grid ird_arm ird_domains ird_warnings)
target_compile_features(ird_python PRIVATE cxx_std_20)

# The pure-Python part of the package and its type stubs, next to the extension.
set(ird_python_files __init__.py __init__.pyi py.typed)
foreach(f ${ird_python_files})
  configure_file(ird/${f} ${CMAKE_CURRENT_BINARY_DIR}/ird/${f} COPYONLY)
endforeach()

set(IRD_INSTALL_PYTHONDIR lib/python3/dist-packages CACHE STRING
    "Where `cmake --install` puts the Python package ird, relative to the prefix (Debian's layout)")
install(TARGETS ird_python LIBRARY DESTINATION ${IRD_INSTALL_PYTHONDIR}/ird)
install(DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/ird/ DESTINATION ${IRD_INSTALL_PYTHONDIR}/ird
        FILES_MATCHING PATTERN "*.py" PATTERN "*.pyi" PATTERN "py.typed" PATTERN "__pycache__" EXCLUDE)

if(IRD_BUILD_TESTS)
  # The pytest suite (python/tests): every binding, bad input, equality with the CLI.
  add_test(NAME python COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python PROPERTIES TIMEOUT 600 ENVIRONMENT
    "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};IRD_CLI=$<TARGET_FILE:ird_cli>;IRD_SOURCE_DIR=${PROJECT_SOURCE_DIR};IRD_CACHE_DIR=${CMAKE_BINARY_DIR}/test-cache;PYTHONDONTWRITEBYTECODE=1")
  # The examples (examples/python) run as tests: they must keep working.
  foreach(example grid_pipeline own_tables)
    add_test(NAME python_example_${example}
             COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/${example}.py)
    set_tests_properties(python_example_${example} PROPERTIES TIMEOUT 300 ENVIRONMENT
      "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};IRD_CACHE_DIR=${CMAKE_BINARY_DIR}/test-cache;PYTHONDONTWRITEBYTECODE=1")
  endforeach()
  # Installed: `cmake --install --prefix P`, then import from P's site-packages only.
  add_test(NAME install_python COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/install_test.sh ${CMAKE_BINARY_DIR}
                                       ${CMAKE_CURRENT_BINARY_DIR}/install-test ${Python3_EXECUTABLE})
  set_tests_properties(install_python PROPERTIES TIMEOUT 300 LABELS install)
endif()
