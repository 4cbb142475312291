# Every tests/coupling/test_*.cpp is one test executable (surface coupling); files named
# test_long_*.cpp are labelled `long`. The FE² tests live in fe2/.
file(GLOB coupling_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${coupling_tests})
  get_filename_component(name ${src} NAME_WE)
  if(name MATCHES "^test_long_")
    fdem_test(coupling_${name} SOURCES ${src} LIBS fdem_coupling LABEL long)
  else()
    fdem_test(coupling_${name} SOURCES ${src} LIBS fdem_coupling)
  endif()
endforeach()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fe2/CMakeLists.txt)
  add_subdirectory(fe2)
endif()
