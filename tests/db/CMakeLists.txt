mogra_test(db_take_store_test SOURCES take_store_test.cpp LIBS mogra_db mogra_importers)
mogra_test(db_schema_test SOURCES schema_test.cpp LIBS mogra_db)
mogra_test(db_library_test SOURCES library_test.cpp LIBS mogra_db mogra_importers)
mogra_test(db_crash_test SOURCES crash_test.cpp LIBS mogra_db nlohmann_json::nlohmann_json LABELS integration)
