# Plot/report script (tools/plot/plot_run.py): helpers against closed forms and the script on a synthetic run.
add_test(NAME plot_run_script
         COMMAND /usr/bin/python3 -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR} -p "test_*.py"
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(plot_run_script PROPERTIES ENVIRONMENT "CS_SOURCE_DIR=${PROJECT_SOURCE_DIR};MPLBACKEND=Agg"
                     TIMEOUT 600)
