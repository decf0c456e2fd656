# Shared by the CTest script drivers (gltf_validate.cmake, blender_check.cmake): runs one sample
# BVH through the real flow — `mogra init`, `mogra import`, `mogra export` — and reads back the
# take's shape from `mogra takes --json`.
#
# export_sample(<mogra> <input.bvh> <format> <output> <prefix>) sets <prefix>_JOINTS,
# <prefix>_FRAMES and <prefix>_FPS in the caller's scope.
function(mogra_step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr)
  if(NOT status EQUAL 0)
    list(JOIN ARGN " " command)
    message(FATAL_ERROR "${command} failed (${status}):\n${stdout}${stderr}")
  endif()
  set(step_output "${stdout}" PARENT_SCOPE)
endfunction()

function(export_sample mogra input format output prefix)
  get_filename_component(stem "${input}" NAME_WE)
  get_filename_component(out_dir "${output}" DIRECTORY)
  set(db "${out_dir}/${stem}.mogra")
  file(REMOVE_RECURSE "${db}")
  mogra_step("${mogra}" init "${db}")
  mogra_step("${mogra}" --db "${db}" import "${input}")
  mogra_step("${mogra}" --db "${db}" takes --json)
  string(JSON joints GET "${step_output}" 0 joints)
  string(JSON frames GET "${step_output}" 0 frames)
  string(JSON fps GET "${step_output}" 0 fps)
  if(format STREQUAL "bvh")
    mogra_step("${mogra}" --db "${db}" export take:1 --format bvh --units original -o "${output}")
  else()
    mogra_step("${mogra}" --db "${db}" export take:1 --format "${format}" -o "${output}")
  endif()
  set(${prefix}_JOINTS "${joints}" PARENT_SCOPE)
  set(${prefix}_FRAMES "${frames}" PARENT_SCOPE)
  set(${prefix}_FPS "${fps}" PARENT_SCOPE)
  message(STATUS "exported ${input} -> ${output}: joints=${joints} frames=${frames} fps=${fps}")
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
