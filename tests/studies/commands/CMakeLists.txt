# The command layer: option tables, the registry, the generated docs page.
famvr_add_test(test_command_layer test_command_layer.cpp LIBS famvr_commands)
