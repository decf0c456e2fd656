mogra_test(gltf_writer_test SOURCES gltf_writer_test.cpp LIBS mogra_importers TinyGLTF::TinyGLTF)
mogra_test(csv_writer_test SOURCES csv_writer_test.cpp LIBS mogra_importers)

# Real captures the export checks run on: a CMU conversion (120 fps, 31 joints, a zero-length
# hip joint) and a Bandai Namco take (30 fps, position channels on every joint).
set(MOGRA_EXPORT_SAMPLES "cmu/06_03.bvh,bandai1/dataset-1_walk_normal_001.bvh")

# mogra_script_test(NAME DRIVER -DVAR=VALUE...): a CTest test running a cmake -P driver that takes
# the export samples through `mogra init/import/export`. Missing samples skip (like the C++ tests); missing tools fail.
function(mogra_script_test name driver)
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND}
      -DTOOL=$<TARGET_FILE:mogra>
      -DSAMPLES=${MOGRA_SAMPLES}
      -DINPUTS=${MOGRA_EXPORT_SAMPLES}
      -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/${name}
      ${ARGN}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/${driver})
  set_tests_properties(${name} PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED:" TIMEOUT 600)
endfunction()

mogra_script_test(gltf_validator_sample gltf_validate.cmake
  -DVALIDATOR=${PROJECT_SOURCE_DIR}/tools/validate_gltf.mjs)
set_tests_properties(gltf_validator_sample PROPERTIES LABELS "node")

mogra_script_test(gltf_blender_import blender_check.cmake
  -DFORMAT=glb -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/blender_import_gltf.py)
mogra_script_test(bvh_blender_import blender_check.cmake
  -DFORMAT=bvh -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/blender_import_bvh.py)
set_tests_properties(gltf_blender_import bvh_blender_import PROPERTIES LABELS "blender")
