# The convergence study of the discretisations (scripts/accuracy.sh; not installed).
add_executable(underact_accuracy accuracy_study.cpp)
set_target_properties(underact_accuracy PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(underact_accuracy PRIVATE underact::underact)
target_compile_options(underact_accuracy PRIVATE ${UNDERACT_WARNINGS})
