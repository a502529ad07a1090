# SPDX-License-Identifier: Apache-2.0
# The Python package's tests (pytest), one CTest test; skipped (77) without pytest or numpy.
# The compatibility programs of tests/ri give the C binding's output to compare against.
if(TARGET librib_python)   # implies rib_ri and rib_render, hence tests/ri's programs
  set(_name "python: librib package (pytest tests/python)")
  add_test(NAME ${_name}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_LIST_DIR}/run_pytest.py ${CMAKE_CURRENT_LIST_DIR})
  set_tests_properties(${_name} PROPERTIES
    SKIP_RETURN_CODE 77
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;LIBRIB_RI_SPHERE=$<TARGET_FILE:ri_compat_sphere>;LIBRIB_RI_MESH=$<TARGET_FILE:ri_compat_mesh>;PYTHONDONTWRITEBYTECODE=1")
endif()
