# cmake --install into a temporary prefix; the installed apps run from elsewhere.
laflector_add_test(install_test SOURCES install_test.cpp TIMEOUT 300)
add_dependencies(install_test laflector-tracker laflector-report laflector-site)
if(TARGET laflector-web)
  add_dependencies(install_test laflector-web)
endif()
