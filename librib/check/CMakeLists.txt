# SPDX-License-Identifier: Apache-2.0
# librib::check: the validator (ribcheck's rules), inline suppressions and the rule docs.
librib_add_library(rib_check EXPORT_NAME check
  SOURCES
    src/validator.cpp
    src/validator_params.cpp
    src/validator_arguments.cpp
    src/suppress.cpp
    src/rules.cpp
  PUBLIC_DEPS librib::model librib::reader)
