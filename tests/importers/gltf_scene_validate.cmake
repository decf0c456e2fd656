# CTest driver: writes a two-player scene .glb with gltf_scene_sample (tiny takes, and two real
# basketball takes when the corpus has them) and runs the Khronos glTF validator on it. Fails on
# any validator error or warning.
#
#   cmake -DSAMPLE=gltf_scene_sample -DSAMPLES=dir -DINPUTS=a.bvh,b.bvh -DOUT_DIR=dir
#         -DVALIDATOR=tools/validate_gltf.mjs -P gltf_scene_validate.cmake
cmake_minimum_required(VERSION 3.20)
include("${CMAKE_CURRENT_LIST_DIR}/export_sample.cmake")
require_arguments(SAMPLE SAMPLES INPUTS OUT_DIR VALIDATOR)

get_filename_component(tools_dir "${VALIDATOR}" DIRECTORY)
if(NOT EXISTS "${tools_dir}/node_modules/gltf-validator/package.json")
  message(FATAL_ERROR
    "The glTF validator is not installed (${tools_dir}/node_modules/gltf-validator is missing).\n"
    "Run `make test`, which installs it, or scripts/install-node-tools.sh.")
endif()
find_program(NODE node)
if(NOT NODE)
  message(FATAL_ERROR "node is not on PATH; the glTF validator needs Node.js 18 or later")
endif()

file(MAKE_DIRECTORY "${OUT_DIR}")
set(glbs "${OUT_DIR}/tiny_scene.glb")
mogra_step("${SAMPLE}" "${OUT_DIR}/tiny_scene.glb")
string(REPLACE "," ";" inputs "${INPUTS}")
set(paths)
foreach(relative IN LISTS inputs)
  if(EXISTS "${SAMPLES}/${relative}")
    list(APPEND paths "${SAMPLES}/${relative}")
  endif()
endforeach()
list(LENGTH paths found)
if(found EQUAL 2)
  mogra_step("${SAMPLE}" "${OUT_DIR}/real_scene.glb" ${paths})
  list(APPEND glbs "${OUT_DIR}/real_scene.glb")
else()
  message(STATUS "real takes ${INPUTS} not under ${SAMPLES}: only the tiny scene is checked")
endif()

execute_process(COMMAND "${NODE}" "${VALIDATOR}" --max-warnings 0 ${glbs} RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "the glTF validator reported errors or warnings (exit status ${status})")
endif()
