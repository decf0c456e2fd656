# tests for parser
add_library(mogra_parser_test_util STATIC bvh_test_util.cpp)
target_link_libraries(mogra_parser_test_util PUBLIC mogra_test_support mogra_importers mogra_db
                                                    GTest::gtest)

mogra_test(bvh_parser_test SOURCES bvh_parser_test.cpp bvh_errors_test.cpp
           LIBS mogra_parser_test_util mogra_importers mogra_db)
mogra_test(bvh_fuzz_test SOURCES bvh_fuzz_test.cpp LIBS mogra_parser_test_util mogra_importers)
mogra_test(bvh_roundtrip_test SOURCES bvh_roundtrip_test.cpp
           LIBS mogra_parser_test_util mogra_importers)
