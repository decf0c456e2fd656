# python: the `mogra` Python module (pybind11), a thin binding over the libraries (docs/python.md).
# Built into ${PROJECT_BINARY_DIR}/python/mogra/ next to the package's Python files, so that
# PYTHONPATH=<build>/python imports it; `make python` puts that directory in a venv.
#
# The interpreter is Debian's /usr/bin/python3 when there (its numpy and pytest are the
# packages scripts/install-deps.sh installs), else the first python3 on PATH.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "mogra: pybind11 not found (pybind11-dev): the Python module is not built")
  return()
endif()

# NO_EXTRAS: no link-time optimisation (it made the link 10 minutes of CI's 2 cores; the hot
# loops are in the libraries, compiled as for the CLI) and no strip.
pybind11_add_module(mogra_python NO_EXTRAS
  module.cpp
  bind_database.cpp
  bind_takes.cpp
  bind_clips.cpp
  bind_grammar.cpp
  bind_transitions.cpp
  bind_synthesis.cpp
)
set_target_properties(mogra_python PROPERTIES
  OUTPUT_NAME _mogra
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/mogra)
target_link_libraries(mogra_python PRIVATE mogra_options mogra_db mogra_grammars mogra_synth
                      mogra_importers nlohmann_json::nlohmann_json)
target_compile_definitions(mogra_python PRIVATE MOGRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The package's Python files (the public API and its type stubs) beside the extension.
set(MOGRA_PYTHON_FILES __init__.py __init__.pyi py.typed)
foreach(file ${MOGRA_PYTHON_FILES})
  configure_file(mogra/${file} ${PROJECT_BINARY_DIR}/python/mogra/${file} COPYONLY)
endforeach()
set(MOGRA_PYTHON_DIR ${PROJECT_BINARY_DIR}/python CACHE INTERNAL "")
set(MOGRA_PYTHON_EXECUTABLE ${Python_EXECUTABLE} CACHE INTERNAL "")
