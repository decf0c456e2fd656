# The Python module's tests (pytest, Debian python3-pytest) and the examples of examples/python/,
# on the curated basketball library that one fixture builds (scripts/build-library.sh).
if(NOT TARGET mogra_python)
  return()
endif()
set(library ${CMAKE_CURRENT_BINARY_DIR}/basketball.mogra)
add_test(NAME python_library_setup
         COMMAND ${CMAKE_COMMAND} -E env MOGRA=$<TARGET_FILE:mogra> MOGRA_SAMPLES=${MOGRA_SAMPLES}
                 bash -c "rm -rf '${library}' && '${PROJECT_SOURCE_DIR}/scripts/build-library.sh' '${library}' > '${library}.log' 2>&1 || { cat '${library}.log'; exit 1; }")
set_tests_properties(python_library_setup PROPERTIES FIXTURES_SETUP python_library
                     LABELS "python;integration")
set(environment "PYTHONPATH=${MOGRA_PYTHON_DIR};MOGRA_BIN=$<TARGET_FILE:mogra>;MOGRA_SAMPLES=${MOGRA_SAMPLES};MOGRA_TEST_LIBRARY=${library};MOGRA_USER=pytest")
add_test(NAME python_pytest
         COMMAND ${MOGRA_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
                 --basetemp=${CMAKE_CURRENT_BINARY_DIR}/pytest ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python_pytest PROPERTIES FIXTURES_REQUIRED python_library
                     LABELS "python;integration" ENVIRONMENT "${environment}" TIMEOUT 900)
file(GLOB examples CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/python/*.py)
foreach(example IN LISTS examples)
  get_filename_component(name ${example} NAME_WE)
  add_test(NAME python_example_${name}
           COMMAND ${MOGRA_PYTHON_EXECUTABLE} ${example} ${library} ${CMAKE_CURRENT_BINARY_DIR}/examples)
  set_tests_properties(python_example_${name} PROPERTIES FIXTURES_REQUIRED python_library
                       LABELS "python;integration" ENVIRONMENT "${environment};MPLBACKEND=Agg")
endforeach()
# The load benchmark runs once (one repeat) so that it keeps working; its figures are measured by
# hand (docs/benchmarks.md).
add_test(NAME bench_python_load_smoke
         COMMAND ${MOGRA_PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/bench/python_load_bench.py ${library}
                 --symbol walk --repeat 1)
set_tests_properties(bench_python_load_smoke PROPERTIES FIXTURES_REQUIRED python_library
                     LABELS "python;integration" ENVIRONMENT "${environment}")
