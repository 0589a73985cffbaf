# The JSON Schemas of docs/schema/ against every shipped study and data file (Debian's
# python3-jsonschema for /usr/bin/python3, installed by `make deps`).
add_test(NAME schema_shipped_files COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/schema/check_schemas.py
                                           ${PROJECT_SOURCE_DIR})
set_tests_properties(schema_shipped_files PROPERTIES TIMEOUT 60)
