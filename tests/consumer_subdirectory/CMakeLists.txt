# A project that pulls underact in with add_subdirectory (as FetchContent does): it must get
# the library target and none of underact's tests or tools. Configured (not built) by the test
# subproject.add_subdirectory_consumer; the find_package consumer (tests/consumer) builds and
# runs against an installed copy.
cmake_minimum_required(VERSION 3.25)
project(underact_subdirectory_consumer CXX)
if(NOT UNDERACT_SOURCE)
  message(FATAL_ERROR "pass -DUNDERACT_SOURCE=<the underact source tree>")
endif()
add_subdirectory(${UNDERACT_SOURCE} underact)
if(NOT TARGET underact::underact)
  message(FATAL_ERROR "add_subdirectory(underact) did not define underact::underact")
endif()
foreach(t underact_tests underact_alloc_tests underact_cli underact_accuracy)
  if(TARGET ${t})
    message(FATAL_ERROR "underact as a subproject built its own target ${t}")
  endif()
endforeach()
add_executable(app ../consumer/main.cpp)
target_link_libraries(app PRIVATE underact::underact)
message(STATUS "underact as a subproject: the library only")
