# tests for core
mogra_test(core_skeleton_test SOURCES skeleton_test.cpp skeleton_tree_test.cpp LIBS mogra_core)
mogra_test(core_fk_test SOURCES fk_test.cpp LIBS mogra_core)
mogra_test(core_units_test SOURCES units_test.cpp LIBS mogra_core mogra_importers)
mogra_test(core_euler_test SOURCES euler_test.cpp LIBS mogra_core)
mogra_test(core_file_io_test SOURCES file_io_test.cpp LIBS mogra_core)
mogra_test(core_json_nesting_test SOURCES json_nesting_test.cpp LIBS mogra_core)
mogra_test(core_label_choice_test SOURCES label_choice_test.cpp LIBS mogra_core)
mogra_test(core_symmetric_eigen_test SOURCES symmetric_eigen_test.cpp LIBS mogra_core)
