# Runs scripts/make-blender-fixtures.py in Blender (headless): the glTF and FBX files of the
# blender_fixture_compare test, written under OUT_DIR (the build tree). Skips without samples.
foreach(capture cmu/06_03.bvh bandai1/dataset-1_walk_normal_001.bvh cmu-3dsmax/131_01.bvh)
  if(NOT EXISTS "${SAMPLES}/${capture}")
    message("SKIPPED: sample missing: ${SAMPLES}/${capture}")
    return()
  endif()
endforeach()
find_program(BLENDER blender REQUIRED)
file(REMOVE_RECURSE "${OUT_DIR}")
string(TIMESTAMP started "%s")
execute_process(
  COMMAND ${BLENDER} -b --factory-startup --python "${SCRIPT}" -- "${OUT_DIR}" "${SAMPLES}"
  OUTPUT_VARIABLE output ERROR_VARIABLE errors RESULT_VARIABLE result)
string(TIMESTAMP ended "%s")
string(REGEX MATCHALL "fixture[s]?:[^\n]*" lines "${output}")
foreach(line IN LISTS lines)
  message("${line}")
endforeach()
math(EXPR seconds "${ended} - ${started}")
message("blender_fixtures_make: ${seconds} s wall time")
if(NOT result EQUAL 0 OR NOT EXISTS "${OUT_DIR}/fixtures.json")
  message(FATAL_ERROR "Blender failed (exit ${result}):\n${output}\n${errors}")
endif()
