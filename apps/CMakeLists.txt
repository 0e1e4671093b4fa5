add_executable(ird_cli ird/main.cpp ird/command_support.cpp ird/environment_commands.cpp ird/inference_commands.cpp ird/studio_command.cpp ird/defaults_command.cpp
                       ird/analyze_command.cpp ird/study_command.cpp)
set_target_properties(ird_cli PROPERTIES OUTPUT_NAME ird)
# The CLI reads world files of every built-in kind (ird::domains) and serves the studio.
target_link_libraries(ird_cli PRIVATE ird_core ird_domains ird_studio CLI11::CLI11 ird_warnings)
