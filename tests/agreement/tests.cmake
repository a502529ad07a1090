# SPDX-License-Identifier: Apache-2.0
# The agreement suite (issue 14): ribcheck's validator and ribrender's scene builder on the
# same generated inputs; it needs both layers.
if(TARGET rib_check AND TARGET rib_render)
  librib_add_test_suite(agreement_tests DIR ${CMAKE_CURRENT_LIST_DIR} DEPS librib::check librib::render)
endif()
