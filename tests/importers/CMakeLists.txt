mogra_test(gltf_writer_test SOURCES gltf_writer_test.cpp LIBS mogra_importers mogra_body TinyGLTF::TinyGLTF)
mogra_test(csv_writer_test SOURCES csv_writer_test.cpp LIBS mogra_importers)
mogra_test(gltf_scene_test SOURCES gltf_scene_test.cpp LIBS mogra_importers mogra_body_test_support TinyGLTF::TinyGLTF
           nlohmann_json::nlohmann_json)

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

# scene.glb (issue 6): a two-player scene with a ball from a tiny writer program (the mogra CLI
# does not export scenes), checked by the Khronos validator with no errors and no warnings.
add_executable(gltf_scene_sample gltf_scene_sample.cpp)
target_link_libraries(gltf_scene_sample PRIVATE mogra_test_support mogra_importers)
add_test(NAME gltf_scene_validator
  COMMAND ${CMAKE_COMMAND}
    -DSAMPLE=$<TARGET_FILE:gltf_scene_sample>
    -DSAMPLES=${MOGRA_SAMPLES}
    -DINPUTS=cmu/06_03.bvh,cmu/06_14.bvh
    -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/gltf_scene_validator
    -DVALIDATOR=${PROJECT_SOURCE_DIR}/tools/validate_gltf.mjs
    -P ${CMAKE_CURRENT_SOURCE_DIR}/gltf_scene_validate.cmake)
set_tests_properties(gltf_scene_validator PROPERTIES LABELS "node" TIMEOUT 600)

# glTF and FBX import (issue 20).
mogra_test(gltf_import_test SOURCES gltf_import_test.cpp LIBS mogra_importers)
mogra_test(fbx_import_test SOURCES fbx_import_test.cpp LIBS mogra_importers assimp::assimp)
mogra_test(fbx_preflight_test SOURCES fbx_preflight_test.cpp LIBS mogra_importers PkgConfig::Deflate)
target_compile_definitions(fbx_preflight_test PRIVATE MOGRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Issue 20's real files from a real tool: Blender (headless) reads the shared BVH captures and
# writes glTF and FBX files into the build tree (scripts/make-blender-fixtures.py, about 10 s of
# CPU: ~50 s of wall time on two loaded cores); mogra imports them and every frame's global
# joint positions must match mogra's import of the BVH, and Blender's own, within 1 mm
# (blender_fixture_compare.py, a few seconds). Missing samples skip.
set(MOGRA_BLENDER_FIXTURES ${CMAKE_CURRENT_BINARY_DIR}/blender_fixtures)
add_test(NAME blender_fixtures_make
  COMMAND ${CMAKE_COMMAND} -DSAMPLES=${MOGRA_SAMPLES} -DOUT_DIR=${MOGRA_BLENDER_FIXTURES}
    -DSCRIPT=${PROJECT_SOURCE_DIR}/scripts/make-blender-fixtures.py
    -P ${CMAKE_CURRENT_SOURCE_DIR}/blender_fixtures.cmake)
set_tests_properties(blender_fixtures_make PROPERTIES FIXTURES_SETUP blender_fixtures
  LABELS "blender" TIMEOUT 900 SKIP_REGULAR_EXPRESSION "SKIPPED:")
add_test(NAME blender_fixture_compare
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/blender_fixture_compare.py
    $<TARGET_FILE:mogra> ${MOGRA_BLENDER_FIXTURES} ${MOGRA_SAMPLES}
    ${CMAKE_CURRENT_BINARY_DIR}/blender_fixture_compare)
set_tests_properties(blender_fixture_compare PROPERTIES FIXTURES_REQUIRED blender_fixtures
  LABELS "blender" TIMEOUT 600 SKIP_REGULAR_EXPRESSION "SKIPPED:")
