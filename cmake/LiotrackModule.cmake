# Helpers shared by every module target.

# Warnings on per target; errors when LIOTRACK_WERROR is on (the scripts and CI set it).
function(liotrack_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic
                         $<$<BOOL:${LIOTRACK_WERROR}>:-Werror>
                         # In a unity build every .cpp is an included file, and GCC then flags a
                         # pimpl Impl whose members use the file's anonymous namespace.
                         $<$<BOOL:$<TARGET_PROPERTY:UNITY_BUILD>>:-Wno-subobject-linkage>)
endfunction()

# liotrack_add_module(<name> DEPS <public targets...> PRIVATE_DEPS <targets...>)
# Sources are src/<name>/*.cpp, public headers include/liotrack/<name>/*.hpp.
# Creates liotrack_<name> with the alias liotrack::<name>.
function(liotrack_add_module name)
  cmake_parse_arguments(ARG "" "" "DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  if(NOT srcs)
    # A module without sources yet: an interface target, so that dependents still link.
    add_library(liotrack_${name} INTERFACE)
    add_library(liotrack::${name} ALIAS liotrack_${name})
    target_include_directories(liotrack_${name} INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
    target_link_libraries(liotrack_${name} INTERFACE ${ARG_DEPS})
    return()
  endif()
  add_library(liotrack_${name} STATIC ${srcs})
  add_library(liotrack::${name} ALIAS liotrack_${name})
  target_include_directories(liotrack_${name} PUBLIC
      $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
  target_compile_features(liotrack_${name} PUBLIC cxx_std_20)
  target_link_libraries(liotrack_${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  set_target_properties(liotrack_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  liotrack_warnings(liotrack_${name})
endfunction()

# liotrack_add_test_suite(<module> DEPS <targets...>)
# One executable per module from tests/<module>/*_test.cpp, each test registered with ctest.
function(liotrack_add_test_suite module)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cpp)
  if(NOT srcs)
    return()
  endif()
  add_executable(${module}_test ${srcs})
  target_link_libraries(${module}_test PRIVATE ${ARG_DEPS} liotrack_testing GTest::gtest_main)
  liotrack_warnings(${module}_test)
  gtest_discover_tests(${module}_test
      PROPERTIES ENVIRONMENT "LIOTRACK_KITTI_DIR=${LIOTRACK_KITTI_DIR}"
      DISCOVERY_TIMEOUT 60)
endfunction()
