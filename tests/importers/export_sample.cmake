# Shared by the CTest script drivers (gltf_validate.cmake, blender_check.cmake): exports one
# sample BVH with export_glb_tool and reads back the take's shape.
#
# export_sample(<tool> <input.bvh> <flag> <output> <prefix>) runs `tool input flag output` and
# sets <prefix>_JOINTS, <prefix>_FRAMES, <prefix>_FPS in the caller's scope.
function(export_sample tool input flag output prefix)
  execute_process(COMMAND "${tool}" "${input}" ${flag} "${output}"
                  RESULT_VARIABLE status OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "export_glb_tool failed on ${input} (${status}):\n${stdout}${stderr}")
  endif()
  if(NOT stdout MATCHES "joints=([0-9]+) frames=([0-9]+) frame_time=[^ ]+ fps=([0-9.eE+-]+)")
    message(FATAL_ERROR "export_glb_tool printed something unexpected: ${stdout}")
  endif()
  set(${prefix}_JOINTS "${CMAKE_MATCH_1}" PARENT_SCOPE)
  set(${prefix}_FRAMES "${CMAKE_MATCH_2}" PARENT_SCOPE)
  set(${prefix}_FPS "${CMAKE_MATCH_3}" PARENT_SCOPE)
  message(STATUS "exported ${input} -> ${output}: ${stdout}")
endfunction()

# Fails when a required argument of the driver script is missing.
function(require_arguments)
  foreach(name IN LISTS ARGN)
    if(NOT DEFINED ${name} OR "${${name}}" STREQUAL "")
      message(FATAL_ERROR "missing -D${name}=… for ${CMAKE_SCRIPT_MODE_FILE}")
    endif()
  endforeach()
endfunction()

# Sets <out> to the sample inputs (comma-separated relative paths in INPUTS under SAMPLES), or
# stops the script with a SKIPPED line (CTest's SKIP_REGULAR_EXPRESSION) when one is missing.
macro(sample_inputs out)
  string(REPLACE "," ";" ${out} "${INPUTS}")
  foreach(_relative IN LISTS ${out})
    if(NOT EXISTS "${SAMPLES}/${_relative}")
      message("SKIPPED: sample ${SAMPLES}/${_relative} is missing (set MOGRA_SAMPLES)")
      return()
    endif()
  endforeach()
endmacro()
