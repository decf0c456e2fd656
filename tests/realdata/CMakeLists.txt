mogra_test(realdata_test SOURCES realdata_test.cpp LIBS mogra_db mogra_importers LABELS integration)
