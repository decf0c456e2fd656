# CTest driver: exports sample BVH files (as .glb or back to .bvh) and imports each one into
# Blender with a checking script. Blender missing is a failure, not a skip: these tests exist
# to prove the exports open in a real DCC tool.
#
#   cmake -DTOOL=mogra -DSAMPLES=dir -DINPUTS=a.bvh,b.bvh -DOUT_DIR=dir
#         -DFORMAT=glb|bvh -DSCRIPT=blender_import_gltf.py -P blender_check.cmake
cmake_minimum_required(VERSION 3.20)
include("${CMAKE_CURRENT_LIST_DIR}/export_sample.cmake")
require_arguments(TOOL SAMPLES INPUTS OUT_DIR FORMAT SCRIPT)

find_program(BLENDER blender)
if(NOT BLENDER)
  message(FATAL_ERROR
    "blender is not on PATH: the Blender import checks (label \"blender\") need Blender 3.x.\n"
    "Install it (apt-get install blender) or exclude them with `ctest -LE blender`.")
endif()

sample_inputs(inputs)
file(MAKE_DIRECTORY "${OUT_DIR}")
foreach(relative IN LISTS inputs)
  get_filename_component(stem "${relative}" NAME_WE)
  set(output "${OUT_DIR}/${stem}.${FORMAT}")
  export_sample("${TOOL}" "${SAMPLES}/${relative}" ${FORMAT} "${output}" take)
  execute_process(
    COMMAND "${BLENDER}" -b --factory-startup --python "${SCRIPT}" --
            "${output}" ${take_JOINTS} ${take_FRAMES} ${take_FPS}
    RESULT_VARIABLE status OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr)
  # Blender is chatty; the script's own lines start with "check:".
  string(REGEX MATCHALL "check:[^\n]*" lines "${stdout}")
  string(REPLACE ";" "\n" lines "${lines}")
  message("${relative}:\n${lines}")
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "Blender import of ${output} failed (exit status ${status}):\n"
                        "${stdout}\n${stderr}")
  endif()
endforeach()
