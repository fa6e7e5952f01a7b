# Nothing under ../shared changes while the suite runs: every test requires the fixture
# `shared_untouched` (laflector_add_test, tests/docs), whose setup lists ../shared and whose
# cleanup, run after every other test, compares.
set(shared_listing ${CMAKE_BINARY_DIR}/shared_listing_before.txt)
get_filename_component(shared_dir ${LAFLECTOR_DATA_DIR} DIRECTORY)
add_test(NAME SharedData.listed_before_the_tests
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/shared_listing.sh snapshot ${shared_dir} ${shared_listing})
set_tests_properties(SharedData.listed_before_the_tests PROPERTIES FIXTURES_SETUP shared_untouched)
add_test(NAME SharedData.unchanged_after_the_tests
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/shared_listing.sh compare ${shared_dir} ${shared_listing})
set_tests_properties(SharedData.unchanged_after_the_tests PROPERTIES FIXTURES_CLEANUP shared_untouched)
add_test(NAME SharedData.guard_self_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/self_test.sh)
