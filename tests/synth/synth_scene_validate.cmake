# CTest driver: builds the curated basketball library, synthesises the Pass and Shoot diagram with
# `mogra synth`, checks that every output file is there, and runs the Khronos glTF validator on
# the scene.glb (no errors, no warnings).
#
#   cmake -DTOOL=mogra -DSOURCE=dir -DSAMPLES=dir -DOUT_DIR=dir -P synth_scene_validate.cmake
cmake_minimum_required(VERSION 3.20)
foreach(name TOOL SOURCE SAMPLES OUT_DIR)
  if(NOT DEFINED ${name})
    message(FATAL_ERROR "synth_scene_validate.cmake needs -D${name}=…")
  endif()
endforeach()
if(NOT EXISTS "${SAMPLES}/cmu/06_14.bvh")
  message("no sample corpus at ${SAMPLES}: skipped")
  return()
endif()
find_program(NODE node)
if(NOT NODE OR NOT EXISTS "${SOURCE}/tools/node_modules/gltf-validator/package.json")
  message(FATAL_ERROR "node and tools/node_modules/gltf-validator are needed (run `make test` or scripts/install-node-tools.sh)")
endif()
file(REMOVE_RECURSE "${OUT_DIR}")
file(MAKE_DIRECTORY "${OUT_DIR}")
set(db "${OUT_DIR}/basketball.mogra")
execute_process(COMMAND ${CMAKE_COMMAND} -E env MOGRA=${TOOL} MOGRA_SAMPLES=${SAMPLES}
                        bash "${SOURCE}/scripts/build-library.sh" "${db}"
                RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT code EQUAL 0)
  message(FATAL_ERROR "build-library.sh failed (${code}):\n${out}\n${err}")
endif()
execute_process(COMMAND "${TOOL}" --db "${db}" synth "${SOURCE}/examples/diagrams/pass_and_shoot.json"
                        -o "${OUT_DIR}/scene/" --grammar "${SOURCE}/grammars/basketball.mg"
                        --seed 1 --chains 2 --iterations 2000 --time-limit 0
                RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}")
if(NOT code EQUAL 0)
  message(FATAL_ERROR "mogra synth failed (${code}):\n${err}")
endif()
# -o with a trailing '/' names the same folder: each file once, never "scene//scene.glb".
if(out MATCHES "//" OR NOT out MATCHES "wrote [^\n]*/scene/: scene\\.glb")
  message(FATAL_ERROR "mogra synth printed its output paths oddly:\n${out}")
endif()
foreach(file scene.glb report.json court.svg state.json A1.bvh A2.bvh D1.bvh D2.bvh)
  if(NOT EXISTS "${OUT_DIR}/scene/${file}")
    message(FATAL_ERROR "mogra synth did not write ${file}")
  endif()
endforeach()
execute_process(COMMAND "${NODE}" "${SOURCE}/tools/validate_gltf.mjs" --max-warnings 0 "${OUT_DIR}/scene/scene.glb"
                RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT code EQUAL 0)
  message(FATAL_ERROR "the glTF validator rejected scene.glb")
endif()
