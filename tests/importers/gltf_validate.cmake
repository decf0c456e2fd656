# CTest driver: exports sample BVH files as .glb and .gltf and runs the Khronos glTF validator on them.
# Fails on any validator error; warnings and infos are printed but allowed.
#
#   cmake -DTOOL=mogra -DSAMPLES=dir -DINPUTS=a.bvh,b.bvh -DOUT_DIR=dir
#         -DVALIDATOR=tools/validate_gltf.mjs -P gltf_validate.cmake
cmake_minimum_required(VERSION 3.20)
include("${CMAKE_CURRENT_LIST_DIR}/export_sample.cmake")
require_arguments(TOOL SAMPLES INPUTS OUT_DIR VALIDATOR)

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

sample_inputs(inputs)
file(MAKE_DIRECTORY "${OUT_DIR}")
set(glbs)
foreach(relative IN LISTS inputs)
  get_filename_component(stem "${relative}" NAME_WE)
  # Both containers: binary .glb, and text .gltf with the buffer embedded (issue 22).
  foreach(extension glb gltf)
    set(glb "${OUT_DIR}/${stem}.${extension}")
    export_sample("${TOOL}" "${SAMPLES}/${relative}" gltf "${glb}" take)
    list(APPEND glbs "${glb}")
  endforeach()
endforeach()

execute_process(COMMAND "${NODE}" "${VALIDATOR}" ${glbs} RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "the glTF validator reported errors (exit status ${status}); see above")
endif()
