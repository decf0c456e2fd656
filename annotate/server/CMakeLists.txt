# The annotator's HTTP server (issue 7): cpp-httplib (Debian libcpp-httplib-dev) and the web app
# from annotate/web, embedded into the library as byte arrays at build time.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)

set(web_dir "${PROJECT_SOURCE_DIR}/annotate/web")
# The annotator's ES modules (app.js imports the others), the board's page and modules, their
# style, icon, and three.js with the loaders the board needs.
set(web_files index.html favicon.svg style.css app.js http.js state.js viewer.js timeline.js
              navigate.js edits.js panels.js picker.js keys.js browser.js agreement.js
              board.html board.css board.js board-court.js board-editor.js board-view3d.js
              vendor/three.module.min.js vendor/OrbitControls.js
              vendor/loaders/GLTFLoader.js vendor/utils/BufferGeometryUtils.js)
set(web_sources "")
foreach(file IN LISTS web_files)
  list(APPEND web_sources "${web_dir}/${file}")
endforeach()
set(web_cpp "${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp")
add_custom_command(
  OUTPUT "${web_cpp}"
  COMMAND ${CMAKE_COMMAND} -DOUT=${web_cpp} -DWEB_DIR=${web_dir} "-DFILES=${web_files}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_web.cmake
  DEPENDS ${web_sources} ${CMAKE_CURRENT_SOURCE_DIR}/embed_web.cmake
  COMMENT "Embedding the annotator web app"
  VERBATIM)

add_library(mogra_annotate_server server.cpp take_routes.cpp frames.cpp clip_routes.cpp annotation_routes.cpp
            agreement_routes.cpp board_routes.cpp "${web_cpp}")
target_link_libraries(mogra_annotate_server PUBLIC mogra_db mogra_grammars mogra_annotate mogra_core
                      mogra_board
                      PRIVATE nlohmann_json::nlohmann_json PkgConfig::HTTPLIB Threads::Threads)
