find_package(Catch2 2.13 REQUIRED)
# Every test_*.cpp is one Catch2 executable (one translation unit each:
# keep CGAL-heavy includes to few of them).
file(GLOB WW_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
set(WW_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
foreach(src ${WW_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE CGAL::Whisker_weaving Catch2::Catch2WithMain)
  target_compile_definitions(${name} PRIVATE WW_TEST_DATA="${WW_TEST_DATA}")
  if(WW_HAVE_EXODUS)
    target_link_libraries(${name} PRIVATE Whisker_weaving_exodus)
  endif()
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/test_bin)
  add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endforeach()
# Python checks against independent readers (Debian's python3-vtk9 / meshio).
file(GLOB WW_PY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/py/test_*.py)
foreach(src ${WW_PY_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_test(NAME py_${name} COMMAND /usr/bin/python3 ${src}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(py_${name} PROPERTIES ENVIRONMENT
    "WW_BIN_DIR=${CMAKE_BINARY_DIR}/bin;WW_TEST_BIN_DIR=${CMAKE_BINARY_DIR}/test_bin;WW_TEST_DATA=${WW_TEST_DATA}")
endforeach()

# The documentation builds without a single Doxygen warning.
find_program(DOXYGEN_EXECUTABLE doxygen)
if(DOXYGEN_EXECUTABLE)
  add_test(NAME doxygen_no_warnings
           COMMAND sh -c "( cat Doxyfile; echo OUTPUT_DIRECTORY=${CMAKE_BINARY_DIR}/doc ) | '${DOXYGEN_EXECUTABLE}' - 2>&1 >/dev/null | tee '${CMAKE_BINARY_DIR}/doxygen_warnings.txt'; test ! -s '${CMAKE_BINARY_DIR}/doxygen_warnings.txt'"
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/doc/Whisker_weaving)
endif()

# ---- the concepts, checked by compiling (test_concepts.cpp, issue 19)
# A wrong policy or visitor is refused by weave()'s static_assert with a
# readable message: test_concepts.cpp compiled with WW_CONCEPTS_COMPILE_FAIL=n
# must fail to compile, with that message (the build is run by the test).
set(WW_CONCEPT_FAILURES
  "1|WeaveVisitor: the visitor declares .on_curve_done. but it cannot be called"
  "2|WeavingPolicy: the policy has no member .accept\\(const Operation_profile&\\)."
  "3|WeavingPolicy: the policy declares .high_valence_threshold. but it cannot be called"
  "4|WeaveVisitor: the visitor is passed by non-const reference")
foreach(entry ${WW_CONCEPT_FAILURES})
  string(REPLACE "|" ";" parts "${entry}")
  list(GET parts 0 n)
  list(GET parts 1 message)
  add_executable(test_concepts_compile_fail_${n} EXCLUDE_FROM_ALL ${CMAKE_CURRENT_SOURCE_DIR}/test_concepts.cpp)
  target_link_libraries(test_concepts_compile_fail_${n} PRIVATE CGAL::Whisker_weaving)
  target_compile_definitions(test_concepts_compile_fail_${n} PRIVATE WW_CONCEPTS_COMPILE_FAIL=${n})
  add_test(NAME concepts_static_assert_${n}
           COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target test_concepts_compile_fail_${n})
  set_tests_properties(concepts_static_assert_${n} PROPERTIES
    PASS_REGULAR_EXPRESSION "static assertion failed: ${message}"
    RESOURCE_LOCK ww_build_tree)
endforeach()

# ---- examples/Whisker_weaving/surface_mesh_example.cpp on bundled surfaces:
# its exit status (echoed), its output and the file it writes are checked.
if(TARGET surface_mesh_example)
  set(WW_SM_RUN "rm -f \"$2\"; \"$0\" \"$1\" \"$2\"; s=$?; test -s \"$2\" && echo 'file written'; echo \"exit status $s\"")
  add_test(NAME example_surface_mesh_box
           COMMAND sh -c "${WW_SM_RUN}" $<TARGET_FILE:surface_mesh_example>
                   ${WW_TEST_DATA}/corpus/good/box_2x2x2.off ${CMAKE_CURRENT_BINARY_DIR}/surface_mesh_example_box.vtk)
  set_tests_properties(example_surface_mesh_box PROPERTIES PASS_REGULAR_EXPRESSION
    "surface: 24 quads, 26 nodes\nvertex -> node map: 0 vertices misplaced\nhexes: 8\nnodes: 27\nscaled Jacobian: min 1, mean 1, 0 inverted\nwrote [^\n]*surface_mesh_example_box.vtk\nfile written\nexit status 0\n")
  add_test(NAME example_surface_mesh_bent_pipe
           COMMAND sh -c "${WW_SM_RUN}" $<TARGET_FILE:surface_mesh_example>
                   ${WW_TEST_DATA}/corpus/good/bent_pipe.off ${CMAKE_CURRENT_BINARY_DIR}/surface_mesh_example_bent_pipe.vtk)
  set_tests_properties(example_surface_mesh_bent_pipe PROPERTIES PASS_REGULAR_EXPRESSION
    "surface: 540 quads, 542 nodes\nthe loops were simplified[^\n]*\nhexes: [1-9][0-9]*\n.*, 0 inverted\nwrote [^\n]*\nfile written\nexit status 0\n")
  add_test(NAME example_surface_mesh_unreadable
           COMMAND sh -c "${WW_SM_RUN}" $<TARGET_FILE:surface_mesh_example>
                   ${WW_TEST_DATA}/does_not_exist.off ${CMAKE_CURRENT_BINARY_DIR}/surface_mesh_example_none.vtk)
  set_tests_properties(example_surface_mesh_unreadable PROPERTIES PASS_REGULAR_EXPRESSION
    "cannot read a polygon mesh[^\n]*\nexit status 1\n")
endif()
