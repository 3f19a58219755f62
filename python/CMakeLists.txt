# The Python module `whisker_weaving` (pybind11): one translation unit, no
# CGAL header (the headers of the whisker_weave program). Added by the top
# CMakeLists.txt when WHISKER_WEAVING_WITH_PYTHON is on and pybind11 and the
# Python headers were found (it defines WW_PYTHON_INSTALL_DIR).
#
# The module is built into ${CMAKE_BINARY_DIR}/python (where
# test/Whisker_weaving/py/test_python_module.py finds it, from WW_BIN_DIR/../python)
# and installed with
#   cmake --install BUILD --component python
# into WW_PYTHON_INSTALL_DIR under the install prefix (Debian, prefix /usr/local:
# /usr/local/lib/python3.11/dist-packages, on /usr/bin/python3's sys.path).

# NO_EXTRAS: no link-time optimisation (it would double the cost of this
# translation unit) and no stripping; the compile flags stay those of the
# whisker_weave program (CGAL::Whisker_weaving's), so that the module makes
# the same mesh as the program, array for array.
pybind11_add_module(whisker_weaving_python MODULE NO_EXTRAS whisker_weaving_module.cpp)
set_target_properties(whisker_weaving_python PROPERTIES
  OUTPUT_NAME whisker_weaving
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_link_libraries(whisker_weaving_python PRIVATE CGAL::Whisker_weaving)
if(WW_HAVE_EXODUS)
  target_link_libraries(whisker_weaving_python PRIVATE Whisker_weaving_exodus)
endif()

install(TARGETS whisker_weaving_python
        LIBRARY DESTINATION ${WW_PYTHON_INSTALL_DIR}
        COMPONENT python)
