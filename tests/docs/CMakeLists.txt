# Every ```bash runnable block of docs/*.md runs (convention in docs/README.md): one test per page.
file(GLOB doc_pages CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/docs/*.md)
list(APPEND doc_pages ${PROJECT_SOURCE_DIR}/README.md)
foreach(p ${doc_pages})
  get_filename_component(n ${p} NAME_WE)
  if(p STREQUAL "${PROJECT_SOURCE_DIR}/README.md")
    set(n front_README)
  endif()
  add_test(NAME DocsCommands.${n}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_doc_commands.sh ${p} ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
  set_tests_properties(DocsCommands.${n} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900 FIXTURES_REQUIRED shared_untouched)
endforeach()
add_test(NAME DocsCommands.checker_self_test
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/self_test.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
add_test(NAME DocsCommands.demo_builds_what_it_runs COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/demo_apps_test.sh ${PROJECT_SOURCE_DIR})
add_test(NAME DocsCommands.readme_length COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/readme_length_test.sh ${PROJECT_SOURCE_DIR})
foreach(t checker_self_test demo_builds_what_it_runs readme_length)
  set_tests_properties(DocsCommands.${t} PROPERTIES FIXTURES_REQUIRED shared_untouched)
endforeach()
