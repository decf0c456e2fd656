# glTF and FBX import (issue 20): a folder mixing BVH, .glb and .gltf in one import, the format in
# the catalog, export from a glTF take to every format, and bad files: file:location errors,
# exit 1, nothing written. One step after another on its own databases.
set(if_db "${CMAKE_CURRENT_BINARY_DIR}/formats.mogra")
set(if_db2 "${CMAKE_CURRENT_BINARY_DIR}/formats2.mogra")
set(if_mix "${CMAKE_CURRENT_BINARY_DIR}/formats_mix")
set(if_out "${CMAKE_CURRENT_BINARY_DIR}/formats_out")
function(mogra_formats_step name)
  mogra_cli_step(if ${name} FIXTURE cli_if ${ARGN})
endfunction()
add_test(NAME cli_if_setup COMMAND ${CMAKE_COMMAND} -E rm -rf ${if_db} ${if_db2} ${if_mix} ${if_out})
set_tests_properties(cli_if_setup PROPERTIES FIXTURES_SETUP cli_if LABELS "unit;cli")
add_test(NAME cli_if_mkdir COMMAND ${CMAKE_COMMAND} -E make_directory ${if_mix}/deeper ${if_out})
set_tests_properties(cli_if_mkdir PROPERTIES FIXTURES_REQUIRED cli_if RESOURCE_LOCK cli_if
  DEPENDS cli_if_setup LABELS "unit;cli")
add_test(NAME cli_if_copy COMMAND ${CMAKE_COMMAND} -E copy ${cli_data}/walker.bvh ${if_mix}/walker.bvh)
set_tests_properties(cli_if_copy PROPERTIES FIXTURES_REQUIRED cli_if RESOURCE_LOCK cli_if
  DEPENDS cli_if_mkdir LABELS "unit;cli")
set_property(GLOBAL PROPERTY MOGRA_CLI_CHAIN_if cli_if_copy)  # the first step runs after the copy

# Our own exports of a BVH take are the glTF files.
mogra_formats_step(init CODE 0 MATCH "created" ARGS init ${if_db})
mogra_formats_step(import_bvh CODE 0 MATCH "imported 1 file\\(s\\) as 1 take\\(s\\), 3 frames"
  ARGS --db ${if_db} import ${cli_data}/tiny.bvh)
mogra_formats_step(export_glb CODE 0 MATCH "" ARGS --db ${if_db} export take:1 -o ${if_mix}/tiny.glb)
mogra_formats_step(export_gltf CODE 0 MATCH "" ARGS --db ${if_db} export take:1 -o ${if_mix}/deeper/tiny_text.gltf)
# One folder: a BVH, a .glb and (one level down) a .gltf.
mogra_formats_step(init2 CODE 0 MATCH "created" ARGS init ${if_db2})
mogra_formats_step(import_mix CODE 0 MATCH "imported 3 file\\(s\\) as 3 take\\(s\\)"
  ARGS --db ${if_db2} import ${if_mix} --jobs 2)
mogra_formats_step(formats CODE 0
  MATCH "\"format\": \"gltf\",.*\"name\": \"tiny\",.*\"format\": \"glb\",.*\"name\": \"tiny\",.*\"format\": \"bvh\",.*\"name\": \"walker\""
  ARGS --db ${if_db2} takes --json)
mogra_formats_step(again CODE 0 MATCH "already imported as take:2 \\(same SHA-256\\)"
  ARGS --db ${if_db2} import ${if_mix}/tiny.glb)
mogra_formats_step(export_bvh CODE 0 MATCH "" ARGS --db ${if_db2} export take:1 -o ${if_out}/from_gltf.bvh)
mogra_formats_step(export_glb2 CODE 0 MATCH "" ARGS --db ${if_db2} export take:1 -o ${if_out}/from_gltf.glb)
mogra_formats_step(export_csv CODE 0 MATCH "" ARGS --db ${if_db2} export take:1 -o ${if_out}/from_gltf.csv)
mogra_formats_step(reimport_export CODE 0 MATCH "imported 1 file\\(s\\) as 1 take\\(s\\), 3 frames"
  ARGS --db ${if_db2} import ${if_out}/from_gltf.bvh)
mogra_formats_step(check CODE 0 MATCH "" NO_MATCH "problem" ARGS --db ${if_db2} check)
# Resampling: the tiny take's 3 frames at 30 fps span 1/15 s, which is 5 frames at 60 fps.
mogra_formats_step(fps CODE 0 MATCH "\"frames\": 5," ARGS --db ${if_db} import ${if_mix}/deeper/tiny_text.gltf --fps 60 --json)
mogra_formats_step(fps_bad CODE 2 MATCH "--fps expects frames per second" ARGS --db ${if_db} import ${if_mix}/tiny.glb --fps -3)
# Bad files: the location, exit 1, nothing written.
mogra_formats_step(bad CODE 1
  MATCH "imported 0 file\\(s\\) as 0 take\\(s\\), 0 frames; 0 unchanged, 2 failed.*bad_accessor.gltf:/accessors/0: 200 elements from byte 0 run past the end of buffer view 0.*garbage.fbx: byte 27: the record ends at byte [0-9]+, outside its parent"
  ARGS --db ${if_db2} import ${cli_data}/formats/bad_accessor.gltf ${cli_data}/formats/garbage.fbx)
mogra_formats_step(bad_wrote_nothing CODE 0 MATCH "4 take\\(s\\)" ARGS --db ${if_db2} takes)
